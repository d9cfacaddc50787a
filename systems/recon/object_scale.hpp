// The object's metric scale (paper §3.2, between stages 2 and 3). Silhouettes fix the object's
// pose only up to a scale along the camera's rays: x_cam = lambda (R c + t) projects alike for
// every lambda (metres per canonical unit). The hand is metric (its model has a size, and
// stage 1 placed it in the camera). A WildO2 sample is a hand touching its object, and where
// the visible hand covers the object in the interaction frame (hand mask and M_inpaint) the
// object's surface lies just behind the hand: at the hand's visible depth plus about the
// hand's thickness. So
//   lambda = median over those pixels of (z_hand(p) + thickness) / z_object,1(p)
// with z_hand the hand's rendered depth and z_object,1 the object's at lambda = 1. When the
// hand covers none of the object (it touches only the outline), the pixels of the hand within
// `near_px` of M_inpaint are used, at the hand's depth.
#pragma once

#include <opencv2/core.hpp>

#include "components/object_mesh.hpp"
#include "engine/field.hpp"
#include "systems/recon/camera_alignment.hpp"
#include "systems/render/camera.hpp"

namespace freehoi {

struct ObjectScaleSettings {
  double hand_thickness_m = 0.015;  // palm and finger thickness, metres
  int near_px = 6;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("hand_thickness_m", s.hand_thickness_m, "palm and finger thickness, metres");
    v("near_px", s.near_px, "px: with no covered pixel, the hand's pixels this near M_inpaint");
  }
};

struct ObjectScaleResult {
  double lambda = 0;     // metres per canonical unit
  bool covered = false;  // from pixels where the hand covers the object (else the fallback)
  int pixels = 0;
};

// canonical: the canonical mesh; hand: posed hand mesh in the camera frame (metres); camera:
// intrinsics; hand_mask, inpaint: CV_8U. Throws std::invalid_argument when the hand is
// nowhere near the object in the image.
ObjectScaleResult object_scale(const ObjectMesh& canonical, const ObjectPose& pose,
                               const ObjectMesh& hand, const PinholeCamera& camera,
                               const cv::Mat& hand_mask, const cv::Mat& inpaint,
                               const ObjectScaleSettings& settings = {});

// With a metric depth map D of I_hoi (metres, 0 = none: an RGB-D frame or a metric depth
// estimator; the depth adapter's 16-bit PNGs are millimetres) the scale needs no hand:
//   lambda = median over the object's visible pixels (M_inpaint minus the hand mask) of
//            D(p) / z_object,1(p)
// Returns lambda = 0 (and pixels < min_pixels) when too few pixels have both depths.
ObjectScaleResult object_scale_from_depth(const ObjectMesh& canonical, const ObjectPose& pose,
                                          const PinholeCamera& camera, const cv::Mat& depth_m,
                                          const cv::Mat& hand_mask, const cv::Mat& inpaint,
                                          int min_pixels = 20);

}  // namespace freehoi
