// How well the final hand of stage 3 still agrees with the interaction frame it was fitted to.
// Stage 3 ends with moves that do not look at the image (the image-blind push out, contact
// closing): a hand they carried away from its evidence would be stored with nothing to say so.
//
//   keypoint_median_px   median over the keypoints with confidence >= min_confidence of
//                        |pi(J_k) - k_k|, pixels: the final hand's joints J (camera frame,
//                        metres) projected by the camera against the 2D keypoints k
//   keypoint_relative    keypoint_median_px / the keypoints' bounding-box diagonal, pixels per
//                        pixel: the same error as a share of the hand's size on the image
//   mask_iou             IoU of the hand's visible pixels (the hand and the object rendered
//                        together, the nearer surface wins) with the hand mask
#pragma once

#include <array>
#include <limits>
#include <opencv2/core.hpp>

#include "components/object_mesh.hpp"
#include "systems/recon/hand_files.hpp"
#include "systems/render/camera.hpp"

namespace freehoi {

struct HandImageAgreement {
  double keypoint_median_px = std::numeric_limits<double>::quiet_NaN();
  double keypoint_relative = std::numeric_limits<double>::quiet_NaN();
  int keypoints = 0;  // keypoints used (confidence >= min_confidence)
  double mask_iou = std::numeric_limits<double>::quiet_NaN();
};

// joints_m: camera frame (camera's R, t identity), metres, the keypoints' order; keypoints,
// confidence: the 2D observation (pixels, 0..1). NaN figures when fewer than 4 keypoints pass
// min_confidence.
HandImageAgreement keypoint_agreement(const Joints21f& joints_m, const PinholeCamera& camera,
                                      const Keypoints2d& keypoints,
                                      const std::array<double, 21>& confidence,
                                      double min_confidence);

// hand, object: camera frame, metres; hand_mask: CV_8U of the camera's size (non-zero = hand).
double visible_hand_mask_iou(const ObjectMesh& hand, const ObjectMesh& object,
                             const PinholeCamera& camera, const cv::Mat& hand_mask);

}  // namespace freehoi
