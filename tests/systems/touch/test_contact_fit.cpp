// fit_hand_to_contacts (the ContactGen-style baseline's placement) on closed-form scenes: the
// object's contact points are the hand's own contact vertices moved by a known rigid
// transform, so the fit must give that transform back, for the whole hand.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "systems/hand/hand_parts.hpp"
#include "systems/touch/contact_fit.hpp"

namespace freehoi {
namespace {

struct ContactFitScene {
  std::shared_ptr<const LabelledHand> hand = labelled_hand("builtin-right");
  std::vector<std::uint8_t> hand_contact;
  PointsXd object;
  std::vector<std::uint8_t> object_contact;
};

// The thumb pad, index pad and index nail vertices in contact, moved by (rot, t); 200 far
// points without contact around them (the fit must leave those out).
ContactFitScene make_scene(const Eigen::Matrix3d& rot, const Eigen::Vector3d& t) {
  ContactFitScene s;
  const auto& m = s.hand->model;
  s.hand_contact.assign(static_cast<std::size_t>(m.num_vertices()), 0);
  std::vector<Eigen::Index> touching;
  for (Eigen::Index i = 0; i < m.num_vertices(); ++i) {
    const std::string part = kHandPartNames[static_cast<std::size_t>(s.hand->labels[i])];
    if (part == "thumb pad" || part == "index pad" || part == "index nail") {
      s.hand_contact[static_cast<std::size_t>(i)] = 1;
      touching.push_back(i);
    }
  }
  const Eigen::Index far = 200, n = static_cast<Eigen::Index>(touching.size());
  s.object.resize(n + far, 3);
  for (Eigen::Index k = 0; k < n; ++k)
    s.object.row(k) =
        (rot * m.v_template.row(touching[static_cast<std::size_t>(k)]).transpose() + t).transpose();
  for (Eigen::Index k = 0; k < far; ++k)
    s.object.row(n + k) = t.transpose() + Eigen::RowVector3d(0.3 + 0.001 * k, -0.2, 0.25);
  s.object_contact.assign(static_cast<std::size_t>(n + far), 0);
  std::fill(s.object_contact.begin(), s.object_contact.begin() + n, 1);
  return s;
}

TEST(ContactFit, RecoversTheRigidPlacementOfTheWholeHand) {
  std::vector<std::pair<Eigen::Vector3d, double>> cases{
      {{1, 2, 3}, 0.7}, {{-1, 0.5, 0}, 2.4}, {{0, 0, 1}, 3.0}};
  std::mt19937 rng(5);  // and eight random rotations
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> angle_of(0, 3.14);
  for (int k = 0; k < 8; ++k)
    cases.push_back({{normal(rng), normal(rng), normal(rng)}, angle_of(rng)});
  for (const auto& [axis, angle] : cases) {
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    const Eigen::Vector3d t(0.05, -0.1, 0.3);
    const ContactFitScene s = make_scene(rot, t);
    ASSERT_GT(std::count(s.hand_contact.begin(), s.hand_contact.end(), 1), 20);
    const ContactFit fit =
        fit_hand_to_contacts(s.hand->model, s.object, s.object_contact, s.hand_contact);
    EXPECT_TRUE(fit.hand_contacts && fit.object_contacts);
    EXPECT_LT(fit.mean_distance_m, 1e-5) << "angle " << angle;
    const HandPose posed = pose_hand(s.hand->model, fit.hand);
    double worst = 0;  // every vertex, not only the fitted ones: the hand moved rigidly
    for (Eigen::Index i = 0; i < s.hand->model.num_vertices(); ++i) {
      const Eigen::Vector3d want = rot * s.hand->model.v_template.row(i).transpose() + t;
      worst = std::max(worst, (posed.vertices.row(i).cast<double>().transpose() - want).norm());
    }
    EXPECT_LT(worst, 1e-4) << "angle " << angle;  // metres
    for (float p : fit.hand.hand_pose) EXPECT_EQ(p, 0.f);
  }
}

TEST(ContactFit, EmptyMapsUseEverythingAndBadSizesAreErrors) {
  const ContactFitScene s = make_scene(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const std::vector<std::uint8_t> none(s.hand_contact.size(), 0),
      no_points(s.object_contact.size(), 0);
  const ContactFit fit = fit_hand_to_contacts(s.hand->model, s.object, no_points, none);
  EXPECT_FALSE(fit.hand_contacts);
  EXPECT_FALSE(fit.object_contacts);
  EXPECT_TRUE(std::isfinite(fit.mean_distance_m));
  EXPECT_THROW(fit_hand_to_contacts(s.hand->model, s.object, s.object_contact,
                                    std::vector<std::uint8_t>(3, 1)),
               std::invalid_argument);
  EXPECT_THROW(fit_hand_to_contacts(s.hand->model, PointsXd(0, 3), {}, s.hand_contact),
               std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
