// One entity of a store written out: its object mesh (`freehoi export`, assimp), a point
// cloud as PCD (PCL), or a PNG of its three views (`freehoi render`).
#pragma once

#include <cstdint>
#include <string>

#include "engine/entity.hpp"

namespace freehoi {

struct ExportedFile {
  std::string path;
  long long rows = 0;   // vertices or points
  long long faces = 0;  // mesh only
};

// format: obj, ply or glb (the ObjectMesh), or pcd with cloud "object" (ObjectPoints in
// metres, with the faces' normals) or "zone" (the ContactZone reconstruct writes). out ""
// = ID.FORMAT. Throws std::runtime_error naming the entity and the component it lacks.
ExportedFile export_entity(const std::string& store, EntityId id, const std::string& format,
                           const std::string& cloud, std::string out);

// Object and hand from three views, hand contacts in red, contact heat within 10 mm shaded to
// red: out "" = ID.png; view_size_px pixels a view.
std::string render_entity_png(const std::string& store, EntityId id, std::string out,
                              int view_size_px);

}  // namespace freehoi
