#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "systems/mesh/mesh_distance.hpp"
#include "systems/render/contact_heat.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {
namespace {

// An axis-aligned cube of side s centred at c, rotated by R about its centre.
void cube(double s, const Eigen::Vector3d& c, const Eigen::Matrix3d& R, PointsXf& V, FacesXi& F) {
  V.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p(((i & 1) ? 0.5 : -0.5) * s, ((i & 2) ? 0.5 : -0.5) * s,
                            ((i & 4) ? 0.5 : -0.5) * s);
    V.row(i) = (R * p + c).cast<float>().transpose();
  }
  F.resize(12, 3);
  F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1,
      3, 5, 3, 7, 5;
}

PinholeCamera camera() {
  PinholeCamera cam;
  cam.fx = cam.fy = 500;
  cam.cx = cam.cy = 199.5;
  cam.width = cam.height = 400;
  return cam;
}

// Closed form: a 10 cm cube centred at the origin; points on its surface, inside, 5 mm out
// (heat 0.5 with a 10 mm range), 2.5 mm out along an edge diagonal, and 20 mm out.
TEST(ContactHeat, FollowsTheDistanceToTheOtherSurface) {
  PointsXd v(8, 3);
  for (int i = 0; i < 8; ++i)
    v.row(i) << (i & 1 ? 0.05 : -0.05), (i & 2 ? 0.05 : -0.05), (i & 4 ? 0.05 : -0.05);
  FacesXi f(12, 3);
  f << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1,
      3, 5, 3, 7, 5;
  const MeshDistance cube(v, f);
  PointsXf p(6, 3);
  const float e = 0.05f + 0.0025f / std::sqrt(2.0f);
  p << 0.05f, 0, 0, 0.01f, 0.02f, 0, 0.055f, 0, 0, e, e, 0, 0, 0, -0.07f, 0, 0.0575f, 0.01f;
  const std::vector<float> h = contact_heat(p, cube, 0.01);
  ASSERT_EQ(h.size(), 6u);
  EXPECT_NEAR(h[0], 1.0f, 1e-5f);   // on the surface
  EXPECT_NEAR(h[1], 1.0f, 1e-6f);   // inside
  EXPECT_NEAR(h[2], 0.5f, 1e-5f);   // 5 mm out
  EXPECT_NEAR(h[3], 0.75f, 1e-4f);  // 2.5 mm from the edge
  EXPECT_NEAR(h[4], 0.0f, 1e-6f);   // 20 mm out
  EXPECT_NEAR(h[5], 0.25f, 1e-4f);  // 7.5 mm out
}

TEST(Rasterizer, AxisAlignedCubeSilhouetteAndDepthAreClosedForm) {
  PointsXf V;
  FacesXi F;
  cube(0.2, {0, 0, 1}, Eigen::Matrix3d::Identity(), V, F);
  const RenderImages img = render(camera(), {RenderMesh{&V, &F}});
  // Front face at z = 0.9 projects to a square of side 500 * 0.2 / 0.9 pixels.
  const double side = 500 * 0.2 / 0.9;
  const double area = cv::countNonZero(img.mask);
  EXPECT_NEAR(area, side * side, 4 * side);  // within one pixel ring of the boundary
  EXPECT_NEAR(img.depth.at<float>(200, 200), 0.9, 1e-6);
  EXPECT_EQ(img.depth.at<float>(5, 5), 0.0f);
  EXPECT_EQ(img.mesh_index.at<short>(200, 200), 0);
  EXPECT_EQ(img.mesh_index.at<short>(5, 5), -1);
}

