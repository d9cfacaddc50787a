#include <gtest/gtest.h>

#include "product_util.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/sample_points.hpp"

namespace freehoi {
namespace {

ObjectMesh unit_cube() {
  ObjectMesh m;
  m.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.vertices.row(i) << (i & 1 ? 0.5f : -0.5f), (i & 2 ? 0.5f : -0.5f), (i & 4 ? 0.5f : -0.5f);
  m.faces.resize(12, 3);
  m.faces << 0, 2, 1, 1, 2, 3,  // z = -0.5
      4, 5, 6, 5, 7, 6,         // z = +0.5
      0, 1, 4, 1, 5, 4,         // y = -0.5
      2, 6, 3, 3, 6, 7,         // y = +0.5
      0, 4, 2, 2, 4, 6,         // x = -0.5
      1, 3, 5, 3, 7, 5;         // x = +0.5
  return m;
}

TEST(SamplePoints, CubeClosedForm) {
  const ObjectMesh cube = unit_cube();
  validate_mesh(cube);
  double area = 0;
  const ObjectPoints p = sample_surface_points(cube, 6000, 42, &area);
  EXPECT_NEAR(area, 6.0, 1e-9);
  ASSERT_EQ(p.points.rows(), 6000);
  int per_side[6] = {};
  for (int k = 0; k < 6000; ++k) {
    const Eigen::Vector3f x = p.points.row(k).transpose() * p.scale_m + p.centre_m;
    int axis;
    const float m = x.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(m, 0.5f, 1e-5f);  // on the surface
    const Eigen::Vector3f n = p.normals.row(k).transpose();
    EXPECT_NEAR(n.norm(), 1.f, 1e-6f);
    EXPECT_NEAR(n[axis], x[axis] > 0 ? 1.f : -1.f, 1e-6f);  // the face's outward normal
    ++per_side[2 * axis + (x[axis] > 0)];
  }
  // Equal areas get equal shares: 1000 each, binomial sd ~29.
  for (int s = 0; s < 6; ++s) EXPECT_NEAR(per_side[s], 1000, 150) << "side " << s;
  // Normalized: centred on the centroid, largest radius 1; s_O in metres.
  EXPECT_LT(p.points.colwise().mean().norm(), 1e-5f);
  EXPECT_NEAR(p.points.rowwise().norm().maxCoeff(), 1.f, 1e-6f);
  EXPECT_LE(p.scale_m, std::sqrt(3.f) / 2 + 1e-3f);
  EXPECT_GT(p.scale_m, 0.8f);
}

TEST(SamplePoints, SeededAndDeterministic) {
  const ObjectMesh cube = unit_cube();
  const ObjectPoints a = sample_surface_points(cube, 3000, 7);
  const ObjectPoints b = sample_surface_points(cube, 3000, 7);
  const ObjectPoints c = sample_surface_points(cube, 3000, 8);
  EXPECT_TRUE(a.points == b.points);
  EXPECT_TRUE(a.normals == b.normals);
  EXPECT_FALSE(a.points == c.points);
}

TEST(SamplePoints, SphereScaleIsItsRadius) {
  test::TempDir dir;
  test::write_sphere_obj(dir / "s.obj", 0.04, 4);
  const ObjectMesh m = load_mesh_file(dir / "s.obj", {});
  const ObjectPoints p = sample_surface_points(m, 3000, 1);
  // All points lie within the sphere (vertices on it, faces inside) and near it, so seen from
  // the sample centroid c the largest radius is within |c| of r.
  const float r = 0.04f, c = p.centre_m.norm();
  EXPECT_LT(c, 0.003f);
  EXPECT_LE(p.scale_m, r + c + 1e-6f);
  EXPECT_GE(p.scale_m, 0.99f * r - c);
}

TEST(SamplePoints, FlatMeshesFail) {
  ObjectMesh m;
  m.vertices.setZero(3, 3);
  m.faces.resize(1, 3);
  m.faces << 0, 1, 2;
  EXPECT_THROW(sample_surface_points(m, 10, 0), ComponentError);
}

}  // namespace
}  // namespace freehoi
