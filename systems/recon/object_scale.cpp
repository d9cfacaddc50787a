#include "systems/recon/object_scale.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "systems/render/rasterizer.hpp"

namespace freehoi {

ObjectScaleResult object_scale(const ObjectMesh& canonical, const ObjectPose& pose,
                               const ObjectMesh& hand, const PinholeCamera& camera,
                               const cv::Mat& hand_mask, const cv::Mat& inpaint,
                               const ObjectScaleSettings& s) {
  ObjectMesh unit = canonical;
  unit.vertices =
      ((canonical.vertices.cast<double>() * pose.R.transpose()).rowwise() + pose.t.transpose())
          .cast<float>();
  RenderMesh om, hm;
  om.vertices = &unit.vertices;
  om.faces = &unit.faces;
  hm.vertices = &hand.vertices;
  hm.faces = &hand.faces;
  const cv::Mat zo = render(camera, {om}).depth, zh = render(camera, {hm}).depth;
  std::vector<double> ratios;
  for (int y = 0; y < hand_mask.rows; ++y)
    for (int x = 0; x < hand_mask.cols; ++x)
      if (hand_mask.at<std::uint8_t>(y, x) && inpaint.at<std::uint8_t>(y, x) &&
          zo.at<float>(y, x) > 0 && zh.at<float>(y, x) > 0)
        ratios.push_back((zh.at<float>(y, x) + s.hand_thickness_m) / zo.at<float>(y, x));
  ObjectScaleResult r;
  r.covered = ratios.size() >= 5;
  if (!r.covered) {
    // The hand beside the object's outline: its depth there against the object's nearest depth.
    cv::Mat near;
    cv::dilate(
        inpaint, near,
        cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * s.near_px + 1, 2 * s.near_px + 1}));
    std::vector<float> object_z;
    for (int y = 0; y < zo.rows; ++y)
      for (int x = 0; x < zo.cols; ++x)
        if (zo.at<float>(y, x) > 0) object_z.push_back(zo.at<float>(y, x));
    ratios.clear();
    if (!object_z.empty()) {
      std::nth_element(object_z.begin(),
                       object_z.begin() + static_cast<std::ptrdiff_t>(object_z.size() / 2),
                       object_z.end());
      const double mid = object_z[object_z.size() / 2];
      for (int y = 0; y < hand_mask.rows; ++y)
        for (int x = 0; x < hand_mask.cols; ++x)
          if (hand_mask.at<std::uint8_t>(y, x) && near.at<std::uint8_t>(y, x) &&
              zh.at<float>(y, x) > 0)
            ratios.push_back(zh.at<float>(y, x) / mid);
    }
  }
  if (ratios.empty())
    throw std::invalid_argument("the hand is nowhere near the object in the interaction frame");
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2),
                   ratios.end());
  r.lambda = ratios[ratios.size() / 2];
  r.pixels = static_cast<int>(ratios.size());
  return r;
}

ObjectScaleResult object_scale_from_depth(const ObjectMesh& canonical, const ObjectPose& pose,
                                          const PinholeCamera& camera, const cv::Mat& depth_m,
                                          const cv::Mat& hand_mask, const cv::Mat& inpaint,
                                          int min_pixels) {
  ObjectMesh unit = canonical;
  unit.vertices =
      ((canonical.vertices.cast<double>() * pose.R.transpose()).rowwise() + pose.t.transpose())
          .cast<float>();
  RenderMesh om;
  om.vertices = &unit.vertices;
  om.faces = &unit.faces;
  const cv::Mat zo = render(camera, {om}).depth;
  std::vector<double> ratios;
  for (int y = 0; y < zo.rows; ++y)
    for (int x = 0; x < zo.cols; ++x)
      if (inpaint.at<std::uint8_t>(y, x) && !hand_mask.at<std::uint8_t>(y, x) &&
          zo.at<float>(y, x) > 0 && depth_m.at<float>(y, x) > 0)
        ratios.push_back(depth_m.at<float>(y, x) / zo.at<float>(y, x));
  ObjectScaleResult r;
  r.pixels = static_cast<int>(ratios.size());
  if (r.pixels < min_pixels) return r;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2),
                   ratios.end());
  r.lambda = ratios[ratios.size() / 2];
  r.covered = true;
  return r;
}

}  // namespace freehoi
