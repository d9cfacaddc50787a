#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "systems/contact/contact_map.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/sample_points.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

void write_f64(const std::string& path, const PointsXd& p) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(p.data()), static_cast<std::streamsize>(p.size() * 8));
}

// The Stanford bunny (3000 sampled points, metres) and the built-in hand's vertices moved so
// that the hand's lowest vertex sits `overlap_m` below the bunny's highest point.
void bunny_and_hand(double overlap_m, double shift_x_m, PointsXd& object, PointsXd& hand) {
  const ObjectMesh bunny = load_mesh_file(test::open_data_dir() + "meshes/bunny.obj", {});
  const ObjectPoints p = sample_surface_points(bunny, 3000, 11);
  object = (p.points.cast<double>() * p.scale_m).rowwise() + p.centre_m.cast<double>().transpose();
  // glmark2's bunny is about 1.6 units across: scale it to 0.15 m, a graspable size next to
  // the 0.18 m hand.
  object *= 0.15 / (object.colwise().maxCoeff() - object.colwise().minCoeff()).maxCoeff();
  const ObjectMesh h = load_mesh_file(test::open_data_dir() + "hand/right.glb", {});
  hand = h.vertices.cast<double>();
  Eigen::Index top, low;
  object.col(1).maxCoeff(&top);
  hand.col(1).minCoeff(&low);
  const Eigen::RowVector3d shift =
      object.row(top) - hand.row(low) + Eigen::RowVector3d(shift_x_m, -overlap_m, 0);
  hand.rowwise() += shift;
}

class ContactMapVsNumpy : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(ContactMapVsNumpy, IdenticalMapsOnTheBunnyWithAHand) {
  ASSERT_TRUE(std::filesystem::exists(test::open_data_dir() + "hand/right.glb"))
      << "run scripts/fetch-data";
  PointsXd object, hand;
  bunny_and_hand(GetParam().first, GetParam().second, object, hand);
  const ContactMapResult r = compute_contact_maps(object, hand);
  test::TempDir dir;
  write_f64(dir / "o.f64", object);
  write_f64(dir / "h.f64", hand);
  std::string out;
  ASSERT_EQ(
      test::run_python("contact_map_reference.py",
                       (dir / "o.f64") + " " + (dir / "h.f64") + " " + (dir / "ref.u8"), &out),
      0)
      << out;
  std::ifstream in(dir / "ref.u8", std::ios::binary);
  std::vector<std::uint8_t> ref((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(ref.size(), r.object.size() + r.hand.size());
  std::size_t object_contacts = 0, hand_contacts = 0;
  for (std::size_t i = 0; i < r.object.size(); ++i) {
    ASSERT_EQ(r.object[i], ref[i]) << "object point " << i;
    object_contacts += r.object[i];
  }
  for (std::size_t j = 0; j < r.hand.size(); ++j) {
    ASSERT_EQ(r.hand[j], ref[r.object.size() + j]) << "hand vertex " << j;
    hand_contacts += r.hand[j];
  }
  // A touching hand gives a small, non-empty contact region on both sides.
  EXPECT_GT(object_contacts, 0u);
  EXPECT_LT(object_contacts, r.object.size() / 4);
  EXPECT_GT(hand_contacts, 0u);
  std::printf("%s | object %zu (core %zu%s), hand %zu (core %zu%s)\n", out.c_str(), object_contacts,
              r.object_core, r.object_fallback ? ", fallback" : "", hand_contacts, r.hand_core,
              r.hand_fallback ? ", fallback" : "");
}
// (overlap, sideways shift) in metres: pressing in 3 mm; just touching; 2 cm away (fallback).
INSTANTIATE_TEST_SUITE_P(Poses, ContactMapVsNumpy,
                         ::testing::Values(std::make_pair(0.003, 0.0), std::make_pair(0.0, 0.01),
                                           std::make_pair(-0.02, 0.0)));

TEST(ContactMap, QuantileMatchesNumpyDefinition) {
  // numpy.quantile([1, 2, 3, 4], q) = 1 + 3q (linear interpolation between order statistics).
  EXPECT_DOUBLE_EQ(quantile_linear({4, 1, 3, 2}, 0.4), 2.2);
  EXPECT_DOUBLE_EQ(quantile_linear({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile_linear({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile_linear({7}, 0.3), 7.0);
  EXPECT_THROW(quantile_linear({}, 0.5), std::invalid_argument);
}

TEST(ContactMap, FarHandFallsBackToTheClosestTenPercent) {
  // Two parallel 10 x 10 grids 5 cm apart: nothing is within eps, so the fallback takes the
  // points at or below the 10 % distance quantile: here all distances are equal, so all.
  PointsXd a(100, 3), b(100, 3);
  for (int i = 0; i < 100; ++i) {
    a.row(i) << (i % 10) * 0.01, (i / 10) * 0.01, 0.0;
    b.row(i) << (i % 10) * 0.01, (i / 10) * 0.01, 0.05;
  }
  const ContactMapResult r = compute_contact_maps(a, b);
  EXPECT_TRUE(r.object_fallback);
  EXPECT_EQ(std::count(r.object.begin(), r.object.end(), 1), 100);
  PointsXd empty(0, 3);
  EXPECT_THROW(compute_contact_maps(empty, b), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
