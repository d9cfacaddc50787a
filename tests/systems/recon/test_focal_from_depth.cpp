// The camera's focal from a metric depth map and the hand (systems/recon/focal_from_depth.hpp):
// a synthetic scene with known ground truth. The depth map and the mask are rendered from the
// true hand through the true camera; the keypoints are its projection (exact, or with 2 px of
// noise); the observation is the true hand, up to 3 cm off in depth and 1 cm sideways,
// re-expressed for HaMeR's crop focal, as a HaMeR file holds it.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "systems/hand/hand_model.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/recon/focal_from_depth.hpp"
#include "systems/recon/hand_init.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {
namespace {

struct FocalScene {
  HandModel model = load_hand_model("builtin-right");
  PinholeCamera cam;
  ManoParams truth;
  cv::Mat depth, mask;
  Keypoints2d keypoints = Keypoints2d::Zero();
  std::array<double, 21> confidence{};

  FocalScene(double focal_px, double noise_px) {
    cam.fx = cam.fy = focal_px;
    cam.cx = 159.5, cam.cy = 119.5;
    cam.width = 320, cam.height = 240;
    truth.global_rot = {0.4f, -0.9f, 0.3f};
    truth.hand_pose = bent(0.4);
    truth.transl = {0.03f, -0.02f, 0.42f};
    const HandPose posed = pose_hand(model, truth);
    RenderMesh rm;
    rm.vertices = &posed.vertices;
    rm.faces = &model.faces;
    depth = render(cam, {rm}).depth;
    mask = depth > 0;
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0, 1.0);
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector3d x = posed.joints.row(j).cast<double>().transpose();
      keypoints(j, 0) = static_cast<float>(cam.fx * x.x() / x.z() + cam.cx + noise_px * noise(rng));
      keypoints(j, 1) = static_cast<float>(cam.fy * x.y() / x.z() + cam.cy + noise_px * noise(rng));
      confidence[static_cast<std::size_t>(j)] = 0.9;
    }
  }

  // Every joint bent by `rad` towards the palm (within the anatomy limits the keypoint fit
  // holds the hand to).
  std::array<float, 45> bent(double rad) const {
    const AnatomyLimits limits = anatomy_limits(model);
    std::array<float, 45> pose{};
    for (int j = 1; j < 16; ++j)
      for (int c = 0; c < 3; ++c)
        pose[static_cast<std::size_t>(3 * (j - 1) + c)] =
            static_cast<float>(rad * limits.frame[static_cast<std::size_t>(j)](c, 2));
    return pose;
  }

  // The true hand moved by `error_m`, made at the true focal, refocused to HaMeR's crop focal.
  HandObservation hamer_observation(const Eigen::Vector3f& error_m) const {
    HandObservation obs;
    obs.hand = truth;
    for (int k = 0; k < 3; ++k) obs.hand.transl[static_cast<std::size_t>(k)] += error_m[k];
    obs.focal_px = cam.fx;
    refocus_hand(model, obs, hamer_crop_focal_px(cam.width, cam.height));
    return obs;
  }
};

TEST(FocalFromDepth, RecoversTheCamerasFocalWhateverHamersTranslationError) {
  for (double focal : {289.7, 450.0}) {
    const FocalScene s(focal, 0);
    for (const Eigen::Vector3f& error :
         {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.01f, -0.01f, 0.03f),
          Eigen::Vector3f(-0.01f, 0, -0.03f)}) {
      const HandObservation obs = s.hamer_observation(error);
      ASSERT_NEAR(obs.focal_px, 6250, 1e-9);
      const FocalFromDepth r =
          focal_from_hand_depth(s.model, obs, s.keypoints, s.confidence, s.cam, s.mask, s.depth);
      ASSERT_TRUE(r.applied);
      EXPECT_EQ(r.keypoints, 21);
      EXPECT_GT(r.depth_pixels, 300);
      // Within 0.5 % (measured: 0 without the error, 0.26 % with it); the ratio of the map's
      // depth to HaMeR's, the estimate the translation's error does reach, is 7 % off at 3 cm.
      EXPECT_NEAR(r.focal_px, focal, 0.005 * focal) << error.transpose();
      EXPECT_NEAR(r.hand_depth_m, pose_hand(s.model, s.truth).joints.col(2).mean(), 2e-3);
      EXPECT_LT(r.rms_px, 0.5);
    }
  }
}

