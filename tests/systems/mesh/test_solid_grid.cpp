#include <gtest/gtest.h>

#include "systems/mesh/solid_grid.hpp"

namespace freehoi {
namespace {

// A unit cube (closed) and the same cube with its top missing (open, as many real meshes are).
void cube(bool open, PointsXf& v, FacesXi& f) {
  v.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    v.row(i) << ((i & 1) ? 1.f : 0.f), ((i & 2) ? 1.f : 0.f), ((i & 4) ? 1.f : 0.f);
  FacesXi all(12, 3);
  all << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
      1, 3, 5, 3, 7, 5;
  f = open ? FacesXi(all.bottomRows(10)) : all;  // without the z = 0 face pair
}

TEST(InsideTest, AgreesWithInsidePointsAndOutsideTheBoxIsOutside) {
  PointsXf v;
  FacesXi f;
  cube(false, v, f);
  PointsXf p(5, 3);
  p << 0.5f, 0.5f, 0.5f, 1.5f, 0.5f, 0.5f, -0.2f, 0.3f, 0.7f, 0.9f, 0.1f, 0.2f, 0.5f, 0.5f, 1.2f;
  const auto in = inside_points(v, f, p);
  const InsideTest t(v, f);
  const std::vector<std::uint8_t> want = {1, 0, 0, 1, 0};
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    EXPECT_EQ(in[static_cast<std::size_t>(i)], want[static_cast<std::size_t>(i)]) << i;
    EXPECT_EQ(t.inside(p.row(i).transpose().cast<double>()), want[static_cast<std::size_t>(i)] == 1)
        << i;
  }
  // An open mesh (no z = 0 and no x = 1 faces): the ray along +x from a point past x = 1
  // crosses the mesh once (at x = 0), an odd count, yet the point is outside the mesh's box.
  cube(true, v, f);
  PointsXf q(1, 3);
  q << 1.5f, 0.5f, 0.5f;
  FacesXi no_far_face(f.rows() - 2, 3);
  int k = 0;
  for (Eigen::Index r = 0; r < f.rows(); ++r) {
    bool far = true;
    for (int c = 0; c < 3; ++c) far = far && v(f(r, c), 0) == 1.f;
    if (!far) no_far_face.row(k++) = f.row(r);
  }
  ASSERT_EQ(k, no_far_face.rows());
  EXPECT_EQ(inside_points(v, no_far_face, q)[0], 0);  // beyond the mesh's box
  EXPECT_FALSE(InsideTest(v, no_far_face).inside(q.row(0).transpose().cast<double>()));
}

// A closed cube with a stray triangle beside it (as sealing can leave a flap): the ray towards
// -x from any point past the flap crosses it once more, so that ray alone calls the cube's
// inside outside and the gap between flap and cube inside. The rays along y and z outvote it.
TEST(InsideTest, ThreeRaysOutvoteAStrayFlap) {
  PointsXf v;
  FacesXi f;
  cube(false, v, f);
  PointsXf vf(11, 3);
  vf.topRows(8) = v;
  vf.row(8) << -1.5f, -1.f, -1.f;
  vf.row(9) << -1.5f, 2.f, -1.f;
  vf.row(10) << -1.5f, 0.5f, 2.f;
  FacesXi ff(13, 3);
  ff.topRows(12) = f;
  ff.row(12) << 8, 9, 10;
  PointsXf p(3, 3);
  p << 0.5f, 0.5f, 0.5f,  // inside the cube
      -0.5f, 0.5f, 0.5f,  // between flap and cube: outside
      0.2f, 0.8f, 0.3f;   // inside the cube
  const std::vector<std::uint8_t> want = {1, 0, 1};
  const auto in = inside_points(vf, ff, p);
  const InsideTest t(vf, ff);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    EXPECT_EQ(in[static_cast<std::size_t>(i)], want[static_cast<std::size_t>(i)]) << i;
    EXPECT_EQ(t.inside(p.row(i).transpose().cast<double>()), want[static_cast<std::size_t>(i)] == 1)
        << i;
  }
}

}  // namespace
}  // namespace freehoi
