// How well a reconstruction (freehoi reconstruct's sample) recovers a synthetic clip's ground
// truth (gt/<id>.json of synth-clips): the recovery table of the reconstruction issue.
//
//   elevation_err_deg   |estimated - true| elevation of the reference view
//   rotation_err_deg    geodesic angle between the estimated and true canonical->camera rotation
//   translation_err     |t_est - t_true| / |t_true| (the object's origin in the camera)
//   scale_err           |lambda_est / lambda_true - 1| (metres per canonical unit)
//   mpvpe_mm, mpvpe_init_mm   the refined and the initial (HaMeR-file) hand against the true
//                       hand, camera frame
//   mpvpe_object_mm     the refined hand against the true one, each in its object's frame
//                       (metres): the estimate through the estimated camera, the truth through
//                       the true one. The hand-object relation a sample stores: an error of the
//                       camera that moves hand and object together does not enter it
//   mpvpe_centred_mm    the refined hand against the true one with their mean vertices made to
//                       coincide (camera frame): articulation and rotation, no placement
//   contact_iou         IoU of the hand-side contact maps: the estimate's (ContactMaps) against
//                       the true hand with the true object's points (compute_contact_maps;
//                       3000 points sampled with seed 1), as part_scores (metrics.hpp) scores
//                       0/1 vectors
//   contact_iou_truth   the metric's own noise: the true hand's map with a second sample of the
//                       surface (seed 2) against the one above. The hand-side maps hold a few
//                       vertices (2-31 on the bench's 24 clips), so the sampling alone moves
//                       some of them; an exact reconstruction would score about this
//   pd_cm, pv_cm3       penetration of the estimate (metrics.hpp)
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "engine/entity_record.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

struct Recovery {
  double elevation_err_deg = 0, rotation_err_deg = 0, translation_err = 0, scale_err = 0;
  double mpvpe_mm = 0, mpvpe_init_mm = 0, mpvpe_object_mm = 0, mpvpe_centred_mm = 0;
  double contact_iou = 0, contact_iou_truth = 0, pd_cm = 0, pv_cm3 = 0;
};

// The three hand figures above for a hand estimate and the truth, both (V, 3) in the camera
// frame (metres), with each one's object pose (canonical -> camera: x = R x_o + t, metres).
struct HandErrors {
  double camera_mm = 0, object_mm = 0, centred_mm = 0;
};
HandErrors hand_errors(const PointsXf& estimate_m, const PointsXf& truth_m,
                       const Eigen::Matrix3d& R_estimate, const Eigen::Vector3d& t_estimate,
                       const Eigen::Matrix3d& R_truth, const Eigen::Vector3d& t_truth);

// sample: the reconstructed entity; clips_dir: the synth-clips directory (gt/, hamer/, meshes/);
// model: the clips' hand model. Throws std::runtime_error when the sample lacks a result.
Recovery recovery_of(const EntityRecord& sample, const std::string& clips_dir,
                     const HandModel& model);

// A silent failure: a sample the quality gate accepted whose camera is more than 15 degrees off
// or whose hand is more than 30 mm off relative to the object: what the dataset stores is
// wrong and nothing says so.
constexpr double kSilentRotationDeg = 15;
constexpr double kSilentObjectMpvpeMm = 30;
bool is_silent_failure(const Recovery& r);

// The recovery table of a reconstructed store: every sample without a Failure measured
// against clips_dir's ground truth; per figure the mean and median, the object frame first.
struct RecoveryTable {
  std::vector<std::string> video_ids;  // the samples measured
  std::vector<Recovery> samples;
  std::size_t failed = 0;               // samples with a Failure (not measured)
  std::size_t silent_failures = 0;      // accepted samples that are silent failures (above)
  double silent_failure_share() const;  // of the accepted samples, 0..1
  // name -> (mean, median), names as Recovery's fields (translation in per cent)
  std::vector<std::pair<std::string, std::pair<double, double>>> summary;
  std::string markdown() const;
  nlohmann::json json() const;
};
RecoveryTable recovery_table(const std::string& store_dir, const std::string& clips_dir,
                             const HandModel& model);

}  // namespace freehoi
