#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "systems/hand/hand_jacobian.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

TEST(HandModel, LoadsTheBuiltInHandWithSizesFromTheFile) {
  ASSERT_TRUE(std::filesystem::exists(test::right_hand_file())) << "run scripts/fetch-data";
  const HandModel h = load_webxr_hand(test::right_hand_file());
  const ObjectMesh mesh = load_mesh_file(test::right_hand_file(), {});
  EXPECT_EQ(h.faces.rows(), mesh.faces.rows());
  EXPECT_GT(h.v_template.rows(), 1000);
  EXPECT_TRUE((h.weights.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-9);
  // The wrist sits below the middle finger's base, the fingertips beyond their joints.
  EXPECT_GT((h.v_template.row(h.tip_vertices[2]) - h.joint_template.row(0)).norm(), 0.12);
  EXPECT_LT((h.v_template.row(h.tip_vertices[2]) - h.joint_template.row(0)).norm(), 0.25);
}

TEST(HandModel, ZeroPoseIsTheRestPoseAndTranslationMovesEverything) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  ManoParams p;
  const HandPose rest = pose_hand(h, p);
  EXPECT_LT((rest.vertices.cast<double>() - h.v_template).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((rest.joints.row(0).cast<double>() - h.joint_template.row(0)).norm(), 1e-6);
  p.transl = {0.1f, -0.2f, 0.3f};
  const HandPose moved = pose_hand(h, p);
  const Eigen::RowVector3f shift(0.1f, -0.2f, 0.3f);
  // float32 vertices: a few ulps of 0.3 m.
  EXPECT_LT(((moved.vertices - rest.vertices).rowwise() - shift).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(HandModel, BendingOneJointMovesOnlyItsFingerAndKeepsBoneLengths) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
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
  const HandModel h = load_webxr_hand(test::right_hand_file());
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
    ASSERT_EQ(test::run_python(
                  "hand_lbs_reference.py",
                  test::right_hand_file() + " " + (dir / "p.f64") + " " + (dir / "out.f64"), &out),
              0)
        << out;
    std::ifstream in(dir / "out.f64", std::ios::binary);
    std::vector<double> ref((h.v_template.rows() + 21) * 3);
    in.read(reinterpret_cast<char*>(ref.data()), static_cast<std::streamsize>(ref.size() * 8));
    ASSERT_TRUE(in.good());
    double worst = 0;
    for (Eigen::Index v = 0; v < h.v_template.rows(); ++v)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(mine.vertices(v, c) - ref[v * 3 + c]));
    for (int k = 0; k < 21; ++k)
      for (int c = 0; c < 3; ++c)
        worst =
            std::max(worst, std::abs(mine.joints(k, c) - ref[(h.v_template.rows() + k) * 3 + c]));
    EXPECT_LT(worst, 2e-6) << "trial " << trial;  // float32 storage of metre coordinates
  }
}

// Runs tests/python/mano_reference.py on `model_file` for the parameter sets; returns per set
// (V + 21) x 3 doubles.
std::vector<std::vector<double>> numpy_forward(const std::string& model_file, Eigen::Index nv,
                                               const std::vector<ManoParams>& sets,
                                               const test::TempDir& dir) {
  std::vector<double> params;
  for (const auto& p : sets) {
    const HandParameterVector x = pack_hand_parameters(p);
    params.insert(params.end(), x.data(), x.data() + kHandParameters);
  }
  std::ofstream(dir / "params.f64", std::ios::binary)
      .write(reinterpret_cast<const char*>(params.data()),
             static_cast<std::streamsize>(params.size() * 8));
  std::string out;
  EXPECT_EQ(
      test::run_python("mano_reference.py",
                       model_file + " " + (dir / "params.f64") + " " + (dir / "out.f64"), &out),
      0)
      << out;
  std::ifstream in(dir / "out.f64", std::ios::binary);
  std::vector<std::vector<double>> result;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    std::vector<double> r(static_cast<std::size_t>((nv + 21) * 3));
    in.read(reinterpret_cast<char*>(r.data()), static_cast<std::streamsize>(r.size() * 8));
    result.push_back(r);
  }
  EXPECT_TRUE(in.good());
  return result;
}