TEST(Rasterizer, RotatedCubeMatchesTheHullOfItsProjectedCorners) {
  PointsXf V;
  FacesXi F;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  cube(0.2, {0.05, -0.03, 1.2}, R, V, F);
  const PinholeCamera cam = camera();
  const RenderImages img = render(cam, {RenderMesh{&V, &F}});
  // A convex solid's silhouette is the convex hull of its projected corners.
  std::vector<cv::Point2f> corners, hull;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector2d p = cam.project(V.row(i).cast<double>().transpose());
    corners.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  }
  cv::convexHull(corners, hull);
  const double hull_area = cv::contourArea(hull), perimeter = cv::arcLength(hull, true);
  EXPECT_NEAR(cv::countNonZero(img.mask), hull_area, perimeter);
  // Depth at the pixel of the nearest corner's projection equals that corner's depth.
  int nearest = 0;
  for (int i = 1; i < 8; ++i)
    if (cam.to_camera(V.row(i).cast<double>().transpose()).z() <
        cam.to_camera(V.row(nearest).cast<double>().transpose()).z())
      nearest = i;
  const Eigen::Vector3d nc = cam.to_camera(V.row(nearest).cast<double>().transpose());
  // The ray through the image centre hits the face plane; check depth along it by ray casting.
  const Eigen::Vector2d centre = cam.project(Eigen::Vector3d(0.05, -0.03, 1.2));
  const int u = static_cast<int>(std::lround(centre.x())),
            v = static_cast<int>(std::lround(centre.y()));
  const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
  double best = 1e9;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {  // Moller-Trumbore, in camera coordinates
    const Eigen::Vector3d a = cam.to_camera(V.row(F(f, 0)).cast<double>().transpose()),
                          b = cam.to_camera(V.row(F(f, 1)).cast<double>().transpose()),
                          c = cam.to_camera(V.row(F(f, 2)).cast<double>().transpose());
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = ray.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector3d s = -a;
    const double bu = s.dot(p) / det, q_dot = ray.dot(s.cross(e1)) / det;
    if (bu < 0 || q_dot < 0 || bu + q_dot > 1) continue;
    best = std::min(best, e2.dot(s.cross(e1)) / det);
  }
  EXPECT_NEAR(img.depth.at<float>(v, u), best, 1e-5);  // t along a ray with z = 1 is the depth
  EXPECT_GT(img.depth.at<float>(v, u), nc.z() - 1e-6);
}

TEST(Rasterizer, NearerMeshWinsAndLabelsFollowVertices) {
  PointsXf A, B;
  FacesXi FA, FB;
  cube(0.2, {0, 0, 1.0}, Eigen::Matrix3d::Identity(), A, FA);
  cube(0.1, {0, 0, 0.7}, Eigen::Matrix3d::Identity(), B, FB);
  std::vector<int> labels(8, 7);
  RenderMesh a{&A, &FA}, b{&B, &FB};
  b.vertex_labels = &labels;
  b.color = {1, 0, 0};
  const RenderImages img = render(camera(), {a, b});
  EXPECT_EQ(img.mesh_index.at<short>(200, 200), 1);
  EXPECT_NEAR(img.depth.at<float>(200, 200), 0.65, 1e-6);
  EXPECT_EQ(img.label.at<int>(200, 200), 7);
  const cv::Vec3b c = img.color.at<cv::Vec3b>(200, 200);  // BGR: red, shaded
  EXPECT_GT(c[2], 200);
  EXPECT_EQ(c[0], 0);
  // Outside the small cube, the big one: silhouette of the small cube is its front face.
  const double small_side = 500 * 0.1 / 0.65;
  int count = 0;
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 400; ++x) count += img.mesh_index.at<short>(y, x) == 1;
  EXPECT_NEAR(count, small_side * small_side, 4 * small_side);
}

TEST(Rasterizer, ThreadCountDoesNotChangeTheImage) {
  PointsXf V;
  FacesXi F;
  cube(0.3, {0.02, 0.01, 1.1},
       Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(), V, F);
  RenderSettings one_band;
  one_band.band_rows = 400;
  const RenderImages a = render(camera(), {RenderMesh{&V, &F}}),
                     b = render(camera(), {RenderMesh{&V, &F}}, one_band);
  EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0);
}

TEST(Rasterizer, LookAtPutsUpUpAndTheTargetInTheCentre) {
  const PinholeCamera cam = PinholeCamera::look_at({0, 0, -1}, {0, 0, 0}, {0, 1, 0}, 60, 201, 201);
  const Eigen::Vector2d centre = cam.project({0, 0, 0}), above = cam.project({0, 0.1, 0});
  EXPECT_NEAR(centre.x(), 100, 1e-9);
  EXPECT_NEAR(centre.y(), 100, 1e-9);
  EXPECT_LT(above.y(), centre.y());  // world up is image up
  EXPECT_THROW(render(PinholeCamera{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
