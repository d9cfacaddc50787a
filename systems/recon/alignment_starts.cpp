#include "systems/recon/alignment_starts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace freehoi {

double rotation_angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(0.5 * ((a.transpose() * b).trace() - 1.0), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

std::vector<ObjectPose> other_starts(const PointsXd& points, const ObjectPose& init,
                                     const cv::Mat& mask, const AlignmentStartsSettings& s) {
  const double rad = M_PI / 180.0;
  std::vector<ObjectPose> out;
  auto add = [&](const Eigen::Matrix3d& R) {
    ObjectPose p = initial_pose(points, R, mask, init.focal_px);
    p.cx = init.cx, p.cy = init.cy;
    out.push_back(p);
  };
  for (double d : s.turn_deg)
    add(init.R * Eigen::AngleAxisd(d * rad, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  for (double d : s.tilt_deg)
    add(Eigen::AngleAxisd(d * rad, Eigen::Vector3d::UnitX()).toRotationMatrix() * init.R);
  return out;
}

AlignmentStartsResult align_from_starts(const PointsXd& points, const AlignmentObservations& obs,
                                        const ObjectPose& init,
                                        const CameraAlignmentSettings& alignment,
                                        const AlignmentStartsSettings& s) {
  AlignmentStartsResult r;
  std::vector<CameraAlignmentResult> done{align_camera(points, obs, init, alignment)};
  r.first_iou = done[0].soft_iou;
  const std::vector<ObjectPose> starts = other_starts(points, init, *obs.mask, s);
  // The short runs: the silhouette terms alone, without Sinkhorn's pull (it is for masks that
  // do not overlap yet, and these starts overlap by construction) or the fine terms.
  CameraAlignmentSettings screen = alignment;
  screen.iterations = s.screen_iterations;
  screen.sinkhorn_weight = 0;
  screen.lambda_fine = 0;
  std::vector<CameraAlignmentResult> screened;
  for (const ObjectPose& p : starts) screened.push_back(align_camera(points, obs, p, screen));
  // Run to the end: a short run that already fits better than the first start, and the best
  // short run at least distinct_deg from the first start's pose if it comes within
  // finalist_iou of it (a pose that far below would not come within ambiguity_iou).
  std::vector<int> start_of{0};  // done[i] came from start start_of[i] (0: the first)
  int distinct = -1;
  for (std::size_t k = 0; k < screened.size(); ++k) {
    const double iou = screened[k].soft_iou;
    if (!s.keep_first && iou > r.first_iou + s.win_iou) {
      done.push_back(align_camera(points, obs, screened[k].pose, alignment));
      start_of.push_back(static_cast<int>(k) + 1);
    } else if (rotation_angle_deg(screened[k].pose.R, done[0].pose.R) >= s.distinct_deg &&
               iou >= r.first_iou - s.finalist_iou &&
               (distinct < 0 || iou > screened[static_cast<std::size_t>(distinct)].soft_iou)) {
      distinct = static_cast<int>(k);
    }
  }
  if (distinct >= 0) {
    done.push_back(
        align_camera(points, obs, screened[static_cast<std::size_t>(distinct)].pose, alignment));
    start_of.push_back(distinct + 1);
  }
  std::size_t best = 0;
  if (!s.keep_first)
    for (std::size_t i = 1; i < done.size(); ++i)
      if (done[i].soft_iou > done[best].soft_iou + (best == 0 ? s.win_iou : 0.0)) best = i;
  r.best = done[best];
  r.best_start = start_of[best];
  r.full_runs = static_cast<int>(done.size());
  for (std::size_t i = 0; i < done.size(); ++i) {
    if (i == best) continue;
    const double deg = rotation_angle_deg(done[i].pose.R, r.best.pose.R);
    if (deg >= s.distinct_deg && done[i].soft_iou > r.runner_up_iou)
      r.runner_up_iou = done[i].soft_iou, r.runner_up_deg = deg;
  }
  r.ambiguous = r.runner_up_iou > 0 && r.best.soft_iou - r.runner_up_iou <= s.ambiguity_iou;
  return r;
}

}  // namespace freehoi
