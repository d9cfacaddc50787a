#include "systems/recon/hand_depth.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "systems/render/rasterizer.hpp"

namespace freehoi {

HandDepthShift hand_depth_shift(const PinholeCamera& camera, const PointsXf& hand_vertices_m,
                                const FacesXi& faces, const cv::Mat& hand_mask,
                                const cv::Mat& depth_m, int min_pixels) {
  const cv::Size size(camera.width, camera.height);
  if (hand_mask.size() != size || hand_mask.type() != CV_8U)
    throw std::invalid_argument(
        "hand depth: the hand mask is not an 8-bit image of the frame's size");
  if (depth_m.size() != size || depth_m.type() != CV_32F)
    throw std::invalid_argument(
        "hand depth: the depth map is not a float image of the frame's size");
  RenderMesh hand;
  hand.vertices = &hand_vertices_m;
  hand.faces = &faces;
  const cv::Mat z = render(camera, {hand}).depth;
  std::vector<double> differences;
  for (int y = 0; y < z.rows; ++y)
    for (int x = 0; x < z.cols; ++x)
      if (hand_mask.at<std::uint8_t>(y, x) && z.at<float>(y, x) > 0 && depth_m.at<float>(y, x) > 0)
        differences.push_back(static_cast<double>(depth_m.at<float>(y, x)) - z.at<float>(y, x));
  HandDepthShift r;
  r.pixels = static_cast<int>(differences.size());
  if (r.pixels < min_pixels) return r;
  const auto mid = differences.begin() + static_cast<std::ptrdiff_t>(differences.size() / 2);
  std::nth_element(differences.begin(), mid, differences.end());
  r.shift_m = *mid;
  const Eigen::Vector3d c = hand_vertices_m.cast<double>().colwise().mean().transpose();
  r.move_m = c * (r.shift_m / c.z());
  r.applied = true;
  return r;
}

}  // namespace freehoi
