// synth-objects' shapes: every category watertight (each directed edge once, its reverse once),
// V - E + F = 2 per connected part, outward faces, validated as imported meshes are, resting on
// the table at the documented sizes; the same seed gives the same mesh, another seed another.
#include <gtest/gtest.h>

#include <map>
#include <numeric>

#include "systems/mesh/mesh_file.hpp"
#include "systems/synth/everyday_objects.hpp"

namespace freehoi {
namespace {

struct Extent {
  double lo, hi;  // metres
};
struct Expected {
  int parts;
  Extent x, y, z;  // the bounding box's sides, from the header's ranges
};

// Worked out by hand from everyday_objects.hpp's ranges (not from the code's formulas).
const std::map<std::string, Expected>& expected() {
  static const std::map<std::string, Expected> e = {
      {"mug", {2, {0.097, 0.130}, {0.08, 0.105}, {0.07, 0.09}}},
      {"cup", {1, {0.07, 0.09}, {0.08, 0.12}, {0.07, 0.09}}},
      {"bottle", {1, {0.06, 0.09}, {0.18, 0.30}, {0.06, 0.09}}},
      {"can", {1, {0.052, 0.068}, {0.09, 0.17}, {0.052, 0.068}}},
      {"bowl", {1, {0.12, 0.20}, {0.04, 0.08}, {0.12, 0.20}}},
      {"plate", {1, {0.18, 0.28}, {0.015, 0.03}, {0.18, 0.28}}},
      {"box", {1, {0.08, 0.30}, {0.05, 0.20}, {0.08, 0.30}}},
      {"book", {1, {0.13, 0.22}, {0.01, 0.05}, {0.18, 0.30}}},
      {"phone", {1, {0.065, 0.08}, {0.007, 0.01}, {0.14, 0.17}}},
      {"remote", {1, {0.04, 0.055}, {0.015, 0.025}, {0.15, 0.22}}},
      {"ball", {1, {0.06, 0.24}, {0.06, 0.24}, {0.06, 0.24}}},
      {"apple", {1, {0.056, 0.09}, {0.047, 0.09}, {0.056, 0.09}}},
      {"banana", {1, {0.12, 0.23}, {0.03, 0.09}, {0.03, 0.041}}},
      {"knife", {2, {0.18, 0.31}, {0.01, 0.013}, {0.015, 0.035}}},
      {"spoon", {2, {0.14, 0.20}, {0.0072, 0.01}, {0.036, 0.05}}},
      {"spray_bottle", {2, {0.06, 0.10}, {0.175, 0.255}, {0.06, 0.08}}},
  };
  return e;
}

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

TEST(EverydayObjects, EveryCategoryIsWatertightValidAndAtItsSize) {
  ASSERT_EQ(everyday_categories().size(), expected().size());
  ASSERT_GE(everyday_categories().size(), 15u);
  for (const std::string& category : everyday_categories()) {
    ASSERT_TRUE(expected().count(category)) << category;
    const Expected& want = expected().at(category);
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      const std::string what = category + " seed " + std::to_string(seed);
      const ObjectMesh m = make_everyday_object(category, seed);
      EXPECT_NO_THROW(validate_mesh(m)) << what;
      // Each directed edge once and its reverse once: closed and consistently oriented.
      std::map<std::pair<int, int>, int> directed;
      for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
        for (int k = 0; k < 3; ++k) ++directed[{m.faces(f, k), m.faces(f, (k + 1) % 3)}];
      int bad = 0;
      for (const auto& [edge, n] : directed)
        bad += n != 1 || directed.count({edge.second, edge.first}) == 0 ||
               directed.at({edge.second, edge.first}) != 1;
      EXPECT_EQ(bad, 0) << what;
      // Parts (connected by faces), and V - E + F per part; each part encloses positive volume.
      const int v = static_cast<int>(m.vertices.rows());
      std::vector<int> parent(v);
      std::iota(parent.begin(), parent.end(), 0);
      for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
        for (int k = 1; k < 3; ++k)
          parent[find(parent, m.faces(f, k))] = find(parent, m.faces(f, 0));
      std::map<int, double> volume6;
      std::map<int, int> faces_of, vertices_of;
      for (int i = 0; i < v; ++i) ++vertices_of[find(parent, i)];
      for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
        const int part = find(parent, m.faces(f, 0));
        ++faces_of[part];
        const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)).cast<double>().transpose();
        const Eigen::Vector3d b = m.vertices.row(m.faces(f, 1)).cast<double>().transpose();
        const Eigen::Vector3d c = m.vertices.row(m.faces(f, 2)).cast<double>().transpose();
        volume6[part] += a.dot(b.cross(c));
      }
      EXPECT_EQ(static_cast<int>(vertices_of.size()), want.parts) << what;
      for (const auto& [part, nv] : vertices_of) {
        const int nf = faces_of[part], ne = 3 * nf / 2;
        EXPECT_EQ(nv - ne + nf, 2) << what << ", part " << part;
        EXPECT_GT(volume6[part], 0) << what << ": faces turned inward";
      }
      // On the table, centred on the y axis, at the documented size.
      const Eigen::RowVector3f lo = m.vertices.colwise().minCoeff();
      const Eigen::RowVector3f hi = m.vertices.colwise().maxCoeff();
      EXPECT_NEAR(lo.y(), 0.0, 1e-6) << what;
      EXPECT_NEAR(lo.x() + hi.x(), 0.0, 1e-6) << what;
      EXPECT_NEAR(lo.z() + hi.z(), 0.0, 1e-6) << what;
      const Eigen::RowVector3f side = hi - lo;
      const Extent axes[3] = {want.x, want.y, want.z};
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(side[a], axes[a].lo - 1e-4) << what << ", axis " << a;
        EXPECT_LE(side[a], axes[a].hi + 1e-4) << what << ", axis " << a;
      }
    }
  }
}

TEST(EverydayObjects, TheSameSeedGivesTheSameShapeAnotherSeedAnother) {
  for (const std::string& category : everyday_categories()) {
    const ObjectMesh a = make_everyday_object(category, 7), b = make_everyday_object(category, 7);
    const ObjectMesh c = make_everyday_object(category, 8);
    EXPECT_TRUE(a.vertices == b.vertices && a.faces == b.faces) << category;
    // Another size: some side of the bounding box more than a millimetre apart.
    auto sides = [](const ObjectMesh& m) {
      return Eigen::RowVector3f(m.vertices.colwise().maxCoeff() - m.vertices.colwise().minCoeff());
    };
    EXPECT_GT((sides(a) - sides(c)).cwiseAbs().maxCoeff(), 1e-3f) << category;
  }
  EXPECT_NE(everyday_instance_seed(0, "mug/000000"), everyday_instance_seed(0, "mug/000016"));
  EXPECT_NE(everyday_instance_seed(0, "mug/000000"), everyday_instance_seed(1, "mug/000000"));
}

TEST(EverydayObjects, AnUnknownCategoryIsNamed) {
  try {
    make_everyday_object("teapot", 0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'teapot'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mug"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace freehoi
