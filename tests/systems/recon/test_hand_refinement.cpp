// Stage 3's image refinement (systems/recon/hand_refinement.hpp), its L_depth^H term: a synthetic
// scene with known ground truth, the mask, keypoints and metric depth map made from the hand at
// its true place, the refinement started with the hand moved back along its ray.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "product_util.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/mesh/sample_points.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/recon/hand_refinement.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {
namespace {

struct RefinementScene {
  HandModel model = load_hand_model("builtin-right");
  HandPhysics physics = make_hand_physics(model);
  PinholeCamera cam;
  ManoParams truth, start;
  PointsXf truth_vertices;
  cv::Mat depth, mask;
  HandObservation keypoints;

  RefinementScene() {
    cam.fx = cam.fy = 290;
    cam.cx = 159.5, cam.cy = 119.5;
    cam.width = 320, cam.height = 240;
    truth.transl = {0.02f, -0.01f, 0.40f};  // 40 cm in front of the camera
    const HandPose tp = pose_hand(model, truth);
    truth_vertices = tp.vertices;
    RenderMesh rm;
    rm.vertices = &truth_vertices;
    rm.faces = &model.faces;
    depth = render(cam, {rm}).depth;
    mask = depth > 0;
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector3d x = tp.joints.row(j).cast<double>().transpose();
      // A detector's noise, deterministic: up to 2.5 px per axis.
      keypoints.keypoints(j, 0) = cam.fx * x.x() / x.z() + cam.cx + 2.5 * std::sin(1.7 * j + 0.3);
      keypoints.keypoints(j, 1) = cam.fy * x.y() / x.z() + cam.cy + 2.5 * std::cos(2.3 * j + 1.1);
      keypoints.confidence[static_cast<std::size_t>(j)] = 1;
    }
    // The start: 10 mm farther along the ray through the hand's mean vertex. Its image is 2.5 %
    // smaller, which the keypoints and the mask see only weakly.
    const Eigen::Vector3d c = truth_vertices.cast<double>().colwise().mean().transpose();
    start = truth;
    for (int k = 0; k < 3; ++k) start.transl[k] += static_cast<float>(c[k] * 0.015 / c.z());
  }

  bool with_keypoints = false;
  HandRefinementInputs inputs(const cv::Mat* depth_map) const {
    HandRefinementInputs in;
    in.model = &model;
    in.physics = &physics;
    in.camera = cam;
    in.hand_mask = &mask;
    in.keypoints = with_keypoints ? &keypoints : nullptr;
    in.depth = depth_map;
    return in;
  }

  // Mean over the vertices of their camera z less the truth's, metres.
  double z_offset_m(const ManoParams& hand) const {
    return (pose_hand(model, hand).vertices - truth_vertices).col(2).mean();
  }
  // Mean vertex distance to the truth, metres.
  double error_m(const ManoParams& hand) const {
    return (pose_hand(model, hand).vertices - truth_vertices).rowwise().norm().mean();
  }
};

HandRefinementSettings with_depth(double weight) {
  HandRefinementSettings s;
  s.iterations = 40;
  s.depth_weight = weight;
  return s;
}

