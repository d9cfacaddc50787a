// The recovery table's hand figures (systems/synth/recovery.hpp) on closed-form cases: a
// camera error that moves hand and object together, a hand moved against its object, a hand
// turned about its own centre.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "systems/synth/recovery.hpp"

namespace freehoi {
namespace {

PointsXf random_hand(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  PointsXf v(n, 3);
  for (int i = 0; i < n; ++i) v.row(i) << u(rng), u(rng), 0.4f + u(rng);  // 40 cm away
  return v;
}

// x -> R x + t on rows.
PointsXf moved(const PointsXf& v, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return ((v.cast<double>() * R.transpose()).rowwise() + t.transpose()).cast<float>();
}

TEST(Recovery, HandErrorsSeparateTheCamerasErrorFromTheHandObjectRelation) {
  const PointsXf truth = random_hand(200, 3);
  const Eigen::Matrix3d R_true =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t_true(0.01, -0.02, 0.45);

  // The camera's error: hand and object moved by one rigid motion (2 cm and 5 degrees). In
  // the camera frame the hand is off; in the object's frame it is where it should be.
  const Eigen::Matrix3d Rm =
      Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d tm(0.0, 0.0, 0.02);
  const PointsXf est = moved(truth, Rm, tm);
  const HandErrors a = hand_errors(est, truth, Rm * R_true, Rm * t_true + tm, R_true, t_true);
  EXPECT_NEAR(a.object_mm, 0.0, 1e-3);
  double camera_mm = 0;
  for (Eigen::Index i = 0; i < truth.rows(); ++i)
    camera_mm += 1e3 * (est.row(i) - truth.row(i)).cast<double>().norm() / truth.rows();
  EXPECT_NEAR(a.camera_mm, camera_mm, 1e-3);
  EXPECT_GT(a.camera_mm, 15.0);

  // The hand 6 mm off along x against a well-placed object: 6 mm in both frames, 0 centred.
  const PointsXf shifted = moved(truth, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.006, 0, 0));
  const HandErrors b = hand_errors(shifted, truth, R_true, t_true, R_true, t_true);
  EXPECT_NEAR(b.camera_mm, 6.0, 1e-3);
  EXPECT_NEAR(b.object_mm, 6.0, 1e-3);
  EXPECT_NEAR(b.centred_mm, 0.0, 1e-3);

  // Turned by 10 degrees about its mean vertex: each vertex moves 2 sin(5 deg) times its
  // distance from the axis through the centre.
  const Eigen::Vector3d c = truth.cast<double>().colwise().mean().transpose();
  const Eigen::Matrix3d Rz =
      Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const PointsXf turned = moved(truth, Rz, c - Rz * c);
  double want = 0;
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    const Eigen::Vector3d r = truth.row(i).cast<double>().transpose() - c;
    want += 1e3 * 2 * std::sin(5 * M_PI / 180) * std::hypot(r.x(), r.y()) / truth.rows();
  }
  const HandErrors d = hand_errors(turned, truth, R_true, t_true, R_true, t_true);
  EXPECT_NEAR(d.centred_mm, want, 1e-3);
  EXPECT_NEAR(d.camera_mm, want, 1e-3);
}

// A silent failure is an accepted sample more than 15 degrees off in its camera or more than
// 30 mm off in the object frame; the camera-frame MPVPE does not enter (a camera error moves hand
// and object together there).
TEST(Recovery, SilentFailuresAreTheAcceptedSamplesFarOffInTheObjectFrame) {
  Recovery r;
  r.rotation_err_deg = 14.9, r.mpvpe_object_mm = 29.9, r.mpvpe_mm = 80;
  EXPECT_FALSE(is_silent_failure(r));
  r.rotation_err_deg = 15.1;
  EXPECT_TRUE(is_silent_failure(r));
  r.rotation_err_deg = 2, r.mpvpe_object_mm = 30.1, r.mpvpe_mm = 3;
  EXPECT_TRUE(is_silent_failure(r));
  RecoveryTable t;
  t.samples = {r, Recovery{}, Recovery{}, Recovery{}};
  t.silent_failures = 1;
  EXPECT_DOUBLE_EQ(t.silent_failure_share(), 0.25);
  EXPECT_NE(t.markdown().find("| silent failures"), std::string::npos);
}

}  // namespace
}  // namespace freehoi
