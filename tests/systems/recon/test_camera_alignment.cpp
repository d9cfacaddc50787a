// Stage 1's elevation search and stage 2's camera alignment on scenes with a known answer: the
// bunny's canonical mesh rendered at a known elevation (I_ref) and at a known pose (M_inpaint).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <random>

#include "product_util.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/recon/alignment_starts.hpp"
#include "systems/recon/camera_alignment.hpp"
#include "systems/recon/elevation_search.hpp"
#include "systems/recon/instantmesh_frame.hpp"
#include "systems/recon/object_scale.hpp"
#include "systems/recon/object_source.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {
namespace {

// The cat (a mesh that is not symmetric), z up, unit radius, with a colour per height band.
ObjectMesh canonical_cat() {
  ObjectMesh m = load_mesh_file(test::open_data_dir() + "meshes/cat.3ds", {1.0f, true});
  const Eigen::RowVector3f lo = m.vertices.colwise().minCoeff(),
                           hi = m.vertices.colwise().maxCoeff();
  m.vertices = (m.vertices.rowwise() - 0.5f * (lo + hi)) / (0.5f * (hi - lo).norm());
  m.vertices = (m.vertices.cast<double>() * canonical_from_y_up().transpose()).cast<float>();
  m.colors.resize(m.vertices.rows(), 3);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) {
    const int band = static_cast<int>(std::floor((m.vertices(i, 2) + 1) * 6));
    m.colors.row(i) << static_cast<std::uint8_t>(60 + 30 * (band % 6)),
        static_cast<std::uint8_t>(200 - 25 * (band % 5)),
        static_cast<std::uint8_t>(90 + 40 * (band % 3));
  }
  return m;
}

// I_ref: the mesh's reference view at `elevation_deg`, unshaded in its vertex colours, smaller
// (and moved by `shift` pixels) in a 320 x 240 frame.
RenderImages reference_view(const ObjectMesh& mesh, double elevation_deg, cv::Point2d shift) {
  ColorsXf colours = mesh.colors.cast<float>() / 255.0f;
  PinholeCamera cam = instantmesh_camera(elevation_deg, 320, 240);
  cam.cx += shift.x, cam.cy += shift.y, cam.fx *= 0.6, cam.fy *= 0.6;
  RenderMesh rm;
  rm.vertices = &mesh.vertices;
  rm.faces = &mesh.faces;
  rm.vertex_colors = &colours;
  RenderSettings rs;
  rs.shade = false;
  return render(cam, {rm}, rs);
}

TEST(ElevationSearch, FindsTheElevationOfTheReferenceView) {
  const ObjectMesh cat = canonical_cat();
  for (double truth : {-12.0, 17.0, 38.0}) {
    const RenderImages ref = reference_view(cat, truth, {40, -20});
    const ElevationResult r = search_elevation(cat, ref.color, ref.mask);
    EXPECT_NEAR(r.elevation_deg, truth, 2.0) << "true " << truth;
    EXPECT_EQ(r.coarse_deg.size(), 11u);
    EXPECT_EQ(r.fine_deg.size(), 21u);
    EXPECT_GT(r.silhouette_iou, 0.85);
  }
  EXPECT_THROW(
      search_elevation(cat, cv::Mat::zeros(10, 10, CV_8UC3), cv::Mat::zeros(10, 10, CV_8U)),
      std::invalid_argument);
}

