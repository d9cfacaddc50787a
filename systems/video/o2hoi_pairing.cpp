#include "systems/video/o2hoi_pairing.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace freehoi {

std::string PairingSettings::to_json() const {
  return nlohmann::json{{"dilate_px", dilate_px},   {"period_iou", period_iou},       {"max_min_angle_deg", max_min_angle_deg},
                        {"min_max_angle_deg", min_max_angle_deg}, {"dt_iou_thres", dt_iou_thres},
                        {"ransac_px", ransac_px}, {"min_matches", min_matches}}
      .dump();
}

double mask_iou(const cv::Mat& a, const cv::Mat& b) {
  const double i = cv::countNonZero(a & b), u = cv::countNonZero(a | b);
  return u > 0 ? i / u : 0.0;
}

double affine_rotation_deg(const cv::Mat& A) {
  cv::Mat L = A(cv::Rect(0, 0, 2, 2)).clone();
  L.convertTo(L, CV_64F);
  cv::Mat w, u, vt;
  cv::SVD::compute(L, w, u, vt);
  const cv::Mat R = u * vt;
  return std::atan2(R.at<double>(1, 0), R.at<double>(0, 0)) * 180.0 / M_PI;
}

Correspondences SiftMatcher::match(const std::string& video_id, int ref_index, const cv::Mat& ref, const cv::Mat& ref_mask, int,
                                   const cv::Mat& image, const cv::Mat& mask) const {
  thread_local cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  // The reference frame is the same for every candidate of a clip: its keypoints are kept
  // (per thread) until the next clip or reference.
  thread_local struct {
    std::string video;
    int index = -1;
    const uchar* data = nullptr;
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
  } cached;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
  if (cached.video != video_id || cached.index != ref_index || cached.data != ref.data) {
    cv::Mat m1;
    cv::dilate(ref_mask, m1, kernel);
    cached.keypoints.clear();
    sift->detectAndCompute(ref, m1, cached.keypoints, cached.descriptors);
    cached.video = video_id, cached.index = ref_index, cached.data = ref.data;
  }
  const std::vector<cv::KeyPoint>& k1 = cached.keypoints;
  const cv::Mat& d1 = cached.descriptors;
  cv::Mat m2;
  cv::dilate(mask, m2, kernel);
  std::vector<cv::KeyPoint> k2;
  cv::Mat d2;
  sift->detectAndCompute(image, m2, k2, d2);
  Correspondences c;
  if (k1.size() < 2 || k2.size() < 2) return c;
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  bf.knnMatch(d1, d2, knn, 2);
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < ratio_ * m[1].distance) {
      c.ref.push_back(k1[static_cast<std::size_t>(m[0].queryIdx)].pt);
      c.other.push_back(k2[static_cast<std::size_t>(m[0].trainIdx)].pt);
    }
  return c;
}

Correspondences CorrespondenceFileProvider::match(const std::string& video_id, int ref_index, const cv::Mat&, const cv::Mat&, int index,
                                                  const cv::Mat&, const cv::Mat&) const {
  char name[32];
  std::snprintf(name, sizeof name, "%05d_%05d.txt", ref_index, index);
  std::ifstream in(dir_ + "/" + video_id + "/" + name);
  Correspondences c;
  float a, b, x, y;
  while (in >> a >> b >> x >> y) c.ref.emplace_back(a, b), c.other.emplace_back(x, y);
  return c;
}

std::size_t select_hoi_frame(const std::vector<int>& frames, const std::vector<double>& angle, const std::vector<double>& iou,
                             const std::vector<double>& diou, const PairingSettings& s, int* rule) {
  const std::size_t n = frames.size();
  std::size_t i_max = 0, i_min_angle = 0;
  double min_abs = 1e300, max_abs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (iou[i] > iou[i_max]) i_max = i;
    if (std::abs(angle[i]) < min_abs) min_abs = std::abs(angle[i]), i_min_angle = i;
    max_abs = std::max(max_abs, std::abs(angle[i]));
  }
  auto closest_to_max = [&](auto&& allowed) {
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i)
      if (allowed(i) && (best == n || std::abs(frames[i] - frames[i_max]) < std::abs(frames[best] - frames[i_max]))) best = i;
    return best;
  };
  if (min_abs > s.max_min_angle_deg) {
    if (rule) *rule = 1;
    return i_min_angle;
  }
  if (max_abs < s.min_max_angle_deg) {
    if (rule) *rule = 2;
    const std::size_t b = closest_to_max([&](std::size_t i) { return std::abs(diou[i]) < s.dt_iou_thres; });
    return b == n ? i_max : b;
  }
  if (rule) *rule = 3;
  return closest_to_max([&](std::size_t i) { return std::abs(angle[i]) < s.max_min_angle_deg; });
}

