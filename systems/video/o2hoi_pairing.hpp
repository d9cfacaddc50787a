// O2HOI frame pairing (appendix, "Acquisition of O2HOI Frame Pairs"), as the paper states it:
//   1. interaction period T_HOI: the longest run of consecutive frames where the IoU of the hand
//      and object masks, each dilated by dilate_px, exceeds the threshold
//        max(period_iou, period_relative * the clip's largest such IoU).
//      The paper's "predefined threshold" has no value. An absolute one alone admits the
//      approach: the dilated masks touch a frame before the hand does (IoU 0.02-0.04 against
//      0.08-0.22 in contact on the synthetic clips, 0.02 for a fingertip poke), and the
//      selection below then often picks that frame, a hand not yet on the object. Half the
//      clip's peak overlap keeps the frames in contact;
//      reference frame: the object-only frame (object mask present, dilated masks disjoint)
//      closest in time to T_HOI (the earlier one on a tie). With reference_before (default)
//      the closest one before T_HOI is taken, and one after only when there is none before:
//      before the hand arrives the object stands as the interaction finds it, while after it
//      has been pushed, turned or set down elsewhere, and the selection wants the least
//      change between I_ref and I_hoi. (An object-centred mesh made from I_ref, as InstantMesh
//      makes it, also faces the way the object faced there.)
//   2. for each t in T_HOI: correspondences between I_ref and I_t inside the object masks, a
//      RANSAC affine A_t (cv::estimateAffine2D), the rotation theta_t of the polar part
//      (SVD: R = U V^T of A_t[0:2, 0:2]), IoU_t = IoU(warpAffine(M_ref, A_t), M_t) and its
//      change dIoU_t (backward difference; forward for the first frame);
//   3. selection, with i_max = argmax_t IoU_t (the paper leaves i_max undefined; this is the
//      frame the reference mask fits best):
//        min |theta| > MAX_MIN_ANGLE            -> argmin |theta_t|
//        max |theta| < MIN_MAX_ANGLE            -> the stable frame (|dIoU| < DT_IOU_THRES)
//                                                  closest to i_max (i_max if none is stable)
//        otherwise                              -> among |theta_t| < MAX_MIN_ANGLE, the closest
//                                                  to i_max
//      Frames with too few correspondences for an affine are left out of the rule. When no
//      frame has enough, every frame of T_HOI is aligned densely (ECC, ecc_affine.hpp) instead.
//   4. M_inpaint = warpAffine(M_ref, A_hoi).
// Correspondences come from a provider: SIFT with Lowe's ratio test (built-in default, a
// stand-in for RoMa) or a file adapter for matches computed outside.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "systems/video/masks.hpp"

namespace freehoi {

struct PairingSettings {
  int dilate_px = 5;  // "expanded by several pixels"
  // IoU of the dilated masks that counts as interaction (the paper gives no value; a fingertip
  // touching the object gives 0.015-0.02 on the synthetic clips).
  double period_iou = 0.01;
  // ... and the fraction of the clip's largest dilated-mask IoU that counts (0: period_iou
  // alone, which takes in the approach frame). 0.5 puts T_HOI on the ground truth's contact frames
  // of the 24 synthetic clips (their mask files, measured with numpy) and of the six clips the
  // tests render.
  double period_relative = 0.5;
  bool reference_before = true;  // step 1: prefer a reference before T_HOI (false: the closest)
  double max_min_angle_deg = 1;  // MAX_MIN_ANGLE
  double min_max_angle_deg = 5;  // MIN_MAX_ANGLE
  double dt_iou_thres = 0.02;    // DT_IOU_THRES
  double ransac_px = 3;          // RANSAC reprojection threshold
  int min_matches = 6;
  // When no frame of T_HOI has min_matches correspondences, align densely instead
  // (ecc_affine.hpp) and keep the frames whose correlation reaches ecc_min_rho.
  bool ecc_fallback = true;
  double ecc_min_rho = 0.95;  // EccAffineSettings::min_rho

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("dilate_px", s.dilate_px, "\"expanded by several pixels\"");
    v("period_iou", s.period_iou, "dilated-mask IoU that counts as interaction");
    v("period_relative", s.period_relative,
      "... and its share of the clip's largest; 0 = period_iou alone");
    v("reference_before", s.reference_before,
      "step 1: prefer a reference before T_HOI (false: the closest)");
    v("max_min_angle_deg", s.max_min_angle_deg, "MAX_MIN_ANGLE");
    v("min_max_angle_deg", s.min_max_angle_deg, "MIN_MAX_ANGLE");
    v("dt_iou_thres", s.dt_iou_thres, "DT_IOU_THRES");
    v("ransac_px", s.ransac_px, "RANSAC reprojection threshold");
    v("min_matches", s.min_matches, "correspondences a frame needs");
    v("ecc_fallback", s.ecc_fallback, "align densely (ECC) where no frame has min_matches matches");
    v("ecc_min_rho", s.ecc_min_rho, "EccAffineSettings::min_rho");
  }
};