double worst_difference(const HandPose& mine, const std::vector<double>& ref) {
  const Eigen::Index nv = mine.vertices.rows();
  double worst = 0;
  for (Eigen::Index v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c)
      worst =
          std::max(worst, std::abs(mine.vertices(v, c) - ref[static_cast<std::size_t>(v * 3 + c)]));
  for (int k = 0; k < 21; ++k)
    for (int c = 0; c < 3; ++c)
      worst = std::max(
          worst, std::abs(mine.joints(k, c) - ref[static_cast<std::size_t>((nv + k) * 3 + c)]));
  return worst;
}

std::vector<ManoParams> random_params(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> angle(-0.6f, 0.6f);
  std::normal_distribution<float> shape(0.0f, 1.0f);
  std::vector<ManoParams> out(static_cast<std::size_t>(n));
  for (auto& p : out) {
    for (auto& b : p.beta) b = shape(rng);
    for (auto& a : p.hand_pose) a = angle(rng);
    for (auto& a : p.global_rot) a = 2 * angle(rng);
    p.transl = {angle(rng) * 0.1f, angle(rng) * 0.1f, angle(rng) * 0.1f};
  }
  return out;
}

TEST(HandModel, BuiltInShapeSpaceAndSavedFileMatchNumpyMano) {
  // The built-in hand with shape, saved as a model file, posed by freehoi and by an
  // independent numpy implementation of MANO's equations reading that file.
  const HandModel h = load_webxr_hand(test::right_hand_file());
  test::TempDir dir;
  save_hand_model(h, dir / "builtin.h5");
  const HandModel back = load_hand_model_file(dir / "builtin.h5");
  EXPECT_EQ(back.num_vertices(), h.num_vertices());
  EXPECT_EQ(back.tip_vertices, h.tip_vertices);
  const auto sets = random_params(3, 11);
  const auto ref = numpy_forward(dir / "builtin.h5", h.num_vertices(), sets, dir);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    EXPECT_LT(worst_difference(pose_hand(back, sets[i]), ref[i]), 2e-6) << i;
    EXPECT_LT(worst_difference(pose_hand(h, sets[i]), ref[i]), 2e-6) << i;
  }
}