PairingResult pair_frames(const std::string& video_id, const std::vector<cv::Mat>& frames, const std::vector<FrameMasks>& masks,
                          const CorrespondenceProvider& matcher, const PairingSettings& s) {
  PairingResult r;
  const int n = static_cast<int>(frames.size());
  if (n == 0 || masks.size() != frames.size()) {
    r.reason = "no frames, or masks for " + std::to_string(masks.size()) + " of " + std::to_string(n) + " frames";
    return r;
  }
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); };
  const auto t_period = Clock::now();
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * s.dilate_px + 1, 2 * s.dilate_px + 1});
  std::vector<char> interacting(static_cast<std::size_t>(n), 0), object_only(static_cast<std::size_t>(n), 0);
  r.period_iou.resize(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) {
    const auto& m = masks[static_cast<std::size_t>(t)];
    const bool has_object = cv::countNonZero(m.object) > 0;
    cv::Mat h, o;
    cv::dilate(m.hand, h, kernel);
    cv::dilate(m.object, o, kernel);
    const double iou = mask_iou(h, o);
    r.period_iou[static_cast<std::size_t>(t)] = iou;
    interacting[static_cast<std::size_t>(t)] = has_object && iou > s.period_iou;
    object_only[static_cast<std::size_t>(t)] = has_object && cv::countNonZero(h & o) == 0;
  }
  int best_len = 0;
  for (int t = 0, run = 0; t < n; ++t) {
    run = interacting[static_cast<std::size_t>(t)] ? run + 1 : 0;
    if (run > best_len) best_len = run, r.period_last = t, r.period_first = t - run + 1;
  }
  if (best_len == 0) {
    r.reason = "no interaction period (dilated hand and object masks never overlap)";
    return r;
  }
  int best_gap = n + 1;
  for (int t = 0; t < n; ++t) {
    if (!object_only[static_cast<std::size_t>(t)]) continue;
    const int gap = t < r.period_first ? r.period_first - t : t > r.period_last ? t - r.period_last : n + 1;
    if (gap < best_gap) best_gap = gap, r.ref_frame = t;
  }
  if (r.ref_frame < 0) {
    r.reason = "no object-only frame outside the interaction period";
    return r;
  }
  r.masks_period_s = seconds(t_period);
  const cv::Mat& ref = frames[static_cast<std::size_t>(r.ref_frame)];
  const cv::Mat& ref_mask = masks[static_cast<std::size_t>(r.ref_frame)].object;
  std::vector<cv::Mat> affines;
  const auto t_match = Clock::now();
  for (int t = r.period_first; t <= r.period_last; ++t) {
    const Correspondences c = matcher.match(video_id, r.ref_frame, ref, ref_mask, t, frames[static_cast<std::size_t>(t)],
                                            masks[static_cast<std::size_t>(t)].object);
    if (static_cast<int>(c.ref.size()) < s.min_matches) continue;
    cv::Mat inliers;
    cv::Mat A = cv::estimateAffine2D(c.ref, c.other, inliers, cv::RANSAC, s.ransac_px);
    if (A.empty() || cv::countNonZero(inliers) < s.min_matches) continue;
    cv::Mat warped;
    cv::warpAffine(ref_mask, warped, A, ref_mask.size(), cv::INTER_NEAREST);
    r.candidates.push_back(t);
    r.angle_deg.push_back(affine_rotation_deg(A));
    r.iou.push_back(mask_iou(warped, masks[static_cast<std::size_t>(t)].object));
    affines.push_back(A);
  }
  r.matching_s = seconds(t_match);
  const auto t_select = Clock::now();
  if (r.candidates.empty()) {
    r.reason = "no frame of the interaction period matched the reference (too few correspondences)";
    return r;
  }
  r.diou.resize(r.iou.size());
  for (std::size_t i = 0; i < r.iou.size(); ++i)
    r.diou[i] = r.iou.size() == 1 ? 0.0 : i == 0 ? r.iou[1] - r.iou[0] : r.iou[i] - r.iou[i - 1];
  const std::size_t pick = select_hoi_frame(r.candidates, r.angle_deg, r.iou, r.diou, s, &r.rule);
  r.hoi_frame = r.candidates[pick];
  r.affine_hoi = affines[pick];
  cv::warpAffine(ref_mask, r.inpaint_mask, r.affine_hoi, ref_mask.size(), cv::INTER_NEAREST);
  r.selection_s = seconds(t_select);
  r.ok = true;
  return r;
}

}  // namespace freehoi
