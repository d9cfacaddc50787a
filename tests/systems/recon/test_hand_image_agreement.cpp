// The final hand against the image (hand_image_agreement.hpp): the keypoint error in closed form,
// and the visible-mask IoU of a box in front of and behind another.
#include <gtest/gtest.h>

#include <cmath>

#include "product_util.hpp"
#include "systems/recon/hand_image_agreement.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {
namespace {

PinholeCamera camera_320x240() {
  PinholeCamera cam;
  cam.fx = cam.fy = 300, cam.cx = 159.5, cam.cy = 119.5, cam.width = 320, cam.height = 240;
  return cam;
}

TEST(HandImageAgreement, KeypointErrorIsTheMedianOfTheConfidentOnes) {
  const PinholeCamera cam = camera_320x240();
  Joints21f joints;
  Keypoints2d kp;
  std::array<double, 21> conf{};
  for (int k = 0; k < 21; ++k) {
    joints.row(k) << 0.01f * static_cast<float>(k % 5), 0.012f * static_cast<float>(k / 5), 0.5f;
    const Eigen::Vector2d u(cam.fx * joints(k, 0) / 0.5 + cam.cx,
                            cam.fy * joints(k, 1) / 0.5 + cam.cy);
    // 16 confident keypoints 5 px off (3, 4), 5 unsure ones 100 px off.
    const bool sure = k < 16;
    kp.row(k) = (u + (sure ? Eigen::Vector2d(3, 4) : Eigen::Vector2d(100, 0))).transpose();
    conf[static_cast<std::size_t>(k)] = sure ? 0.9 : 0.2;
  }
  const HandImageAgreement a = keypoint_agreement(joints, cam, kp, conf, 0.5);
  EXPECT_EQ(a.keypoints, 16);
  EXPECT_NEAR(a.keypoint_median_px, 5.0, 1e-9);
  // The confident keypoints' box: x over 5 columns of 0.01 m at 0.5 m (4 * 6 px), y over rows
  // 0..3 of 0.012 m (3 * 7.2 px).
  EXPECT_NEAR(a.keypoint_relative, 5.0 / std::hypot(24.0, 21.6), 1e-6);
  // Too few confident keypoints: no figure.
  for (int k = 3; k < 21; ++k) conf[static_cast<std::size_t>(k)] = 0.1;
  EXPECT_TRUE(std::isnan(keypoint_agreement(joints, cam, kp, conf, 0.5).keypoint_relative));
}

TEST(HandImageAgreement, AHandBehindTheObjectShowsNoneOfItsMask) {
  const PinholeCamera cam = camera_320x240();
  const ObjectMesh hand = test::box_mesh({-0.02f, -0.02f, 0.40f}, {0.02f, 0.02f, 0.42f});
  const ObjectMesh object_behind = test::box_mesh({-0.1f, -0.1f, 0.5f}, {0.1f, 0.1f, 0.6f});
  const ObjectMesh object_in_front = test::box_mesh({-0.1f, -0.1f, 0.2f}, {0.1f, 0.1f, 0.3f});
  RenderMesh h;
  h.vertices = &hand.vertices, h.faces = &hand.faces;
  const cv::Mat mask = render(cam, {h}).mask;
  ASSERT_GT(cv::countNonZero(mask), 100);
  EXPECT_DOUBLE_EQ(visible_hand_mask_iou(hand, object_behind, cam, mask), 1.0);
  EXPECT_DOUBLE_EQ(visible_hand_mask_iou(hand, object_in_front, cam, mask), 0.0);
}

}  // namespace
}  // namespace freehoi
