// The hand's distance from a metric depth map (systems/recon/hand_depth.hpp): a synthetic
// scene with known ground truth, the depth map rendered from the hand at its true place.
#include <gtest/gtest.h>

#include "systems/hand/hand_model.hpp"
#include "systems/recon/hand_depth.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {
namespace {

TEST(HandDepth, MovesTheHandAlongItsRayToTheDepthTheMapSees) {
  const HandModel model = load_hand_model("builtin-right");
  PinholeCamera cam;
  cam.fx = cam.fy = 290;
  cam.cx = 159.5, cam.cy = 119.5;
  cam.width = 320, cam.height = 240;
  ManoParams start;
  start.transl = {0.02f, -0.01f, 0.40f};  // 40 cm in front of the camera
  const PointsXf v0 = pose_hand(model, start).vertices;
  const Eigen::Vector3d c = v0.cast<double>().colwise().mean().transpose();
  // The truth: 18 mm farther along the ray through the hand's mean vertex.
  const double true_shift = 0.018;
  ManoParams truth = start;
  for (int k = 0; k < 3; ++k) truth.transl[k] += static_cast<float>(c[k] * true_shift / c.z());
  const PointsXf vt = pose_hand(model, truth).vertices;
  RenderMesh rm;
  rm.vertices = &vt;
  rm.faces = &model.faces;
  const cv::Mat depth = render(cam, {rm}).depth;
  cv::Mat mask = depth > 0;

  const HandDepthShift s = hand_depth_shift(cam, v0, model.faces, mask, depth);
  ASSERT_TRUE(s.applied);
  EXPECT_GT(s.pixels, 500);
  EXPECT_NEAR(s.shift_m, true_shift, 1e-3);
  const Eigen::Vector3d want = c * true_shift / c.z();
  EXPECT_LT((s.move_m - want).norm(), 1e-3);
  // Moved by it, every vertex is within a millimetre of the truth.
  const PointsXf moved = (v0.cast<double>().rowwise() + s.move_m.transpose()).cast<float>();
  EXPECT_LT((moved - vt).rowwise().norm().maxCoeff(), 1e-3f);

  // A fifth of the mask's pixels showing something 5 cm nearer (an occluder the mask did not leave
  // out) do not move the median far; no pixels at all leave the hand where it is.
  cv::Mat occluded = depth.clone();
  for (int y = 0; y < occluded.rows; ++y)
    for (int x = 0; x < occluded.cols / 2 + 10; ++x)
      if (occluded.at<float>(y, x) > 0 && (x + y) % 3 == 0) occluded.at<float>(y, x) -= 0.05f;
  EXPECT_NEAR(hand_depth_shift(cam, v0, model.faces, mask, occluded).shift_m, true_shift, 3e-3);
  const HandDepthShift none =
      hand_depth_shift(cam, v0, model.faces, cv::Mat::zeros(240, 320, CV_8U), depth);
  EXPECT_FALSE(none.applied);
  EXPECT_EQ(none.move_m, Eigen::Vector3d::Zero());
  EXPECT_THROW(hand_depth_shift(cam, v0, model.faces, cv::Mat::zeros(10, 10, CV_8U), depth),
               std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
