// The hand adapters: HaMeR's torch.save files through scripts/hamer-to-freehoi (a fixture made
// with Debian's python3-torch), OpenPose's JSON, and the keypoint fit.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "product_util.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/physics/losses.hpp"
#include "systems/recon/hand_init.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

TEST(HandInit, HamerTorchFilesConvertAndRead) {
  test::TempDir dir;
  // HaMeR's layout: pred_mano_params with rotation matrices, batch dimension 1.
  const std::string make =
      "import math, torch\n"
      "def rz(a):\n"
      "    c, s = math.cos(a), math.sin(a)\n"
      "    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]\n"
      "pose = torch.tensor([[rz(0.1 * (k + 1)) for k in range(15)]], dtype=torch.float32)\n"
      "out = {'pred_mano_params': {'global_orient': torch.tensor([[rz(0.5)]]), 'hand_pose': pose,\n"
      "       'betas': torch.arange(10, dtype=torch.float32).reshape(1, 10) * 0.1},\n"
      "       'pred_cam_t_full': torch.tensor([[0.01, -0.02, 0.45]]), 'scaled_focal_length': "
      "6250.0,\n"
      "       'is_right': torch.tensor([1.0]), 'pred_keypoints_2d': torch.ones(1, 21, 2) * 7,\n"
      "       'img_size': torch.tensor([[320, 240]])}\n"
      "torch.save(out, '" +
      (dir / "frame_0017.pt") +
      "')\n"
      "left = dict(out); left['is_right'] = torch.tensor([0.0])\n"
      "torch.save(left, '" +
      (dir / "left_0003.pt") + "')\n";
  std::ofstream(dir / "make.py") << make;
  std::string out;
  ASSERT_EQ(test::run_command("/usr/bin/python3 " + (dir / "make.py"), &out), 0) << out;
  const std::string script = test::source_dir() + "/scripts/hamer-to-freehoi";
  ASSERT_EQ(test::run_command(script + " clip7 " + (dir / "frame_0017.pt") + " " +
                                  (dir / "left_0003.pt") + " --out " + (dir / "hands"),
                              &out),
            0)
      << out;
  const HandObservation obs = read_hamer_file(dir / "hands/clip7.json", 17);
  EXPECT_NEAR(obs.hand.global_rot[2], 0.5, 1e-6);
  EXPECT_NEAR(obs.hand.global_rot[0], 0.0, 1e-6);
  for (int k = 0; k < 15; ++k)
    EXPECT_NEAR(obs.hand.hand_pose[static_cast<std::size_t>(3 * k + 2)], 0.1 * (k + 1), 1e-6) << k;
  EXPECT_NEAR(obs.hand.beta[9], 0.9, 1e-6);
  EXPECT_NEAR(obs.hand.transl[2], 0.45, 1e-6);
  EXPECT_EQ(obs.focal_px, 6250.0);
  EXPECT_EQ(obs.keypoints(20, 1), 7.0);
  // Errors name the file, the frame and the field.
  try {
    read_hamer_file(dir / "hands/clip7.json", 3);
    ADD_FAILURE() << "read a left hand";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3: a left hand"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_hamer_file(dir / "hands/clip7.json", 99), std::runtime_error);
  nlohmann::json bad = nlohmann::json::parse(std::ifstream(dir / "hands/clip7.json"));
  bad["frames"][1].erase("betas");
  std::ofstream(dir / "bad.json") << bad.dump();
  try {
    read_hamer_file(dir / "bad.json", 17);
    ADD_FAILURE() << "read an entry without betas";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing \"betas\""), std::string::npos) << e.what();
  }
  // A file the script cannot convert is refused with the file and the key.
  std::ofstream(dir / "broken.py")
      << "import torch\ntorch.save({'pred_cam_t_full': torch.zeros(3)}, '" + (dir / "broken_1.pt") +
             "')\n";
  ASSERT_EQ(test::run_command("/usr/bin/python3 " + (dir / "broken.py"), &out), 0) << out;
  EXPECT_NE(
      test::run_command(script + " c " + (dir / "broken_1.pt") + " --out " + (dir / "x"), &out), 0);
  EXPECT_NE(out.find("missing key"), std::string::npos) << out;
}