// The colour half of the stand-in score: the cat's own colours pass, also against masks 2 px
// too large or too small over a cluttered background; the same shape with colours inverted or
// with its channels turned fails; a mesh of one colour is left to the silhouette.
TEST(ElevationSearch, ColoursThatDisagreeWithTheReferenceFailTheMesh) {
  const ObjectMesh cat = canonical_cat();
  const RenderImages view = reference_view(cat, 17.0, {0, 0});
  cv::Mat ref(view.color.size(), CV_8UC3);
  cv::randu(ref, cv::Scalar::all(0), cv::Scalar::all(255));  // clutter behind the object
  view.color.copyTo(ref, view.mask);
  const ElevationSearchSettings s;
  const auto kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::Mat grown, shrunk;
  cv::dilate(view.mask, grown, kernel);
  cv::erode(view.mask, shrunk, kernel);
  for (const cv::Mat& mask : {view.mask, grown, shrunk}) {
    const ElevationResult r = search_elevation(cat, ref, mask, s);
    EXPECT_FALSE(colours_disagree(r, cat, s)) << "correlation " << r.colour_correlation;
    EXPECT_GT(r.silhouette_iou, s.min_iou);
  }
  ObjectMesh inverted = cat, turned = cat, grey = cat;
  inverted.colors = (255 - cat.colors.cast<int>().array()).cast<std::uint8_t>();
  for (Eigen::Index i = 0; i < cat.colors.rows(); ++i)
    turned.colors.row(i) << cat.colors(i, 2), cat.colors(i, 0), cat.colors(i, 1);
  grey.colors.setConstant(127);
  for (const ObjectMesh* wrong : {&inverted, &turned}) {
    const ElevationResult r = search_elevation(*wrong, ref, view.mask, s);
    EXPECT_TRUE(colours_disagree(r, *wrong, s)) << "correlation " << r.colour_correlation;
  }
  EXPECT_TRUE(has_colours(cat));
  EXPECT_FALSE(has_colours(grey));
  EXPECT_FALSE(colours_disagree(search_elevation(grey, ref, view.mask, s), grey, s));
}

// The canonical mesh at `pose` in a 320 x 240 camera with the pose's focal and principal
// point, unshaded (its vertex colours, when it has them).
RenderImages render_at(const ObjectMesh& mesh, const ObjectPose& pose) {
  PinholeCamera cam;
  cam.fx = cam.fy = pose.focal_px, cam.cx = pose.cx, cam.cy = pose.cy, cam.width = 320,
  cam.height = 240;
  ObjectMesh placed = mesh;
  placed.vertices =
      ((mesh.vertices.cast<double>() * pose.R.transpose()).rowwise() + pose.t.transpose())
          .cast<float>();
  const ColorsXf colours = mesh.colors.cast<float>() / 255.0f;
  RenderMesh rm;
  rm.vertices = &placed.vertices;
  rm.faces = &placed.faces;
  if (mesh.colors.rows() == mesh.vertices.rows()) rm.vertex_colors = &colours;
  RenderSettings rs;
  rs.shade = false;
  return render(cam, {rm}, rs);
}

struct AlignmentScene {
  ObjectMesh cat = canonical_cat();
  CanonicalObject obj = make_canonical_object(cat, "test", 3000, 5);
  ObjectPose truth;
  cv::Mat mask, image;
  cv::Mat depth;
  AlignmentScene() {
    truth.R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) * instantmesh_camera(20, 64, 64).R)
                  .eval();
    truth.t = Eigen::Vector3d(0.4, -0.2, 9.0);
    truth.focal_px = 300;
    truth.cx = 159.5, truth.cy = 119.5;
    const RenderImages img = render_at(cat, truth);
    mask = img.mask;
    image = img.color;
    depth = img.depth;
  }
};