TEST(HandModel, ShapeDirectionsDoWhatTheyAreNamed) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  const HandPose rest = pose_hand(h, ManoParams{});
  auto length = [](const HandPose& p, int a, int b) {
    return (p.joints.row(a) - p.joints.row(b)).norm();
  };
  // beta_0 = 1: every distance from the wrist grows by 5 %.
  ManoParams size;
  size.beta[0] = 1;
  const HandPose big = pose_hand(h, size);
  EXPECT_NEAR(length(big, 12, 0) / length(rest, 12, 0), 1.05, 1e-5);  // middle tip
  EXPECT_NEAR(length(big, 4, 0) / length(rest, 4, 0), 1.05, 1e-5);    // thumb tip
  // beta_4 = 1 (index length): the index MCP -> tip distance grows by 5 %, other fingertips stay.
  ManoParams index;
  index.beta[4] = 1;
  const HandPose longer = pose_hand(h, index);
  EXPECT_NEAR(length(longer, 8, 5) / length(rest, 8, 5), 1.05, 2e-3);
  for (int k : {4, 12, 16, 20})
    EXPECT_LT((longer.joints.row(k) - rest.joints.row(k)).norm(), 1e-6f) << k;
  // beta_8 (palm thickness) moves no joint but moves palm vertices.
  ManoParams thick;
  thick.beta[8] = 2;
  const HandPose t = pose_hand(h, thick);
  EXPECT_LT((t.joints - rest.joints).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_GT((t.vertices - rest.vertices).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST(HandModel, PcaPosesUseTheModelsBasis) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  // The built-in basis is the identity with zero mean (documented): coefficient i is pose i.
  const auto pose = hand_pose_from_pca(h, {0.1, -0.2, 0.3});
  EXPECT_FLOAT_EQ(pose[0], 0.1f);
  EXPECT_FLOAT_EQ(pose[1], -0.2f);
  EXPECT_FLOAT_EQ(pose[2], 0.3f);
  EXPECT_FLOAT_EQ(pose[3], 0.0f);
  EXPECT_THROW(hand_pose_from_pca(h, std::vector<double>(46, 0.0)), std::invalid_argument);
}

TEST(HandModel, MatchesNumpyOnAConvertedSyntheticManoPickle) {
  // A synthetic pickle with MANO's structure (chumpy objects, sparse regressor, kintree root
  // 4294967295, the left hand's sign quirk), converted by scripts/convert-mano, loaded and
  // posed by freehoi; numpy poses the true arrays the pickle was made from.
  test::TempDir dir;
  for (const std::string side : {"right", "left"}) {
    const std::string pkl =
        dir / ("MANO_" + std::string(side == "right" ? "RIGHT" : "LEFT") + ".pkl");
    const std::string truth = dir / (side + ".npz");
    std::string out;
    ASSERT_EQ(test::run_python("make_synthetic_mano_pkl.py", pkl + " " + truth + " " + side, &out),
              0)
        << out;
    const std::string h5 = dir / (side + ".h5");
    ASSERT_EQ(test::run_command("/usr/bin/python3 " + test::source_dir() +
                                    "/scripts/convert-mano " + pkl + " " + h5,
                                &out),
              0)
        << out;
    const HandModel m = load_hand_model_file(h5);
    EXPECT_EQ(m.name, "mano-" + side);
    EXPECT_EQ(m.num_vertices(), 778);
    EXPECT_EQ(m.pose_dirs.rows(), 3 * 778);
    EXPECT_EQ(m.tip_vertices[2], side == "right" ? 444 : 445);
    const auto sets = random_params(2, 3);
    const auto ref = numpy_forward(truth, m.num_vertices(), sets, dir);
    for (std::size_t i = 0; i < sets.size(); ++i)
      EXPECT_LT(worst_difference(pose_hand(m, sets[i]), ref[i]), 2e-6) << side << " " << i;
    // PCA: mean + coefficients x the file's components.
    const auto pose = hand_pose_from_pca(m, {1.0});
    EXPECT_NEAR(pose[7], m.pca_mean[7] + m.pca_components(0, 7), 1e-6);
  }
}

TEST(HandModel, ModelFileErrorsNameTheDataset) {
  test::TempDir dir;
  const HandModel h = load_webxr_hand(test::right_hand_file());
  save_hand_model(h, dir / "m.h5");
  ASSERT_EQ(test::run_command("/usr/bin/python3 -c \"import h5py; f = h5py.File('" +
                                  (dir / "m.h5") + "', 'a'); del f['weights']\"",
                              nullptr),
            0);
  try {
    load_hand_model_file(dir / "m.h5");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'weights'"));
  }
  EXPECT_THROW(load_hand_model("no-such-model"), std::runtime_error);
}

TEST(HandModel, JacobianMatchesFiniteDifferences) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  ManoParams p = random_params(1, 21)[0];
  const Eigen::MatrixXd J = hand_jacobian(h, p);
  const HandParameterVector x0 = pack_hand_parameters(p);
  const Eigen::Index nv = h.num_vertices();
  ASSERT_EQ(J.rows(), 3 * nv + 63);
  auto eval = [&](const HandParameterVector& x) {
    Eigen::VectorXd out(3 * nv + 63);
    pose_hand_d(h, x.data(), x.data() + 10, x.data() + 55, x.data() + 58, out.data(),
                out.data() + 3 * nv);
    return out;
  };
  double worst = 0, scale = 0;
  for (int c = 0; c < kHandParameters; ++c) {
    HandParameterVector a = x0, b = x0;
    const double step = 1e-6;
    a[c] += step;
    b[c] -= step;
    const Eigen::VectorXd fd = (eval(a) - eval(b)) / (2 * step);
    worst = std::max(worst, (fd - J.col(c)).cwiseAbs().maxCoeff());
    scale = std::max(scale, fd.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(scale, 0.01);
  EXPECT_LT(worst, 1e-6);
}

TEST(HandModel, VectorJacobianProductIsTheJacobianTransposedTimesG) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  const HandParameterVector x = pack_hand_parameters(random_params(1, 33)[0]);
  const Eigen::MatrixXd J = hand_jacobian(h, x);
  const Eigen::Index nv = h.num_vertices();
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  // Sparse output gradients as losses give them: a few vertices, a fingertip vertex, joints
  // and fingertip keypoints; then every output at once; then none.
  Eigen::VectorXd sparse = Eigen::VectorXd::Zero(3 * nv + 63);
  for (Eigen::Index v = 0; v < nv; v += 37) sparse.segment<3>(3 * v) << normal(rng), normal(rng), 0;
  sparse.segment<3>(3 * h.tip_vertices[1]) << normal(rng), normal(rng), normal(rng);
  for (int i : {0, 3, 4, 8, 20}) sparse.segment<3>(3 * nv + 3 * i) << normal(rng), 0, normal(rng);
  Eigen::VectorXd dense(3 * nv + 63);
  for (Eigen::Index r = 0; r < dense.size(); ++r) dense[r] = normal(rng);
  for (const Eigen::VectorXd& g : {sparse, dense}) {
    const HandParameterVector ref = J.transpose() * g, mine = hand_vjp(h, x, g);
    EXPECT_LT((mine - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
    EXPECT_GT(ref.cwiseAbs().maxCoeff(), 1e-3);
  }
  EXPECT_EQ(hand_vjp(h, x, Eigen::VectorXd::Zero(3 * nv + 63)), HandParameterVector::Zero());
  EXPECT_THROW(hand_vjp(h, x, Eigen::VectorXd::Zero(3 * nv)), std::invalid_argument);
}

TEST(HandModel, CeresRecoversAPoseFromItsVertices) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  ManoParams truth = random_params(1, 9)[0];
  truth.beta = {};
  for (auto& a : truth.hand_pose) a *= 0.5f;
  const PointsXd target = pose_hand(h, truth).vertices.cast<double>();
  ManoParams fit;  // from the flat hand at the origin
  fit.transl = truth.transl;
  const HandFitReport r = fit_hand_to_vertices(h, target, fit);
  EXPECT_GT(r.initial_rms_m, 0.01);
  EXPECT_LT(r.final_rms_m, 1e-5) << r.summary;  // 10 micrometres
}

TEST(HandModel, BatchedForwardEqualsOneHandAtATime) {
  HandModel h = load_webxr_hand(test::right_hand_file());
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 1e-3);
  h.pose_dirs.resize(3 * h.num_vertices(), HandModel::kPoseFeatures);
  for (Eigen::Index i = 0; i < h.pose_dirs.size(); ++i) h.pose_dirs.data()[i] = n(rng);
  const auto sets = random_params(40, 4);  // more than one block of 32
  std::vector<double> params;
  for (const auto& p : sets) {
    const HandParameterVector x = pack_hand_parameters(p);
    params.insert(params.end(), x.data(), x.data() + kHandParameters);
  }
  const Eigen::Index nv = h.num_vertices();
  std::vector<double> vertices(static_cast<std::size_t>(3 * nv * 40)), keypoints(63 * 40);
  pose_hands_d(h, sets.size(), params.data(), vertices.data(), keypoints.data());
  const auto many = pose_hands(h, sets);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const HandPose one = pose_hand(h, sets[i]);
    for (Eigen::Index v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(
            vertices[static_cast<std::size_t>(3 * nv * static_cast<Eigen::Index>(i) + 3 * v + c)],
            one.vertices(v, c), 1e-6);
    EXPECT_EQ(many[i].vertices, one.vertices);
    EXPECT_NEAR(keypoints[63 * i + 3 * 8], one.joints(8, 0), 1e-6);
  }
}

}  // namespace
}  // namespace freehoi