TEST(HandRefinement, TheDepthTermAloneBringsTheHandToTheSurfaceTheMapSees) {
  const RefinementScene scene;
  ASSERT_NEAR(scene.error_m(scene.start), 0.015, 1e-3);
  HandRefinementSettings only_depth = with_depth(100);
  only_depth.mask_weight = 0;   // no keypoints, no object: L_depth^H alone
  only_depth.step_rad = 0.003;  // nothing else holds the fingers: small turns
  ManoParams hand = scene.start;
  const HandRefinementReport r = refine_hand_in_image(scene.inputs(&scene.depth), hand, only_depth);
  EXPECT_LT(scene.error_m(hand), 0.4 * scene.error_m(scene.start));
  EXPECT_LT(std::abs(scene.z_offset_m(hand)), 0.0015);
  EXPECT_LT(r.final_loss, 0.1 * r.initial_loss);

  // A third of the mask's pixels seeing something 5 cm nearer (beyond depth_outlier_m: an
  // occluder the mask did not leave out) are left out.
  cv::Mat occluded = scene.depth.clone();
  for (int y = 0; y < occluded.rows; ++y)
    for (int x = 0; x < occluded.cols; ++x)
      if (occluded.at<float>(y, x) > 0 && (x + y) % 3 == 0) occluded.at<float>(y, x) -= 0.05f;
  ManoParams partly = scene.start;
  refine_hand_in_image(scene.inputs(&occluded), partly, only_depth);
  EXPECT_LT(scene.error_m(partly), 0.4 * scene.error_m(scene.start));
  EXPECT_LT(std::abs(scene.z_offset_m(partly)), 0.0015);

  // At weight 0 nothing moves the hand.
  ManoParams off = scene.start;
  HandRefinementSettings nothing = only_depth;
  nothing.depth_weight = 0;
  refine_hand_in_image(scene.inputs(&scene.depth), off, nothing);
  EXPECT_NEAR(scene.error_m(off), scene.error_m(scene.start), 1e-4);
}

TEST(HandRefinement, WithTheImageTermsTheDepthTermStillHelps) {
  // The mask and noisy keypoints see the 15 mm along the ray only through the hand's size.
  RefinementScene scene;
  scene.with_keypoints = true;
  ManoParams blind = scene.start, seen = scene.start;
  refine_hand_in_image(scene.inputs(nullptr), blind, with_depth(100));
  refine_hand_in_image(scene.inputs(&scene.depth), seen, with_depth(100));
  EXPECT_LT(scene.error_m(seen), 0.8 * scene.error_m(blind));
  EXPECT_LT(scene.error_m(seen), 0.005);
}

TEST(HandRefinement, ADepthMapOfAnotherSizeIsRefused) {
  const RefinementScene scene;
  const cv::Mat small = cv::Mat::zeros(10, 10, CV_32F);
  ManoParams hand = scene.start;
  EXPECT_THROW(refine_hand_in_image(scene.inputs(&small), hand, with_depth(100)),
               std::invalid_argument);
  const cv::Mat millimetres = cv::Mat::zeros(scene.mask.size(), CV_16U);
  EXPECT_THROW(refine_hand_in_image(scene.inputs(&millimetres), hand, with_depth(100)),
               std::invalid_argument);
}

// 3c's push out: a box behind the hand holds its far side 6 mm deep, while the depth map holds
// the visible side where it is. One pass of 3c's weights leaves it deeper than 2 mm; the extra
// passes, L_pen heavier each time, bring it out.
TEST(HandRefinement, ExtraPassesWithAHeavierPenetrationTermPushTheHandOut) {
  RefinementScene scene;
  scene.with_keypoints = true;
  const Eigen::RowVector3f lo = scene.truth_vertices.colwise().minCoeff(),
                           hi = scene.truth_vertices.colwise().maxCoeff();
  const ObjectMesh box = test::box_mesh({lo.x() - 0.05f, lo.y() - 0.05f, hi.z() - 0.006f},
                                        {hi.x() + 0.05f, hi.y() + 0.05f, hi.z() + 0.1f});
  ASSERT_NEAR(penetration_depth_cm(scene.truth_vertices, box), 0.6, 0.01);
  HandRefinementInputs in = scene.inputs(&scene.depth);
  in.object = &box;
  in.object_points = sample_surface_points(box, 3000, 1).points_m();
  HandRefinementSettings pass;  // 3c's (recon_systems.hpp)
  pass.iterations = 20;
  pass.icp_weight = 0;
  pass.physics.penetration = 1000;
  pass.depth_weight = 100;
  ManoParams one = scene.truth, three = scene.truth;
  const PushOutReport r1 = push_out_in_image(in, one, pass, 0, 10, 0.002);
  const PushOutReport r3 = push_out_in_image(in, three, pass, 2, 10, 0.002);
  std::printf("push out: one pass %.2f mm deep; %d passes %.2f mm deep\n", r1.depth_m * 1e3,
              r3.passes, r3.depth_m * 1e3);
  EXPECT_EQ(r1.passes, 1);
  EXPECT_GT(r1.depth_m, 0.002);
  EXPECT_GT(r3.passes, 1);
  EXPECT_LE(r3.depth_m, 0.002);
  EXPECT_NEAR(r3.depth_m, penetration_depth_cm(pose_hand(scene.model, three).vertices, box) * 0.01,
              1e-9);
  in.object = nullptr;
  EXPECT_THROW(push_out_in_image(in, three, pass, 2, 10, 0.002), std::invalid_argument);
}

