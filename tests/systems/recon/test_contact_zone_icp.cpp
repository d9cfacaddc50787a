// The contact zone's ICP initialisation (PCL) on synthetic scenes with a known offset.
#include <gtest/gtest.h>

#include <cmath>

#include "systems/recon/contact_zone_icp.hpp"

namespace freehoi {
namespace {

// n points on a spherical cap (radius r metres, half-angle 50 deg) facing the camera, about
// centre c; `phase` shifts the sampling so two caps share no point.
PointsXd cap(const Eigen::Vector3d& c, double r, int n, double phase) {
  PointsXd p(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double th = (i + phase) / n * 0.87, ph = (j + phase) / n * 2 * M_PI;
      p.row(i * n + j) = (c + r * Eigen::Vector3d(std::sin(th) * std::cos(ph),
                                                  std::sin(th) * std::sin(ph), -std::cos(th)))
                             .transpose();
    }
  return p;
}

TEST(ContactZoneIcp, RecoversTheDepthOffsetAlongTheRay) {
  const Eigen::Vector3d c(0.03, -0.02, 0.45);
  const PointsXd hand = cap(c, 0.04, 30, 0.0);
  const Eigen::Vector3d u = hand.colwise().mean().transpose().normalized();
  for (double delta : {0.015, -0.01}) {
    // The zone: another sampling of the same surface, `delta` metres farther along u.
    const PointsXd zone = cap(c, 0.04, 20, 0.5).rowwise() + (delta * u).transpose();
    const ContactZoneIcpResult r = icp_contact_zone(hand, zone);
    ASSERT_TRUE(r.applied) << delta;
    EXPECT_NEAR(r.shift_m, -delta, 1e-3) << delta;
    EXPECT_NEAR((r.ray - u).norm(), 0.0, 1e-12);
    EXPECT_EQ(r.zone_points, 400);
    EXPECT_GT(r.rms_before_m, 0.5 * std::abs(delta));
    EXPECT_LT(r.rms_after_m, 0.3 * r.rms_before_m);
  }
}

TEST(ContactZoneIcp, RefusesWhatItCannotTrust) {
  const Eigen::Vector3d c(0.0, 0.0, 0.5);
  const PointsXd hand = cap(c, 0.04, 30, 0.0);
  const Eigen::Vector3d u = hand.colwise().mean().transpose().normalized();
  // Too few zone points.
  EXPECT_FALSE(icp_contact_zone(hand, PointsXd(2, 3)).applied);
  // A shift beyond max_shift_m is refused (and nothing claimed about it).
  ContactZoneIcpSettings s;
  s.max_shift_m = 0.005;
  const PointsXd zone = cap(c, 0.04, 20, 0.5).rowwise() + (0.015 * u).transpose();
  const ContactZoneIcpResult r = icp_contact_zone(hand, zone, s);
  EXPECT_FALSE(r.applied);
  EXPECT_DOUBLE_EQ(r.rms_after_m, r.rms_before_m);
  // A zone farther than d_max everywhere has no pairs: not applied.
  const PointsXd far = cap(c, 0.04, 20, 0.5).rowwise() + (0.2 * u).transpose();
  EXPECT_FALSE(icp_contact_zone(hand, far).applied);
  // Three pairs (three zone points by the hand, the rest far): fewer than PCL's LM estimation
  // takes. Not applied, and nothing on stderr (PCL printed "Need at least 4 points" for each
  // such clip of a run).
  PointsXd few = far;
  for (int i = 0; i < 3; ++i) few.row(i) = hand.row(100 * i) + 0.002 * u.transpose();
  testing::internal::CaptureStderr();
  const ContactZoneIcpResult three = icp_contact_zone(hand, few);
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(three.applied);
  EXPECT_EQ(printed, "");
  EXPECT_GT(three.rms_before_m, 0.0);
}

}  // namespace
}  // namespace freehoi