TEST(HandInit, OpenPoseFileAndKeypointFit) {
  const HandModel model = load_webxr_hand(test::right_hand_file());
  // A known hand in front of a camera, its keypoints projected: the fit from the keypoints
  // alone finds a hand that projects onto them, at about the right depth.
  PinholeCamera cam = PinholeCamera::look_at({0, 0, 0}, {0, 0, 1}, {0, -1, 0}, 45, 320, 240);
  ManoParams truth;
  for (int j = 0; j < 15; ++j) truth.hand_pose[static_cast<std::size_t>(3 * j + 2)] = 0.25f;
  truth.global_rot = {0.2f, 2.9f, 0.1f};
  truth.transl = {0.0f, 0.0f, 0.40f};
  const HandPose tp = pose_hand(model, truth);
  test::TempDir dir;
  std::filesystem::create_directories(dir / "op/clip");
  nlohmann::json k = nlohmann::json::array();
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, 1.0);
  for (int i = 0; i < 21; ++i) {
    const Eigen::Vector2d p = cam.project(tp.joints.row(i).cast<double>().transpose());
    k.push_back(p.x() + noise(rng));
    k.push_back(p.y() + noise(rng));
    k.push_back(0.8);
  }
  nlohmann::json weak = k;
  for (std::size_t i = 2; i < weak.size(); i += 3) weak[i] = 0.1;
  std::ofstream(dir / "op/clip/clip_000000000012_keypoints.json") << nlohmann::json{
      {"people",
       {{{"hand_right_keypoints_2d", weak}},
        {{"hand_right_keypoints_2d", k}}}}}.dump();
  const std::string file = find_openpose_file(dir / "op", "clip", 12);
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(find_openpose_file(dir / "op", "clip", 13), "");
  auto obs = read_openpose_file(file);
  ASSERT_TRUE(obs.has_value());
  EXPECT_EQ(obs->confidence[0], 0.8);  // the more confident person
  // This truth turns every joint about the same axis, outside the anatomy limits: fitted
  // without them (the limits' own test is below).
  KeypointFitOptions unlimited;
  unlimited.anatomy_px_per_rad = 0;
  const KeypointFitReport r = fit_hand_to_keypoints(model, cam, *obs, true, unlimited);
  const HandPose fit = pose_hand(model, obs->hand);
  std::printf("keypoint fit: rms %.2f -> %.2f px, root depth %.3f m (true 0.400)\n",
              r.initial_rms_px, r.final_rms_px, fit.joints(0, 2));
  EXPECT_LT(r.final_rms_px, 2.0);
  EXPECT_LT(r.final_rms_px, r.initial_rms_px);
  EXPECT_NEAR(fit.joints(0, 2), tp.joints(0, 2), 0.04);  // depth from the hand's known size
  // Malformed files are errors naming the file.
  std::ofstream(dir / "bad.json") << R"({"people": [{"hand_right_keypoints_2d": [1, 2, 3]}]})";
  EXPECT_THROW(read_openpose_file(dir / "bad.json"), std::runtime_error);
  std::ofstream(dir / "none.json") << R"({"people": [{"hand_right_keypoints_2d": []}]})";
  EXPECT_FALSE(read_openpose_file(dir / "none.json").has_value());
}

// A right hand whose fingers only bend (inside L_phy's anatomy limits): joint j bent by
// bend0 + j * bend_step radians about its bend axis, seen by a 320 x 240 camera (focal 290 px).
struct BentHand {
  HandModel model = load_hand_model("builtin-right");
  AnatomyLimits limits = anatomy_limits(model);
  PinholeCamera cam;
  ManoParams truth;
  HandPose posed;

  BentHand(double bend0, double bend_step, std::array<float, 3> global_rot,
           std::array<float, 3> transl_m) {
    cam.fx = cam.fy = 290;
    cam.cx = 159.5, cam.cy = 119.5;
    cam.width = 320, cam.height = 240;
    for (int j = 1; j < 16; ++j) {
      const Eigen::Vector3d aa =
          limits.frame[static_cast<std::size_t>(j)].col(2) * (bend0 + bend_step * j);
      for (int c = 0; c < 3; ++c)
        truth.hand_pose[static_cast<std::size_t>(3 * (j - 1) + c)] = static_cast<float>(aa[c]);
    }
    truth.global_rot = global_rot;
    truth.transl = transl_m;
    posed = pose_hand(model, truth);
  }

