// Scripted hand placements for demos and synthetic data: a hand pose and a placement against
// an object mesh for the action group in ClipMeta. Deterministic (no randomness).
//   poke  index finger extended, the others curled; the index tip pressed 1 mm into the
//         object's top point, finger along the surface normal
//   push  flat hand, palm pressed 1 mm into the object's side (largest x), palm facing it
//   lift  fingers half curled, palm on the object's top, facing down
// A PlacementVariation changes the script's free choices (where, with which finger, how deep,
// turned how far about the normal, fingers curled how much); random_placement_variation draws
// one from a seed, as `freehoi synth-hoi` does for every sample.
// After placing, the translation is walked out of the object along the penetration gradient
// (0.5 mm steps, at most 40) until no hand vertex is deeper than `max_depth_m`, so samples
// touch rather than interpenetrate.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "components/object_mesh.hpp"
#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

class MeshDistance;  // systems/mesh/mesh_distance.hpp

// The script names placement understands.
const std::vector<std::string>& scripted_actions();

// The free choices of one scripted interaction. The default is the script above.
struct PlacementVariation {
  // Direction (object frame, need not be unit length) towards the contact: the target is the
  // object vertex furthest along it (a support point, so the hand can reach it). Zero: the
  // script's own, +y for poke and lift, +x for push.
  Eigen::Vector3d approach = Eigen::Vector3d::Zero();
  // poke: the extended finger, "index" or "middle"; push and lift: "palm". Empty: index for
  // poke, palm otherwise.
  std::string contact_part;
  double press_m = 1e-3;  // how far the contact part is placed inside the surface, metres
  double roll_rad = 0;    // the hand turned about the surface normal at the target, radians
  double curl = 1;        // factor on the script's bend angles (poke: the curled fingers)
  nlohmann::json to_json() const;
};

// A variation drawn from `seed` (std::mt19937_64; the same seed gives the same variation):
//   approach  uniform over the cone of half-angle 60 deg around the script's own direction
//   part      poke: index with probability 0.7, else middle; push, lift: palm
//   press_m   uniform in [0, 3 mm]
//   roll_rad  poke and push: uniform in [-pi/4, pi/4]; lift: uniform in [-pi, pi]
//   curl      poke: [0.8, 1.2]; push: [0, 0.3] (0: flat); lift: [0.6, 1.5]
PlacementVariation random_placement_variation(const std::string& action, std::uint64_t seed);

ManoParams scripted_placement(const HandModel& model, const ObjectMesh& object,
                              const std::string& action, double max_depth_m = 2e-3);
ManoParams scripted_placement(const HandModel& model, const ObjectMesh& object,
                              const std::string& action, const PlacementVariation& variation,
                              double max_depth_m = 2e-3);
// As above, walking out of `sealed_surface`: the distance to seal_mesh(object), which the
// overloads above build on every call. A caller that places many hands against one object
// (grip_above_table) builds it once. Borrowed, not kept.
ManoParams scripted_placement(const HandModel& model, const ObjectMesh& object,
                              const std::string& action, const PlacementVariation& variation,
                              const MeshDistance& sealed_surface, double max_depth_m);

// System: ObjectMesh + ClipMeta (action_group) -> ManoParams.
System make_scripted_placement_system(std::shared_ptr<const HandModel> model);

// System: as above with random_placement_variation(action, entity id ^ seed) per sample, so the
// variation follows from the seed and the sample's id whatever the thread count.
System make_varied_placement_system(std::shared_ptr<const HandModel> model, std::uint64_t seed);

}  // namespace freehoi
