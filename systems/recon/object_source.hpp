// Stage 1, the object mesh of a clip, in InstantMesh's canonical frame
// (instantmesh_frame.hpp), from a provider:
//
//   InstantMeshDirectory (`--meshes DIR`): DIR/<video_id>.obj as InstantMesh writes it (vertex
//     colours as "v x y z r g b"), or any format assimp reads with that stem.
//   MeshLibraryRetrieval (`--mesh-library STORE`), the built-in stand-in (not InstantMesh): the
//     library's meshes (a store import-meshes wrote), each scaled to unit radius, rendered as
//     silhouettes from 12 azimuths x 5 elevations; the mesh and azimuth whose aligned silhouette
//     has the best IoU with M_ref win, and the mesh is turned so that azimuth is the reference
//     view. Its colours are grey unless the library mesh has some.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "systems/recon/recon_state.hpp"

namespace freehoi {

class ObjectMeshProvider {
 public:
  virtual ~ObjectMeshProvider() = default;
  virtual std::string name() const = 0;
  // Throws std::runtime_error when the provider has no mesh for the clip.
  virtual ObjectMesh mesh(const std::string& video_id, const PairImages& pair) const = 0;
};

class InstantMeshDirectory final : public ObjectMeshProvider {
 public:
  explicit InstantMeshDirectory(std::string dir) : dir_(std::move(dir)) {}
  std::string name() const override { return "instantmesh files in " + dir_; }
  ObjectMesh mesh(const std::string& video_id, const PairImages& pair) const override;

 private:
  std::string dir_;
};

class MeshLibraryRetrieval final : public ObjectMeshProvider {
 public:
  // Reads every ObjectMesh of the store now (they are small; the library is shared by workers).
  explicit MeshLibraryRetrieval(const std::string& store);
  std::string name() const override { return "mesh-library retrieval (stand-in for InstantMesh)"; }
  ObjectMesh mesh(const std::string& video_id, const PairImages& pair) const override;
  std::size_t size() const { return meshes_.size(); }

 private:
  std::vector<ObjectMesh> meshes_;  // unit radius, centred, y-up as imported
  std::vector<std::string> keys_;
};

// The canonical object: the mesh and `num_points` surface samples with their colours.
CanonicalObject make_canonical_object(ObjectMesh mesh, std::string source, int num_points,
                                      std::uint64_t seed);

}  // namespace freehoi