  // The keypoints with 2.5 px of noise (confidence 1) and a start 10 degrees off per joint as
  // HaMeR's are (10 / sqrt(3) degrees per axis-angle component), drawn with `seed`.
  HandObservation observe(unsigned seed) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> px(0, 2.5), rad(0, 10 * M_PI / 180 / std::sqrt(3.0));
    HandObservation obs;
    obs.hand = truth;
    for (auto& a : obs.hand.hand_pose) a += static_cast<float>(rad(rng));
    for (int i = 0; i < 21; ++i) {
      const Eigen::Vector3d x = posed.joints.row(i).cast<double>().transpose();
      obs.keypoints(i, 0) = cam.fx * x.x() / x.z() + cam.cx + px(rng);
      obs.keypoints(i, 1) = cam.fy * x.y() / x.z() + cam.cy + px(rng);
      obs.confidence[static_cast<std::size_t>(i)] = 1;
    }
    return obs;
  }
};

TEST(HandInit, TheKeypointFitKeepsTheJointsWithinTheirLimits) {
  // A hand whose fingers only bend (inside L_phy's anatomy limits), its keypoints with 2.5 px
  // of noise, fitted from a start 10 degrees off per joint as HaMeR's are. Without the limits
  // the fit follows the noise by turning the joints; with them it stays a hand.
  const BentHand scene(0.3, 0.02, {0.3f, 2.8f, 0.2f}, {0.02f, 0.0f, 0.42f});
  const HandModel& model = scene.model;
  const PinholeCamera& cam = scene.cam;
  const HandPose& tp = scene.posed;
  auto anatomy = [&](const ManoParams& h) {
    std::array<double, 45> p{};
    for (int i = 0; i < 45; ++i)
      p[static_cast<std::size_t>(i)] = h.hand_pose[static_cast<std::size_t>(i)];
    return anatomy_loss(scene.limits, p).value;
  };
  ASSERT_LT(anatomy(scene.truth), 1e-12);
  const HandObservation obs = scene.observe(7);
  // Both with the weak start prior, so that the limits alone hold the joints here (the start
  // prior's own test is below).
  KeypointFitOptions limited, free;
  limited.start_pose_prior = free.start_pose_prior = 1e-2;
  free.anatomy_px_per_rad = 0;
  HandObservation a = obs, b = obs;
  fit_hand_to_keypoints(model, cam, a, false, limited);
  fit_hand_to_keypoints(model, cam, b, false, free);
  auto max_angle = [](const ManoParams& h) {
    double m = 0;
    for (int j = 0; j < 15; ++j)
      m = std::max(
          m, Eigen::Vector3d(h.hand_pose[3 * j], h.hand_pose[3 * j + 1], h.hand_pose[3 * j + 2])
                 .norm());
    return m;
  };
  const double err_a = mpvpe_mm(pose_hand(model, a.hand).vertices, tp.vertices);
  const double err_b = mpvpe_mm(pose_hand(model, b.hand).vertices, tp.vertices);
  std::printf(
      "fit with limits: MPVPE %.2f mm, anatomy %.4f, largest angle %.2f rad; without: "
      "%.2f mm, %.4f, %.2f rad\n",
      err_a, anatomy(a.hand), max_angle(a.hand), err_b, anatomy(b.hand), max_angle(b.hand));
  EXPECT_LE(max_angle(a.hand), M_PI + 1e-6);  // wound back into [0, pi] either way
  EXPECT_LE(max_angle(b.hand), M_PI + 1e-6);
  EXPECT_LT(anatomy(a.hand), 0.1 * anatomy(b.hand));
  EXPECT_LT(err_a, err_b);
}

