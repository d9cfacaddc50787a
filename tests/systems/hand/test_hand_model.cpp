#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "systems/hand/hand_model.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

const std::string kHand = std::string(FREEHOI_SOURCE_DIR) + "/data/open/hand/right.glb";

TEST(HandModel, LoadsTheBuiltInHandWithSizesFromTheFile) {
  ASSERT_TRUE(std::filesystem::exists(kHand)) << "run scripts/fetch-data";
  const HandModel h = load_webxr_hand(kHand);
  const ObjectMesh mesh = load_mesh_file(kHand, {});
  EXPECT_EQ(h.faces.rows(), mesh.faces.rows());
  EXPECT_GT(h.rest_vertices.rows(), 1000);
  EXPECT_TRUE((h.weights.rowwise().sum().array() - 1.0f).abs().maxCoeff() < 1e-5f);
  // The wrist sits below the middle finger's base, the fingertips beyond their joints.
  EXPECT_GT((h.rest_tips[2] - h.rest_joints[0]).norm(), 0.12);
  EXPECT_LT((h.rest_tips[2] - h.rest_joints[0]).norm(), 0.25);
}

TEST(HandModel, ZeroPoseIsTheRestPoseAndTranslationMovesEverything) {
  const HandModel h = load_webxr_hand(kHand);
  ManoParams p;
  const HandPose rest = pose_hand(h, p);
  EXPECT_LT((rest.vertices - h.rest_vertices).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LT((rest.joints.row(0).transpose().cast<double>() - h.rest_joints[0]).norm(), 1e-6);
  p.transl = {0.1f, -0.2f, 0.3f};
  const HandPose moved = pose_hand(h, p);
  const Eigen::RowVector3f shift(0.1f, -0.2f, 0.3f);
  // float32 vertices: a few ulps of 0.3 m.
  EXPECT_LT(((moved.vertices - rest.vertices).rowwise() - shift).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(HandModel, BendingOneJointMovesOnlyItsFingerAndKeepsBoneLengths) {
  const HandModel h = load_webxr_hand(kHand);
  ManoParams p;
  p.hand_pose[3 * 0 + 0] = 0.8f;  // index MCP (joint 1) about x
  const HandPose bent = pose_hand(h, p), rest = pose_hand(h, ManoParams{});
  // Keypoints of other fingers (thumb 1-4, middle 9-12, ring 13-16, pinky 17-20) stay.
  for (int k : {1, 2, 3, 4, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20})
    EXPECT_LT((bent.joints.row(k) - rest.joints.row(k)).norm(), 1e-6f) << k;
  // The index tip moved, and the MCP -> PIP bone kept its length (rigid transform).
  EXPECT_GT((bent.joints.row(8) - rest.joints.row(8)).norm(), 0.01f);
  EXPECT_NEAR((bent.joints.row(6) - bent.joints.row(5)).norm(),
              (rest.joints.row(6) - rest.joints.row(5)).norm(), 1e-6f);
}

TEST(HandModel, MatchesAnIndependentNumpyLbsOfTheGlb) {
  const HandModel h = load_webxr_hand(kHand);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> angle(-0.6f, 0.6f);
  test::TempDir dir;
  for (int trial = 0; trial < 3; ++trial) {
    ManoParams p;
    for (auto& a : p.hand_pose) a = angle(rng);
    for (auto& a : p.global_rot) a = 2 * angle(rng);
    p.transl = {angle(rng) * 0.1f, angle(rng) * 0.1f, angle(rng) * 0.1f};
    const HandPose mine = pose_hand(h, p);
    std::vector<double> params;
    for (float a : p.hand_pose) params.push_back(a);
    for (float a : p.global_rot) params.push_back(a);
    for (float a : p.transl) params.push_back(a);
    std::ofstream(dir / "p.f64", std::ios::binary)
        .write(reinterpret_cast<const char*>(params.data()),
               static_cast<std::streamsize>(params.size() * 8));
    std::string out;
    ASSERT_EQ(test::run_python("hand_lbs_reference.py",
                               kHand + " " + (dir / "p.f64") + " " + (dir / "out.f64"), &out),
              0)
        << out;
    std::ifstream in(dir / "out.f64", std::ios::binary);
    std::vector<double> ref((h.rest_vertices.rows() + 21) * 3);
    in.read(reinterpret_cast<char*>(ref.data()), static_cast<std::streamsize>(ref.size() * 8));
    ASSERT_TRUE(in.good());
    double worst = 0;
    for (Eigen::Index v = 0; v < h.rest_vertices.rows(); ++v)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(mine.vertices(v, c) - ref[v * 3 + c]));
    for (int k = 0; k < 21; ++k)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst,
                         std::abs(mine.joints(k, c) - ref[(h.rest_vertices.rows() + k) * 3 + c]));
    EXPECT_LT(worst, 2e-6) << "trial " << trial;  // float32 storage of metre coordinates
  }
}

}  // namespace
}  // namespace freehoi
