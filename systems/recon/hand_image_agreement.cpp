#include "systems/recon/hand_image_agreement.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "systems/render/rasterizer.hpp"

namespace freehoi {

HandImageAgreement keypoint_agreement(const Joints21f& joints_m, const PinholeCamera& camera,
                                      const Keypoints2d& keypoints,
                                      const std::array<double, 21>& confidence,
                                      double min_confidence) {
  HandImageAgreement a;
  std::vector<double> err;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (int k = 0; k < 21; ++k) {
    if (confidence[static_cast<std::size_t>(k)] < min_confidence) continue;
    const Eigen::Vector3d x = joints_m.row(k).cast<double>().transpose();
    if (!(x.z() > 0)) continue;
    const Eigen::Vector2d o = keypoints.row(k).transpose();
    err.push_back((camera.project(x) - o).norm());
    lo = lo.cwiseMin(o), hi = hi.cwiseMax(o);
  }
  a.keypoints = static_cast<int>(err.size());
  if (err.size() < 4) return a;
  const auto mid = err.begin() + static_cast<std::ptrdiff_t>(err.size() / 2);
  std::nth_element(err.begin(), mid, err.end());
  a.keypoint_median_px = *mid;
  a.keypoint_relative = a.keypoint_median_px / std::max(1.0, (hi - lo).norm());
  return a;
}

double visible_hand_mask_iou(const ObjectMesh& hand, const ObjectMesh& object,
                             const PinholeCamera& camera, const cv::Mat& hand_mask) {
  RenderMesh h, o;
  h.vertices = &hand.vertices, h.faces = &hand.faces;
  o.vertices = &object.vertices, o.faces = &object.faces;
  const RenderImages r = render(camera, {h, o});
  const cv::Mat visible = r.mesh_index == 0;
  const cv::Mat observed = hand_mask > 0;
  const double inter = cv::countNonZero(visible & observed);
  const double uni = cv::countNonZero(visible | observed);
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace freehoi
