// The hand's distance from a metric depth map: freehoi's addition to stage 3 (the paper's
// L_align has no depth term; its depth maps serve camera alignment only).
//
// The hand mask and the 2D keypoints fix where the hand is in the image and how it is posed,
// but its distance along the camera's rays only through its apparent size. A metric depth map
// D of I_hoi (RGB-D, or a metric depth estimator; metres, 0 = none) sees the visible hand's
// surface, so the hand is moved along the ray through its mean vertex c until its rendered
// depth z_hand agrees with D over the hand mask:
//   shift = median over the pixels p of the hand mask where the hand renders of
//           D(p) - z_hand(p)                                       (metres)
//   move  = c * shift / c_z  (added to the hand's translation: every vertex moves by `move`,
//           its camera z by `shift`; the image of c stays where it is)
// The median keeps the pixels where the mask and the render disagree (the hand's outline, a
// finger the keypoints misplace) from pulling it.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/field.hpp"
#include "systems/render/camera.hpp"

namespace freehoi {

struct HandDepthShift {
  bool applied = false;  // false when fewer than min_pixels pixels have both depths
  int pixels = 0;        // pixels of the median
  double shift_m = 0;    // along the camera's z, metres
  Eigen::Vector3d move_m = Eigen::Vector3d::Zero();  // add to the hand's translation
};

// camera: intrinsics, the camera frame is the world; hand_vertices_m, faces: the posed hand in
// the camera frame (metres); hand_mask: CV_8U, the frame's size; depth_m: CV_32F metres.
// Throws std::invalid_argument when the mask or the depth map is not the camera's size.
HandDepthShift hand_depth_shift(const PinholeCamera& camera, const PointsXf& hand_vertices_m,
                                const FacesXi& faces, const cv::Mat& hand_mask,
                                const cv::Mat& depth_m, int min_pixels = 20);

}  // namespace freehoi
