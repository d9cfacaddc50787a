// How well a reconstruction (freehoi reconstruct's sample) recovers a synthetic clip's ground
// truth (gt/<id>.json of synth-clips): the recovery table of the reconstruction issue.
//
//   elevation_err_deg   |estimated - true| elevation of the reference view
//   rotation_err_deg    geodesic angle between the estimated and true canonical->camera rotation
//   translation_err     |t_est - t_true| / |t_true| (the object's origin in the camera)
//   scale_err           |lambda_est / lambda_true - 1| (metres per canonical unit)
//   mpvpe_mm, mpvpe_init_mm   the refined and the initial (HaMeR-file) hand against the true
//                       hand, camera frame
//   contact_iou         IoU of the hand-side contact maps: the estimate's (ContactMaps) against
//                       the true hand with the true object's points (compute_contact_maps)
//   pd_cm, pv_cm3       penetration of the estimate (metrics.hpp)
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/entity_record.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

struct Recovery {
  double elevation_err_deg = 0, rotation_err_deg = 0, translation_err = 0, scale_err = 0;
  double mpvpe_mm = 0, mpvpe_init_mm = 0, contact_iou = 0, pd_cm = 0, pv_cm3 = 0;
};

// sample: the reconstructed entity; clips_dir: the synth-clips directory (gt/, hamer/, meshes/);
// model: the clips' hand model. Throws std::runtime_error when the sample lacks a result.
Recovery recovery_of(const EntityRecord& sample, const std::string& clips_dir,
                     const HandModel& model);

}  // namespace freehoi