TEST(CameraAlignment, GradientMatchesFiniteDifferences) {
  const AlignmentScene sc;
  ObjectPose p = sc.truth;
  p.R = Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix() * p.R;
  p.t += Eigen::Vector3d(0.2, 0.1, 0.5);
  p.focal_px *= 1.03;
  AlignmentObservations o;
  o.mask = &sc.mask;
  o.colours = &sc.obj.point_colours;
  o.image = &sc.image;
  o.depth = &sc.depth;
  CameraAlignmentSettings s;
  // The Sinkhorn gradient is exact at convergence only: converge it, on fewer points.
  s.sinkhorn_iterations = 1500;
  s.sinkhorn_points = 80;
  for (bool fine : {false, true}) {
    Eigen::Matrix<double, 7, 1> g;
    camera_alignment_loss(sc.obj.points, o, p, s, fine, 1.2, &g);
    auto at = [&](int k, double h) {
      ObjectPose q = p;
      Eigen::Matrix<double, 7, 1> d = Eigen::Matrix<double, 7, 1>::Zero();
      d(k) = h;
      const Eigen::Vector3d w = d.segment<3>(0);
      if (w.norm() > 0) q.R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * q.R;
      q.t += d.segment<3>(3);
      q.focal_px *= std::exp(d(6));
      return camera_alignment_loss(sc.obj.points, o, q, s, fine, 1.2, nullptr);
    };
    for (int k = 0; k < 7; ++k) {
      // Small steps: which points are visible (a hard z-buffer) changes as they move, and a
      // step of 1e-4 m already crosses enough of those changes to bend the difference.
      const double h = 1e-5;
      const double fd = (at(k, h) - at(k, -h)) / (2 * h);
      EXPECT_NEAR(g(k), fd, 1e-3 * std::abs(fd) + 1e-4)
          << "parameter " << k << (fine ? " (fine)" : "");
    }
  }
}