// L_prior: its value in closed form at the start, and alone it brings the fingers to its pose.
TEST(HandRefinement, ThePosePriorIsItsClosedFormAndPullsTheFingersToItsPose) {
  RefinementScene scene;
  ManoParams start = scene.truth;  // the fingers 0.1 rad off per component, deterministic
  double sum_sq = 0;
  for (int i = 0; i < 45; ++i) {
    const double d = 0.1 * std::sin(1.3 * i + 0.4);
    start.hand_pose[static_cast<std::size_t>(i)] += static_cast<float>(d);
    sum_sq += static_cast<double>(static_cast<float>(d)) * static_cast<float>(d);
  }
  HandRefinementInputs in = scene.inputs(nullptr);
  in.pose_prior = &scene.truth;
  HandRefinementSettings only_prior;
  only_prior.mask_weight = 0;  // no keypoints, no object, no depth: L_prior alone
  only_prior.pose_prior_weight = 0.1;
  ManoParams hand = start;
  const HandRefinementReport r = refine_hand_in_image(in, hand, only_prior);
  EXPECT_NEAR(r.initial_loss, 0.1 * sum_sq / 15, 1e-9);
  EXPECT_LT(test::joint_angle_deg(hand, scene.truth),
            0.2 * test::joint_angle_deg(start, scene.truth));
  EXPECT_LT(r.final_loss, 0.05 * r.initial_loss);
  // Without a pose to hold, the term is not there.
  in.pose_prior = nullptr;
  ManoParams unheld = start;
  EXPECT_EQ(refine_hand_in_image(in, unheld, only_prior).initial_loss, 0.0);
}

// With the image terms: the fingers start 10 degrees a joint off the truth (HaMeR's noise) and
// the prior holds the start. The mask and the keypoints see some joints well and others barely:
// without the prior, Adam's normalised steps turn the barely seen ones as far as the seen ones.
TEST(HandRefinement, ThePosePriorKeepsTheBarelySeenJointsFromDrifting) {
  RefinementScene scene;
  scene.with_keypoints = true;
  ManoParams start = scene.truth;
  for (int j = 0; j < 15; ++j) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(std::sin(2.1 * j + 0.5), std::cos(1.7 * j), std::sin(0.9 * j + 2))
            .normalized();
    for (int c = 0; c < 3; ++c)
      start.hand_pose[static_cast<std::size_t>(3 * j + c)] +=
          static_cast<float>(10 * M_PI / 180 * axis[c]);
  }
  HandRefinementInputs in = scene.inputs(nullptr);
  in.pose_prior = &start;
  HandRefinementSettings free, held;  // the refinement's r1 pass: mask and keypoints
  held.pose_prior_weight = 0.1;
  ManoParams a = start, b = start;
  refine_hand_in_image(in, a, free);
  refine_hand_in_image(in, b, held);
  std::printf("joints off the truth: start %.2f deg; refined %.2f without the prior, %.2f with\n",
              test::joint_angle_deg(start, scene.truth), test::joint_angle_deg(a, scene.truth),
              test::joint_angle_deg(b, scene.truth));
  EXPECT_LT(test::joint_angle_deg(b, scene.truth), test::joint_angle_deg(a, scene.truth));
}

}  // namespace
}  // namespace freehoi
