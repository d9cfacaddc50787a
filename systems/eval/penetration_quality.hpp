// How far a placed hand sinks into its object, as a system, without a ground truth: the hand
// posed from ManoParams, then the Table-1 metrics of systems/eval/metrics.hpp against the
// sealed ObjectMesh, written into Quality under `prefix`:
//   <prefix>pd_cm     penetration depth, cm (0 when no hand vertex is inside)
//   <prefix>pv_cm3    penetration volume, HALO's grid at 1 mm, cm^3
//   <prefix>contact   1 when a hand vertex is inside or within 5 mm of the surface, else 0
// `freehoi synth-hoi` runs it after the placement ("placed_") and after the refinement
// ("refined_"), so the store says what the refinement did to each sample; `freehoi generate`
// after the generation ("").
#pragma once

#include <memory>
#include <string>

#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

// System: ObjectMesh + ManoParams -> Quality (adds or replaces the three values above).
System make_penetration_quality_system(std::shared_ptr<const HandModel> model,
                                       const std::string& prefix);

// Over a store's samples with Quality and no Failure: the means of what that system wrote
// under `prefix`, and the largest PD.
struct PenetrationSummary {
  std::size_t samples = 0;
  double pd_cm = 0, pv_cm3 = 0, contact = 0;  // contact: the fraction in contact
  double max_pd_cm = 0;
};
PenetrationSummary summarize_penetration(const std::string& store_dir, const std::string& prefix);

}  // namespace freehoi
