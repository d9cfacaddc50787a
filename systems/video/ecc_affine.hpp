// A dense affine between the reference frame and an interaction frame, for objects that give
// too few keypoint matches (little texture, small at 240p, half hidden by the hand): OpenCV's
// ECC image alignment (Evangelidis & Psarakis 2008, cv::findTransformECC), which maximises the
// enhanced correlation coefficient
//   rho(A) = <t - mean t, w - mean w> / (|t - mean t| |w - mean w|),   w(x) = I(A x),
// over the reference's grey values t (the box around its object mask, grown by a few pixels)
// and the interaction frame's values w taken through A, counting only the pixels x whose
// A x lies in the interaction frame's object mask (the hand, which hides part of the object,
// is left out with it). A maps reference pixels to interaction pixels, as O2HOI's A_t does.
//
// Two starts, each a translation d (the object moves, little turns), and the one that reaches
// the higher rho is kept:
//   - the translation between the two masks' centroids;
//   - the mask fit (mask_fit_translation): the d maximising  sum_x M_ref(x) S(x + d),  with
//     S = +1 on the interaction frame's object mask, 0 on its hand mask (the object may lie
//     hidden there), -1 elsewhere (cv::matchTemplate, TM_CCORR, over every d that keeps the
//     reference's box in the frame). Where the hand hides much of the object, the visible
//     part's centroid is far from the whole object's: on the bench's two lifts of the small
//     horse (about 700 pixels, 18-63 % hidden) the centroid start was 5-12 px off and ECC's
//     first step failed in every frame ("the correlation is going to be minimized"); from the
//     mask fit it reached rho 0.74-0.99.
// From a start, first a rigid (Euclidean) fit, then a full affine from it, one step at a time
// while rho rises. The result is kept when rho is at least min_rho and A's linear part is a
// plausible view change (scale within [1/2, 2]).
// This is a stand-in's fallback, not the paper's: RoMa matches densely and needs none.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

namespace freehoi {

struct EccAffineSettings {
  // The correlation an alignment must reach (1: identical pixels up to gain and offset). The
  // test's plain object reaches 0.999. The lifted horse of the bench's synthetic clips, mostly
  // hidden in the hand, reached 0.96 and 0.98 in 2 of its 15 frames of contact, and its camera
  // was then found within 1.7 degrees (before synth-clips kept the grip's fingers
  // out of the horse). (Run to convergence instead of step by step, one frame reached 0.91 and
  // the camera was 19 degrees off.) Since the mask-fit start, the 24-clip bench's two lifts
  // both pair, their cameras 2.32 and 1.55 degrees off.
  double min_rho = 0.95;
  int iterations = 100;  // most steps per stage (rigid, then affine)
  int border_px = 4;     // the reference box grown by this much

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("min_rho", s.min_rho,
      "correlation an alignment must reach (1: identical up to gain and offset)");
    v("iterations", s.iterations, "most steps per stage (rigid, then affine)");
    v("border_px", s.border_px, "the reference box grown by this much");
  }
};

struct EccAffine {
  cv::Mat affine;  // 2x3 CV_64F, reference pixels -> interaction pixels
  double rho = 0;  // the correlation reached
};

// The mask fit's translation d (pixels, reference -> interaction frame), the sum above over
// the reference mask's bounding box. ref_mask, mask, hand_mask: CV_8U, frame-sized, non-zero
// inside; ref_mask not empty; hand_mask may be empty (every pixel outside the object mask then
// counts as background).
cv::Point2d mask_fit_translation(const cv::Mat& ref_mask, const cv::Mat& mask,
                                 const cv::Mat& hand_mask);

// ref, image: 8-bit BGR or grey frames of one size; ref_mask, mask: CV_8U object masks (non-zero
// = object); hand_mask: the interaction frame's CV_8U hand mask, or empty. nullopt when a mask
// is empty, ECC does not converge from either start, or the result fails the checks above.
std::optional<EccAffine> ecc_affine(const cv::Mat& ref, const cv::Mat& ref_mask,
                                    const cv::Mat& image, const cv::Mat& mask,
                                    const EccAffineSettings& settings = {},
                                    const cv::Mat& hand_mask = cv::Mat());

}  // namespace freehoi
