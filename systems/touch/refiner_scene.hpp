// The object side of the refiner's physical losses for training samples: each distinct object
// mesh sealed (seal.hpp) once, with its closest-point structure (MeshDistance) and ray-parity
// inside test (InsideTest), as test-time adaptation uses them (refine_hand.hpp). Torch-free.
//
// A sample's scene is in its mesh frame (metres): the object points are ObjectPoints scaled
// back (p_m = p_normalized * s_O + centre_m). The contact targets of L_contact and L_cyc are
// the sample's ContactMaps points that touch in the ground truth: hand contact vertices within
// `touch_m` of the object surface, object contact points within `touch_m` of a hand vertex.
// The contact-map algorithm's fallback (its 10 % nearest points when none is within its
// epsilon, contact_map.hpp) marks points centimetres away; as targets they would pull the
// ground-truth hand into the object, so the refiner would learn to move hands off their
// ground truth. Hands given to the losses must be in the mesh frame too (translation
// including centre_m).
#pragma once

#include <memory>
#include <unordered_map>
#include <vector>

#include "systems/hand/hand_model.hpp"
#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/solid_grid.hpp"
#include "systems/physics/refinement_loss.hpp"
#include "systems/touch/touch_data.hpp"

namespace freehoi {

class RefinerObjects {
 public:
  // Builds the structures for these meshes (TouchSampleSource::meshes()) in parallel.
  // touch_m: the contact-map algorithm's epsilon as a distance (sqrt(2e-5 m^2), 4.5 mm).
  // `hand` must outlive this object.
  RefinerObjects(const std::vector<std::shared_ptr<const ObjectMesh>>& meshes,
                 const HandModel& hand, double touch_m = 4.47e-3);
  ~RefinerObjects();

  // The sample's scene, its contact targets computed now (the ground-truth hand posed, its
  // contact vertices' distances to the surface, the object contact points' to the hand: a few
  // milliseconds; nothing per sample is kept here, so memory does not grow with the data set).
  // The scene points into this object, which must outlive it. Thread-safe. Throws
  // std::invalid_argument for a sample whose mesh was not given to the constructor.
  HoiScene scene(const TouchSample& sample) const;
  std::size_t meshes() const { return objects_.size(); }

 private:
  struct Object {
    MeshDistance surface;
    InsideTest inside;
  };
  const HandModel& hand_;
  double touch_m_;
  std::unordered_map<const ObjectMesh*, std::unique_ptr<Object>> objects_;
};

}  // namespace freehoi
