#include "systems/recon/focal_from_depth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "systems/recon/hand_depth.hpp"
#include "systems/recon/hand_init.hpp"

namespace freehoi {

namespace {

// One round at focal f (pixels): steps 1-4 of the header.
struct Round {
  bool ok = false;
  double focal_px = 0, depth_m = 0, rms_px = 0;
  int depth_pixels = 0, keypoints = 0;
};

Round estimate_at(const HandModel& model, HandObservation o, const Keypoints2d& keypoints_px,
                  const std::array<double, 21>& confidence, PinholeCamera cam, double f,
                  const cv::Mat& hand_mask, const cv::Mat& depth_m,
                  const FocalFromDepthSettings& s) {
  Round r;
  refocus_hand(model, o, f);
  cam.fx = cam.fy = f;
  o.keypoints = keypoints_px;
  o.confidence = confidence;
  if (s.fit_keypoints) {
    KeypointFitOptions fit;
    fit.min_confidence = s.min_confidence;
    fit_hand_to_keypoints(model, cam, o, false, fit);
  }
  const HandPose posed = pose_hand(model, o.hand);
  const HandDepthShift shift =
      hand_depth_shift(cam, posed.vertices, model.faces, hand_mask, depth_m, s.min_depth_pixels);
  r.depth_pixels = shift.pixels;
  if (!shift.applied) return r;
  Eigen::Matrix<double, 21, 2> p, u;
  std::array<double, 21> w{};
  double total = 0, depth_sum = 0;
  Eigen::RowVector2d p_mean = Eigen::RowVector2d::Zero(), u_mean = Eigen::RowVector2d::Zero();
  for (int j = 0; j < 21; ++j) {
    const Eigen::Vector3d x = posed.joints.row(j).cast<double>().transpose() + shift.move_m;
    const auto k = static_cast<std::size_t>(j);
    if (!(x.z() > 1e-4) || confidence[k] < s.min_confidence) continue;
    w[k] = confidence[k];
    p.row(j) << x.x() / x.z(), x.y() / x.z();
    u.row(j) = keypoints_px.row(j).cast<double>();
    total += w[k];
    p_mean += w[k] * p.row(j);
    u_mean += w[k] * u.row(j);
    depth_sum += w[k] * x.z();
    ++r.keypoints;
  }
  if (r.keypoints < s.min_keypoints) return r;
  p_mean /= total, u_mean /= total;
  double num = 0, den = 0;
  for (int j = 0; j < 21; ++j) {
    const double wj = w[static_cast<std::size_t>(j)];
    if (wj == 0) continue;
    num += wj * (u.row(j) - u_mean).dot(p.row(j) - p_mean);
    den += wj * (p.row(j) - p_mean).squaredNorm();
  }
  if (!(den > 0)) return r;
  r.focal_px = num / den;
  double sq = 0;
  for (int j = 0; j < 21; ++j) {
    const double wj = w[static_cast<std::size_t>(j)];
    if (wj > 0) sq += wj * (r.focal_px * (p.row(j) - p_mean) - (u.row(j) - u_mean)).squaredNorm();
  }
  r.rms_px = std::sqrt(sq / total);
  r.depth_m = depth_sum / total;
  r.ok = true;
  return r;
}

}  // namespace

FocalFromDepth focal_from_hand_depth(const HandModel& model, const HandObservation& obs,
                                     const Keypoints2d& keypoints_px,
                                     const std::array<double, 21>& confidence,
                                     const PinholeCamera& frame, const cv::Mat& hand_mask,
                                     const cv::Mat& depth_m, const FocalFromDepthSettings& s) {
  if (!(obs.focal_px > 0))
    throw std::invalid_argument("focal from depth: the observation's focal is " +
                                std::to_string(obs.focal_px) + " px");
  FocalFromDepth r;
  const double size = std::max(frame.width, frame.height);
  double f = obs.focal_px;
  for (int round = 0; round < s.max_rounds; ++round) {
    const Round now =
        estimate_at(model, obs, keypoints_px, confidence, frame, f, hand_mask, depth_m, s);
    r.depth_pixels = now.depth_pixels;
    r.keypoints = now.keypoints;
    r.rounds = round + 1;
    if (!now.ok || !(now.focal_px >= s.min_factor * size && now.focal_px <= s.max_factor * size))
      return FocalFromDepth{false, 0, 0, now.depth_pixels, now.keypoints, 0, round + 1};
    const bool settled = std::abs(now.focal_px - f) < s.tolerance * f;
    f = now.focal_px;
    r.hand_depth_m = now.depth_m;
    r.rms_px = now.rms_px;
    if (settled) break;
  }
  r.applied = true;
  r.focal_px = f;
  return r;
}

}  // namespace freehoi
