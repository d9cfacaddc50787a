// The camera's focal length from a metric depth map and the hand: freehoi's addition, for the
// HaMeR files whose focal is HaMeR's crop convention (5000/256 * max(W, H)) and so says nothing
// of the camera (hand_init.hpp, HandInitSettings::focal_from_depth).
//
// A hand of known metric shape at depth Z images at a size proportional to f / Z. The depth map
// gives Z; the 2D keypoints u_j (pixels) give the size; the observation gives the shape (betas)
// and a start for the pose. From f_0 = the observation's focal, each round at focal f:
//   1. the observation refocused to f (refocus_hand: the same image, the hand on f's rays) and
//      fitted to the keypoints through f (fit_hand_to_keypoints from it: its pose prior keeps
//      the observation's pose where the keypoints do not say otherwise), so that the fingers
//      bend as the keypoints show and the hand sits on their rays;
//   2. moved along the ray through its mean vertex to the depth the map sees over the hand
//      mask (hand_depth_shift);
//   3. its 21 keypoints X_j there (camera frame, metres) give p_j = (x_j / z_j, y_j / z_j);
//   4. the next focal: argmin over f' and an image offset c of  sum_j w_j |f' p_j + c - u_j|^2
//        f' = sum_j w_j (u_j - u_mean) . (p_j - p_mean) / sum_j w_j |p_j - p_mean|^2
//      with w_j the keypoints' confidence and the w-weighted means;
// until f moves by less than `tolerance` of itself (three to five rounds).
// The observation's translation does not enter (step 1 fits x and y to the keypoints, step 2
// takes the map's depth), so the error of HaMeR's translation does not reach the focal. Step
// 1's fit matters: sized by HaMeR's own finger pose (10 degrees a joint of noise), the focal came
// out 3.7 % short in the median on the bench's 24 clips, 1.3 % (mean |error|) with the fit.
// Square pixels; principal point at the image centre, as everywhere in reconstruction.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "systems/hand/hand_model.hpp"
#include "systems/recon/hand_files.hpp"
#include "systems/render/camera.hpp"

namespace freehoi {

struct FocalFromDepth {
  // false when the depth map sees fewer than min_depth_pixels of the hand mask, fewer than
  // min_keypoints keypoints have confidence >= min_confidence, or the estimate lies outside
  // [min_factor, max_factor] * max(W, H): then focal_px is 0 and the caller keeps its guess.
  bool applied = false;
  double focal_px = 0;      // the estimate, pixels
  double hand_depth_m = 0;  // the keypoints' mean depth once the hand is at the map's depth
  int depth_pixels = 0;     // pixels of the depth median (hand_depth_shift)
  int keypoints = 0;        // keypoints used
  double rms_px = 0;        // their residual at the estimate
  int rounds = 0;
};

struct FocalFromDepthSettings {
  double min_confidence = 0.1;
  int min_keypoints = 6;
  int min_depth_pixels = 20;
  double min_factor = 0.25;
  double max_factor = 4.0;
  // Step 1's fit; false sizes the hand by the observation's own pose, on the rays of its own
  // translation (the measurement the header compares against).
  bool fit_keypoints = true;
  double tolerance = 1e-3;  // relative change of f that ends the rounds
  int max_rounds = 10;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("min_confidence", s.min_confidence, "keypoints below this confidence are left out");
    v("min_keypoints", s.min_keypoints, "confident keypoints needed");
    v("min_depth_pixels", s.min_depth_pixels, "depth pixels under the hand needed");
    v("min_factor", s.min_factor, "smallest focal accepted, a share of max(W, H)");
    v("max_factor", s.max_factor, "largest focal accepted, a share of max(W, H)");
    v("fit_keypoints", s.fit_keypoints,
      "step 1 fits the hand to the keypoints (false: the observation's pose)");
    v("tolerance", s.tolerance, "relative change of f that ends the rounds");
    v("max_rounds", s.max_rounds, "rounds at most");
  }
};

// frame: the frame's size and principal point (fx, fy unused); obs: the hand in the camera
// frame with the focal it was made with (obs.focal_px > 0); keypoints_px, confidence: the 2D
// keypoints to size the hand by (OpenPose's when given, else the observation's own), common
// 21-keypoint order; hand_mask: CV_8U, the frame's size; depth_m: CV_32F metres, 0 = none.
// Throws std::invalid_argument when obs.focal_px is not positive or an image is not the
// frame's size.
FocalFromDepth focal_from_hand_depth(const HandModel& model, const HandObservation& obs,
                                     const Keypoints2d& keypoints_px,
                                     const std::array<double, 21>& confidence,
                                     const PinholeCamera& frame, const cv::Mat& hand_mask,
                                     const cv::Mat& depth_m,
                                     const FocalFromDepthSettings& settings = {});

}  // namespace freehoi
