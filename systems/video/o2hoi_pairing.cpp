#include "systems/video/o2hoi_pairing.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "systems/video/ecc_affine.hpp"

namespace freehoi {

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

namespace {

// SIFT keypoints and descriptors inside `mask` (dilated a little, so corners on the outline
// count), found on the mask's bounding box grown by a border and returned in frame pixels.
// The border (32 px) holds the blur support and descriptor window of the scales that find
// keypoints on objects of SSv2's size.
void sift_inside(cv::SIFT& sift, const cv::Mat& image, const cv::Mat& mask,
                 std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) {
  static const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
  keypoints.clear();
  descriptors.release();
  cv::Mat grown;
  cv::dilate(mask, grown, kernel);
  const cv::Rect bound = cv::boundingRect(grown);
  if (bound.empty()) return;
  constexpr int kBorder = 32;
  const cv::Rect crop = cv::Rect(bound.x - kBorder, bound.y - kBorder, bound.width + 2 * kBorder,
                                 bound.height + 2 * kBorder) &
                        cv::Rect(0, 0, image.cols, image.rows);
  sift.detectAndCompute(image(crop), grown(crop), keypoints, descriptors);
  for (auto& k : keypoints)
    k.pt += cv::Point2f(static_cast<float>(crop.x), static_cast<float>(crop.y));
}

}  // namespace

Correspondences SiftMatcher::match(const std::string& video_id, int ref_index, const cv::Mat& ref,
                                   const cv::Mat& ref_mask, int, const cv::Mat& image,
                                   const cv::Mat& mask) const {
  thread_local cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  // The reference frame is the same for every candidate of a clip: its keypoints are kept
  // (per thread) until the next clip, reference or reference mask. The mask is compared by
  // content: a buffer freed by one clip may be reused, at the same address, by the next.
  thread_local struct {
    std::string video;
    int index = -1;
    const uchar* data = nullptr;
    cv::Mat mask;
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
  } cached;
  const bool same_mask = !cached.mask.empty() && cached.mask.size() == ref_mask.size() &&
                         cached.mask.type() == ref_mask.type() &&
                         cv::countNonZero(cached.mask != ref_mask) == 0;
  if (cached.video != video_id || cached.index != ref_index || cached.data != ref.data ||
      !same_mask) {
    sift_inside(*sift, ref, ref_mask, cached.keypoints, cached.descriptors);
    cached.video = video_id, cached.index = ref_index, cached.data = ref.data,
    cached.mask = ref_mask.clone();
  }
  const std::vector<cv::KeyPoint>& k1 = cached.keypoints;
  const cv::Mat& d1 = cached.descriptors;
  std::vector<cv::KeyPoint> k2;
  cv::Mat d2;
  sift_inside(*sift, image, mask, k2, d2);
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

Correspondences CorrespondenceFileProvider::match(const std::string& video_id, int ref_index,
                                                  const cv::Mat&, const cv::Mat&, int index,
                                                  const cv::Mat&, const cv::Mat&) const {
  char name[32];
  std::snprintf(name, sizeof name, "%05d_%05d.txt", ref_index, index);
  std::ifstream in(dir_ + "/" + video_id + "/" + name);
  Correspondences c;
  float a, b, x, y;
  while (in >> a >> b >> x >> y) c.ref.emplace_back(a, b), c.other.emplace_back(x, y);
  return c;
}

std::size_t select_hoi_frame(const std::vector<int>& frames, const std::vector<double>& angle,
                             const std::vector<double>& iou, const std::vector<double>& diou,
                             const PairingSettings& s, int* rule) {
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
      if (allowed(i) && (best == n || std::abs(frames[i] - frames[i_max]) <
                                          std::abs(frames[best] - frames[i_max])))
        best = i;
    return best;
  };
  if (min_abs > s.max_min_angle_deg) {
    if (rule) *rule = 1;
    return i_min_angle;
  }
  if (max_abs < s.min_max_angle_deg) {
    if (rule) *rule = 2;
    const std::size_t b =
        closest_to_max([&](std::size_t i) { return std::abs(diou[i]) < s.dt_iou_thres; });
    return b == n ? i_max : b;
  }
  if (rule) *rule = 3;
  return closest_to_max([&](std::size_t i) { return std::abs(angle[i]) < s.max_min_angle_deg; });
}

PairingResult pair_frames(const std::string& video_id, const std::vector<cv::Mat>& frames,
                          ClipMasks& masks, const CorrespondenceProvider& matcher,
                          const PairingSettings& s) {
  PairingResult r;
  const int n = static_cast<int>(frames.size());
  if (n == 0 || masks.frames() != n) {
    r.reason = "no frames, or masks for " + std::to_string(masks.frames()) + " of " +
               std::to_string(n) + " frames";
    return r;
  }
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
  };
  const auto t_period = Clock::now();
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * s.dilate_px + 1, 2 * s.dilate_px + 1});
  // object_only: 1 yes, 0 no, -1 not known yet (the masks cannot touch; whether the object is
  // there is asked only if the frame could be the reference).
  std::vector<signed char> has_object(static_cast<std::size_t>(n), 0),
      object_only(static_cast<std::size_t>(n), -1);
  r.period_iou.assign(static_cast<std::size_t>(n), 0.0);
  double peak = 0;
  for (int t = 0; t < n; ++t) {
    if (!masks.may_touch(t, s.dilate_px)) continue;  // IoU 0: not interacting
    const auto i = static_cast<std::size_t>(t);
    has_object[i] = cv::countNonZero(masks.object(t)) > 0;
    cv::Mat h, o;
    cv::dilate(masks.hand(t), h, kernel);
    cv::dilate(masks.object(t), o, kernel);
    r.period_iou[i] = mask_iou(h, o);
    if (has_object[i]) peak = std::max(peak, r.period_iou[i]);
    object_only[i] = has_object[i] && cv::countNonZero(h & o) == 0;
  }
  r.period_threshold = std::max(s.period_iou, s.period_relative * peak);
  int best_len = 0;
  for (int t = 0, run = 0; t < n; ++t) {
    const auto i = static_cast<std::size_t>(t);
    run = has_object[i] && r.period_iou[i] > r.period_threshold ? run + 1 : 0;
    if (run > best_len) best_len = run, r.period_last = t, r.period_first = t - run + 1;
  }
  auto finish_masks = [&] {
    r.masks_s = masks.seconds_computing();
    r.masks_computed = masks.masks_computed();
  };
  if (best_len == 0) {
    r.reason = "no interaction period (dilated hand and object masks never overlap)";
    finish_masks();
    return r;
  }
  // The reference: the object-only frame closest to the period, the earlier one on a tie; with
  // reference_before, the closest one before the period, and after it only if there is none.
  auto is_object_only = [&](int t) {
    auto& known = object_only[static_cast<std::size_t>(t)];
    if (known < 0) {
      const std::optional<bool> box = masks.has_box(t, MaskKind::kObject);
      known = box == false ? 0 : cv::countNonZero(masks.object(t)) > 0;
    }
    return known > 0;
  };
  if (s.reference_before)
    for (int t = r.period_first - 1; r.ref_frame < 0 && t >= 0; --t)
      if (is_object_only(t)) r.ref_frame = t;
  for (int gap = 1; r.ref_frame < 0 && gap < n; ++gap)
    for (const int t : {r.period_first - gap, r.period_last + gap})
      if (t >= 0 && t < n && is_object_only(t)) {
        r.ref_frame = t;
        break;
      }
  if (r.ref_frame < 0) {
    r.reason = "no object-only frame outside the interaction period";
    finish_masks();
    return r;
  }
  const cv::Mat& ref = frames[static_cast<std::size_t>(r.ref_frame)];
  const cv::Mat ref_mask = masks.object(r.ref_frame);
  finish_masks();
  r.period_s = seconds(t_period) - r.masks_s;
  std::vector<cv::Mat> affines;
  // Frame t's affine A as a candidate of the rule: its rotation and warped-mask IoU.
  auto add_candidate = [&](int t, const cv::Mat& A, const cv::Mat& object) {
    cv::Mat warped;
    cv::warpAffine(ref_mask, warped, A, ref_mask.size(), cv::INTER_NEAREST);
    r.candidates.push_back(t);
    r.angle_deg.push_back(affine_rotation_deg(A));
    r.iou.push_back(mask_iou(warped, object));
    affines.push_back(A);
  };
  const auto t_match = Clock::now();
  for (int t = r.period_first; t <= r.period_last; ++t) {
    const cv::Mat& object = masks.object(t);
    const Correspondences c = matcher.match(video_id, r.ref_frame, ref, ref_mask, t,
                                            frames[static_cast<std::size_t>(t)], object);
    if (static_cast<int>(c.ref.size()) < s.min_matches) continue;
    cv::Mat inliers;
    cv::Mat A = cv::estimateAffine2D(c.ref, c.other, inliers, cv::RANSAC, s.ransac_px);
    if (A.empty() || cv::countNonZero(inliers) < s.min_matches) continue;
    add_candidate(t, A, object);
  }
  // No frame had matches enough (a small, plain object): the dense ECC alignment, for every
  // frame of the period. Only then, so clips that match keep the correspondences' affines.
  if (r.candidates.empty() && s.ecc_fallback) {
    EccAffineSettings es;
    es.min_rho = s.ecc_min_rho;
    for (int t = r.period_first; t <= r.period_last; ++t) {
      const cv::Mat& object = masks.object(t);
      const std::optional<EccAffine> e =
          ecc_affine(ref, ref_mask, frames[static_cast<std::size_t>(t)], object, es, masks.hand(t));
      if (e) add_candidate(t, e->affine, object);
    }
    r.dense_fallback = !r.candidates.empty();
  }
  r.matching_s = seconds(t_match);
  const auto t_select = Clock::now();
  if (r.candidates.empty()) {
    r.reason = s.ecc_fallback ? "no frame of the interaction period matched the reference (too few "
                                "correspondences, no ECC alignment)"
                              : "no frame of the interaction period matched the reference (too few "
                                "correspondences)";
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

PairingResult pair_frames(const std::string& video_id, const std::vector<cv::Mat>& frames,
                          const std::vector<FrameMasks>& masks,
                          const CorrespondenceProvider& matcher, const PairingSettings& settings) {
  ClipMasks given(masks);
  return pair_frames(video_id, frames, given, matcher, settings);
}

}  // namespace freehoi