TEST(FocalFromDepth, TheKeypointFitKeepsAWrongFingerPoseFromTheFocal) {
  // HaMeR's fingers bent 0.25 rad more than the truth's (0.4). Sized by that pose, a hand whose
  // fingers look shorter, the focal comes out long (measured: 329.5 px, 14 %); the fit to the
  // keypoints (step 1) bends them back first (294.0 px, 1.5 %).
  const FocalScene s(289.7, 0);
  HandObservation obs = s.hamer_observation(Eigen::Vector3f(0.01f, -0.01f, 0.03f));
  obs.hand.hand_pose = s.bent(0.65);
  const FocalFromDepth r =
      focal_from_hand_depth(s.model, obs, s.keypoints, s.confidence, s.cam, s.mask, s.depth);
  FocalFromDepthSettings unfitted;
  unfitted.fit_keypoints = false;
  const FocalFromDepth u = focal_from_hand_depth(s.model, obs, s.keypoints, s.confidence, s.cam,
                                                 s.mask, s.depth, unfitted);
  ASSERT_TRUE(r.applied);
  ASSERT_TRUE(u.applied);
  std::printf("focal %.1f px with the fit, %.1f px without (truth 289.7)\n", r.focal_px,
              u.focal_px);
  EXPECT_NEAR(r.focal_px, 289.7, 0.02 * 289.7);
  EXPECT_GT(std::abs(u.focal_px - 289.7), 2 * std::abs(r.focal_px - 289.7));
  EXPECT_GE(r.rounds, 2);
}

TEST(FocalFromDepth, NoisyKeypointsGiveANoisyFocal) {
  // 2 px of noise in x and y, as synth-clips' OpenPose files have: the estimate scatters by
  // about 1 % (this draw: 1.6 %); the residual is the noise's (2.8 px expected).
  const FocalScene s(289.7, 2.0);
  const FocalFromDepth r =
      focal_from_hand_depth(s.model, s.hamer_observation(Eigen::Vector3f(0.01f, -0.01f, 0.03f)),
                            s.keypoints, s.confidence, s.cam, s.mask, s.depth);
  ASSERT_TRUE(r.applied);
  EXPECT_NEAR(r.focal_px, 289.7, 0.03 * 289.7);
  EXPECT_GT(r.rms_px, 1.5);
  EXPECT_LT(r.rms_px, 4.0);
}

TEST(FocalFromDepth, GivesNothingWithoutDepthOrKeypoints) {
  const FocalScene s(289.7, 0);
  const HandObservation obs = s.hamer_observation(Eigen::Vector3f::Zero());
  const FocalFromDepth no_depth = focal_from_hand_depth(
      s.model, obs, s.keypoints, s.confidence, s.cam, s.mask, cv::Mat::zeros(240, 320, CV_32F));
  EXPECT_FALSE(no_depth.applied);
  EXPECT_EQ(no_depth.focal_px, 0);
  std::array<double, 21> few{};
  for (int j = 0; j < 5; ++j) few[static_cast<std::size_t>(j)] = 1;  // 5 < min_keypoints
  const FocalFromDepth no_keypoints =
      focal_from_hand_depth(s.model, obs, s.keypoints, few, s.cam, s.mask, s.depth);
  EXPECT_FALSE(no_keypoints.applied);
  EXPECT_EQ(no_keypoints.keypoints, 5);
  // Keypoints 20 times too spread: the estimate lies beyond 4 x max(W, H) and is refused.
  Keypoints2d spread = s.keypoints;
  for (int j = 0; j < 21; ++j)
    spread.row(j) = (s.keypoints.row(j) - s.keypoints.row(0)) * 20.f + s.keypoints.row(0);
  EXPECT_FALSE(
      focal_from_hand_depth(s.model, obs, spread, s.confidence, s.cam, s.mask, s.depth).applied);
  HandObservation unknown = obs;
  unknown.focal_px = 0;
  EXPECT_THROW(
      focal_from_hand_depth(s.model, unknown, s.keypoints, s.confidence, s.cam, s.mask, s.depth),
      std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
