// Scripted hand placements for demos and synthetic data: a hand pose and a placement against
// an object mesh for the action group in ClipMeta. Deterministic (no randomness).
//   poke  index finger extended, the others curled; the index tip pressed 1 mm into the
//         object's top point, finger along the surface normal
//   push  flat hand, palm pressed 1 mm into the object's side (largest x), palm facing it
//   lift  fingers half curled, palm on the object's top, facing down
// After placing, the translation is walked out of the object along the penetration gradient
// (0.5 mm steps, at most 40) until no hand vertex is deeper than `max_depth_m`, so samples
// touch rather than interpenetrate.
#pragma once

#include <memory>

#include "components/object_mesh.hpp"
#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

// The script names placement understands.
const std::vector<std::string>& scripted_actions();

ManoParams scripted_placement(const HandModel& model, const ObjectMesh& object, const std::string& action,
                              double max_depth_m = 2e-3);

// System: ObjectMesh + ClipMeta (action_group) -> ManoParams.
System make_scripted_placement_system(std::shared_ptr<const HandModel> model);

}  // namespace freehoi