struct Correspondences {
  std::vector<cv::Point2f> ref, other;
};

class CorrespondenceProvider {
 public:
  virtual ~CorrespondenceProvider() = default;
  virtual std::string name() const = 0;
  virtual Correspondences match(const std::string& video_id, int ref_index, const cv::Mat& ref,
                                const cv::Mat& ref_mask, int index, const cv::Mat& image,
                                const cv::Mat& mask) const = 0;
};

// SIFT keypoints inside each (dilated) object mask, brute-force matching, ratio test 0.75.
// SIFT runs on the mask's bounding box plus a border, not the whole frame: its pyramid costs
// per pixel of the image it is given, and keypoints outside the mask are dropped anyway.
class SiftMatcher final : public CorrespondenceProvider {
 public:
  explicit SiftMatcher(double ratio = 0.75) : ratio_(ratio) {}
  std::string name() const override { return "sift-ratio-test (stand-in for RoMa)"; }
  Correspondences match(const std::string& video_id, int ref_index, const cv::Mat& ref,
                        const cv::Mat& ref_mask, int index, const cv::Mat& image,
                        const cv::Mat& mask) const override;

 private:
  double ratio_;
};

// Matches computed outside: DIR/<video id>/<ref:05d>_<t:05d>.txt, one "x_ref y_ref x_t y_t"
// line per correspondence (pixels). A missing file means no matches.
class CorrespondenceFileProvider final : public CorrespondenceProvider {
 public:
  explicit CorrespondenceFileProvider(std::string dir) : dir_(std::move(dir)) {}
  std::string name() const override { return "correspondence files in " + dir_; }
  Correspondences match(const std::string& video_id, int ref_index, const cv::Mat&, const cv::Mat&,
                        int index, const cv::Mat&, const cv::Mat&) const override;

 private:
  std::string dir_;
};

struct PairingResult {
  bool ok = false;
  std::string reason;  // why no pair, when !ok
  int period_first = -1;
  int period_last = -1;
  int ref_frame = -1;
  int hoi_frame = -1;
  cv::Mat affine_hoi;           // 2x3 CV_64F, reference pixels -> interaction pixels
  std::vector<int> candidates;  // frames of T_HOI that got an affine
  std::vector<double> angle_deg, iou, diou;
  std::vector<double> period_iou;  // dilated hand-object IoU of every frame (0: masks apart)
  double period_threshold = 0;     // the IoU T_HOI's frames exceed (step 1)
  cv::Mat inpaint_mask;            // CV_8U
  int rule = 0;                    // which case of the selection rule chose (1, 2, 3)
  bool dense_fallback = false;     // the affines are ECC's (no frame had matches enough)
  // Time spent per stage (seconds): computing masks (only those the pairing asked for), the
  // interaction period and reference frame, matching and affines, selection.
  double masks_s = 0;
  double period_s = 0;
  double matching_s = 0;
  double selection_s = 0;
  int masks_computed = 0;  // hand and object masks the provider was asked for
};

// Rotation (degrees) of the polar part of a 2x3 affine's linear block.
double affine_rotation_deg(const cv::Mat& affine);
double mask_iou(const cv::Mat& a, const cv::Mat& b);

// The selection rule alone (step 3), on per-candidate series; returns the position in the
// series, and the rule case in *rule.
std::size_t select_hoi_frame(const std::vector<int>& frames, const std::vector<double>& angle_deg,
                             const std::vector<double>& iou, const std::vector<double>& diou,
                             const PairingSettings& settings, int* rule = nullptr);

// Pairs one clip. Masks are asked for only where the pairing needs them: every frame whose
// masks may touch (ClipMasks::may_touch), then object masks outward from the period until the
// reference frame is found. The result is the same as with every mask computed up front.
PairingResult pair_frames(const std::string& video_id, const std::vector<cv::Mat>& frames,
                          ClipMasks& masks, const CorrespondenceProvider& matcher,
                          const PairingSettings& settings = {});
// The same with every frame's masks given.
PairingResult pair_frames(const std::string& video_id, const std::vector<cv::Mat>& frames,
                          const std::vector<FrameMasks>& masks,
                          const CorrespondenceProvider& matcher,
                          const PairingSettings& settings = {});

}  // namespace freehoi