TEST(HandInit, TheStartPriorKeepsTheJointsTheKeypointsBarelySeeNearTheStart) {
  // The same kind of scene, four draws of the noise. A joint's rotation about its own bone (and
  // the thumb's first joint) barely moves a keypoint: with the weak prior the fit turns such
  // joints to follow the noise; the start prior keeps them nearer the truth.
  const BentHand scene(0.2, 0.03, {0.2f, 2.9f, 0.1f}, {0.01f, 0.01f, 0.40f});
  const HandModel& model = scene.model;
  const PinholeCamera& cam = scene.cam;
  double weak_sum = 0, held_sum = 0, start_sum = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const HandObservation obs = scene.observe(seed);
    KeypointFitOptions weak;
    weak.start_pose_prior = 1e-2;
    HandObservation a = obs, b = obs;
    const KeypointFitReport ra = fit_hand_to_keypoints(model, cam, a, false, weak);
    const KeypointFitReport rb = fit_hand_to_keypoints(model, cam, b, false);  // the default
    EXPECT_LT(rb.final_rms_px, rb.initial_rms_px);  // it still fits the keypoints
    EXPECT_LT(ra.final_rms_px, rb.final_rms_px);    // the weak prior follows them closer
    start_sum += test::joint_angle_deg(obs.hand, scene.truth);
    weak_sum += test::joint_angle_deg(a.hand, scene.truth);
    held_sum += test::joint_angle_deg(b.hand, scene.truth);
  }
  std::printf("joint error, mean of 4 scenes: start %.2f deg, weak prior %.2f, start prior %.2f\n",
              start_sum / 4, weak_sum / 4, held_sum / 4);
  EXPECT_LT(held_sum, 0.8 * weak_sum);
  EXPECT_LT(held_sum, start_sum);
}

// HaMeR's focal (its crop convention: 6250 px for a 320 x 240 frame) and the camera's 290 px:
// refocused, the hand's mean joint projects to the same pixel, its image keeps its size, and
// refocusing back returns the hand.
TEST(HandInit, RefocusingKeepsTheHandsImage) {
  const BentHand scene(0.3, 0.02, {0.3f, 2.8f, 0.2f}, {0.02f, 0.01f, 0.40f});
  auto image = [&](const HandObservation& o) {
    const PointsXd j = pose_hand(scene.model, o.hand).joints.cast<double>();
    PointsXd uv(j.rows() + 1, 3);
    for (Eigen::Index i = 0; i <= j.rows(); ++i) {
      // the joints, then their centroid, projected through o.focal_px
      const Eigen::RowVector3d x = i < j.rows() ? Eigen::RowVector3d(j.row(i)) : j.colwise().mean();
      uv.row(i) << o.focal_px * x.x() / x.z(), o.focal_px * x.y() / x.z(), x.z();
    }
    return uv;
  };
  auto spread_px = [](const PointsXd& uv) {  // rms distance of the joints from their mean
    const Eigen::MatrixXd p = uv.topRows(21).leftCols(2);
    return std::sqrt((p.rowwise() - p.colwise().mean()).rowwise().squaredNorm().mean());
  };
  HandObservation near;
  near.hand = scene.truth;
  near.focal_px = 290;
  HandObservation far = near;
  refocus_hand(scene.model, far, 6250);
  EXPECT_EQ(far.focal_px, 6250);
  const PointsXd a = image(near), b = image(far);
  EXPECT_NEAR(b(21, 2) / a(21, 2), 6250.0 / 290, 1e-4);  // the centroid's depth, scaled
  EXPECT_NEAR(b(21, 0), a(21, 0), 1e-3);                 // and its pixel kept
  EXPECT_NEAR(b(21, 1), a(21, 1), 1e-3);
  std::printf("joints' spread: %.2f px at 290 px, %.2f px refocused to 6250 px\n", spread_px(a),
              spread_px(b));
  EXPECT_NEAR(spread_px(b) / spread_px(a), 1.0, 0.02);
  HandObservation back = far;
  refocus_hand(scene.model, back, 290);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(back.hand.transl[static_cast<std::size_t>(k)],
                near.hand.transl[static_cast<std::size_t>(k)], 2e-6);
  EXPECT_THROW(refocus_hand(scene.model, back, 0), std::invalid_argument);
  back.focal_px = 0;  // an observation with no focal cannot be refocused
  EXPECT_THROW(refocus_hand(scene.model, back, 290), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