TEST(CameraAlignment, RecoversAKnownPoseFromAPerturbedOne) {
  const AlignmentScene sc;
  const Eigen::Matrix3d R0 =
      Eigen::AngleAxisd(0.12, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix() *
      sc.truth.R;
  ObjectPose init = initial_pose(sc.obj.points, R0, sc.mask, 300);
  AlignmentObservations o;
  o.mask = &sc.mask;
  o.colours = &sc.obj.point_colours;
  o.image = &sc.image;
  o.depth = &sc.depth;
  CameraAlignmentSettings s;
  s.optimize_focal = false;
  const CameraAlignmentResult r = align_camera(sc.obj.points, o, init, s);
  const double before = Eigen::AngleAxisd(R0.transpose() * sc.truth.R).angle() * 180 / M_PI;
  const double after = Eigen::AngleAxisd(r.pose.R.transpose() * sc.truth.R).angle() * 180 / M_PI;
  // Up to scale along the rays: compare directions of t.
  const double t_angle =
      std::acos(std::clamp(r.pose.t.normalized().dot(sc.truth.t.normalized()), -1.0, 1.0)) * 180 /
      M_PI;
  std::printf(
      "alignment: rotation error %.2f -> %.2f deg, translation direction %.3f deg, soft IoU %.3f, "
      "fine %d\n",
      before, after, t_angle, r.soft_iou, r.fine);
  EXPECT_LT(after, 3.0);
  EXPECT_LT(after, before / 2);
  EXPECT_LT(t_angle, 0.5);
  EXPECT_GT(r.soft_iou, 0.85);
}

// measured_splat_edge_bias against splat_edge_bias where the latter's assumption holds: a flat
// square facing the camera, sampled on a grid whose outermost points lie half a spacing inside
// its edges, as on splat_edge_bias's straight edge (the corners aside). Turned in the image
// plane, so that counting pixels does not round the reach to whole pixels along each edge.
TEST(CameraAlignment, MeasuredEdgeBiasOfAGridOnASquareIsTheStraightEdgeEstimate) {
  ObjectMesh square;
  square.vertices.resize(4, 3);
  square.vertices << -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0;
  square.faces.resize(2, 3);
  square.faces << 0, 1, 2, 0, 2, 3;
  ObjectPose pose;
  pose.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.t = Eigen::Vector3d(0, 0, 5);
  pose.focal_px = 300, pose.cx = 159.5, pose.cy = 119.5;  // the square: 120 px wide
  const int n = 60;                                       // 2 px apart
  PointsXd grid(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      grid.row(i * n + j) << -1 + (i + 0.5) * 2.0 / n, -1 + (j + 0.5) * 2.0 / n, 0;
  const double spacing = 2;
  for (double sigma : {1.6, 2.0, 2.4}) {  // wide enough to fill the grid's inside
    const SplatSettings splat{sigma, 0.9};
    const double measured = measured_splat_edge_bias(square, grid, pose, 320, 240, splat);
    const double estimate = splat_edge_bias(splat, spacing);
    std::printf("sigma %.1f: measured edge bias %.3f px, straight-edge estimate %.3f px\n", sigma,
                measured, estimate);
    EXPECT_NEAR(measured, estimate, 0.05) << sigma;
  }
}

// The cat's samples crowd its outline, so its splats reach further out than the straight-edge
// estimate says, and a target calibrated by that estimate draws the object too small: with the
// focal held, too far away. Calibrated on the mesh, the distance comes out right.
TEST(CameraAlignment, TheMeshCalibratedTargetKeepsTheObjectsSize) {
  const AlignmentScene sc;
  const Eigen::Matrix3d R0 =
      Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix() *
      sc.truth.R;
  const ObjectPose init = initial_pose(sc.obj.points, R0, sc.mask, 300);
  AlignmentObservations o;
  o.mask = &sc.mask;
  CameraAlignmentSettings s;
  s.optimize_focal = false;
  const double without = align_camera(sc.obj.points, o, init, s).pose.t.norm() / sc.truth.t.norm();
  o.mesh = &sc.cat;
  const double with = align_camera(sc.obj.points, o, init, s).pose.t.norm() / sc.truth.t.norm();
  std::printf("distance / true distance: %.4f with the straight-edge estimate, %.4f calibrated\n",
              without, with);
  EXPECT_NEAR(with, 1.0, 0.01);
  EXPECT_GT(without - 1.0, 2 * std::abs(with - 1.0));
}

// The focal length started at the true one stays near it: a silhouette barely tells a shorter
// focal from a larger object, and Adam's normalized steps let a weakly held focal wander.
TEST(CameraAlignment, TheFocalStartedRightStaysNearIt) {
  const AlignmentScene sc;
  const Eigen::Matrix3d R0 =
      Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix() *
      sc.truth.R;
  const ObjectPose init = initial_pose(sc.obj.points, R0, sc.mask, sc.truth.focal_px);
  AlignmentObservations o;
  o.mask = &sc.mask;
  o.colours = &sc.obj.point_colours;
  o.image = &sc.image;
  o.depth = &sc.depth;
  o.mesh = &sc.cat;
  // At a step of 0.01 (log f) the focal ended 0.87 % long here.
  const CameraAlignmentResult r = align_camera(sc.obj.points, o, init, {});
  std::printf("focal / true focal %.4f\n", r.pose.focal_px / sc.truth.focal_px);
  EXPECT_NEAR(r.pose.focal_px / sc.truth.focal_px, 1.0, 0.005);
}

// A start turned 90 degrees about the cat's up axis from the truth: one alignment from it ends
// several degrees off (the mask alone, 7.0 deg when written), while the other starts include
// one turned back, which fits better and wins.
TEST(AlignmentStarts, AStartTurnedAwayFromTheTruthLosesToAnotherStart) {
  const AlignmentScene sc;
  const Eigen::Matrix3d R0 =
      sc.truth.R * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ObjectPose init = initial_pose(sc.obj.points, R0, sc.mask, sc.truth.focal_px);
  AlignmentObservations o;
  o.mask = &sc.mask;
  o.mesh = &sc.cat;
  CameraAlignmentSettings s;
  s.optimize_focal = false;
  const double one = rotation_angle_deg(align_camera(sc.obj.points, o, init, s).pose.R, sc.truth.R);
  AlignmentStartsSettings starts;
  starts.keep_first = false;
  const AlignmentStartsResult r = align_from_starts(sc.obj.points, o, init, s, starts);
  const double several = rotation_angle_deg(r.best.pose.R, sc.truth.R);
  std::printf("rotation error: one start %.1f deg, several %.1f deg (start %d, %d full runs)\n",
              one, several, r.best_start, r.full_runs);
  EXPECT_GT(one, 5.0);
  EXPECT_LT(several, 3.0);
  EXPECT_LT(several, one / 2);
  EXPECT_NE(r.best_start, 0);
  EXPECT_GT(r.best.soft_iou, r.first_iou + 0.01);
}

// A box with a square footprint looks the same turned 90 degrees about its up axis: the
// alignment from the true pose is ambiguous (a second pose about 90 degrees away fits alike),
// while the cat's, from its true pose, is not.
TEST(AlignmentStarts, PosesThatFitAlikeFlagTheAlignmentAmbiguous) {
  auto run = [](const ObjectMesh& mesh, double turn_deg) {
    const CanonicalObject obj = make_canonical_object(mesh, "test", 3000, 5);
    ObjectPose truth;
    truth.R = instantmesh_camera(20, 64, 64).R *
              Eigen::AngleAxisd(turn_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    truth.t = Eigen::Vector3d(0.2, -0.1, 9.0);
    truth.focal_px = 300, truth.cx = 159.5, truth.cy = 119.5;
    const cv::Mat mask = render_at(mesh, truth).mask;
    AlignmentObservations o;
    o.mask = &mask;
    o.mesh = &mesh;
    CameraAlignmentSettings s;
    s.optimize_focal = false;
    const AlignmentStartsResult r = align_from_starts(
        obj.points, o, initial_pose(obj.points, truth.R, mask, truth.focal_px), s, {});
    std::printf("best soft IoU %.4f, runner-up %.4f at %.1f deg, ambiguous %d\n", r.best.soft_iou,
                r.runner_up_iou, r.runner_up_deg, r.ambiguous);
    return r;
  };
  const AlignmentStartsResult box =
      run(test::box_mesh({-0.6f, -0.6f, -0.35f}, {0.6f, 0.6f, 0.35f}), 25);
  EXPECT_TRUE(box.ambiguous);
  EXPECT_NEAR(box.runner_up_deg, 90, 10);
  const AlignmentStartsResult cat = run(canonical_cat(), 0);
  EXPECT_FALSE(cat.ambiguous);
  EXPECT_GT(cat.best.soft_iou, 0.85);
}

}  // namespace
}  // namespace freehoi

namespace freehoi {
namespace {

// Metric depth fixes the scale: the cat posed in canonical units, rendered at lambda = 0.07
// m/unit for the depth map, with a "hand" mask over part of it; the median ratio is 0.07.
TEST(ObjectScale, FromMetricDepthIsTheTrueScale) {
  const ObjectMesh cat = canonical_cat();
  ObjectPose pose;
  pose.R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.t = Eigen::Vector3d(0.1, -0.2, 6.0);
  PinholeCamera cam;
  cam.fx = cam.fy = 400, cam.cx = 160, cam.cy = 120, cam.width = 320, cam.height = 240;
  const double lambda = 0.07;
  ObjectMesh metric = cat;
  metric.vertices =
      (((cat.vertices.cast<double>() * pose.R.transpose()).rowwise() + pose.t.transpose()) * lambda)
          .cast<float>();
  RenderMesh rm;
  rm.vertices = &metric.vertices;
  rm.faces = &metric.faces;
  const RenderImages truth = render(cam, {rm});
  cv::Mat hand = cv::Mat::zeros(truth.mask.size(), CV_8U);
  cv::rectangle(hand, cv::Rect(150, 100, 30, 30), cv::Scalar(255), cv::FILLED);
  const ObjectScaleResult r =
      object_scale_from_depth(cat, pose, cam, truth.depth, hand, truth.mask);
  ASSERT_GE(r.pixels, 100);
  EXPECT_NEAR(r.lambda, lambda, 1e-4);
  // No depth where the object is: no scale (the caller falls back to the hand's depth).
  const ObjectScaleResult none = object_scale_from_depth(
      cat, pose, cam, cv::Mat::zeros(truth.depth.size(), CV_32F), hand, truth.mask);
  EXPECT_EQ(none.lambda, 0);
}

}  // namespace
}  // namespace freehoi
