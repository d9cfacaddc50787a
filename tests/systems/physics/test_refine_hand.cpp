// refine_hand on the bunny with the built-in hand pressed 2 cm into its top: penetration goes
// (by the PD and PV metrics, not only by the loss), contact stays, the hand stays where it was.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/physics/refine_hand.hpp"

namespace freehoi {
namespace {

const std::string kData = std::string(FREEHOI_SOURCE_DIR) + "/data/open/";

TEST(RefineHand, RemovesPenetrationAndKeepsContact) {
  const HandModel model = load_webxr_hand(kData + "hand/right.glb");
  const HandPhysics physics = make_hand_physics(model);
  ObjectMesh bunny = seal_mesh(load_mesh_file(kData + "meshes/bunny.obj", {}));
  const Eigen::RowVector3f lo = bunny.vertices.colwise().minCoeff(),
                           hi = bunny.vertices.colwise().maxCoeff();
  bunny.vertices = (bunny.vertices.rowwise() - 0.5f * (lo + hi)) * (0.15f / (hi - lo).maxCoeff());
  PointsXd points(800, 3);
  for (Eigen::Index i = 0; i < 800; ++i)
    points.row(i) = bunny.vertices.row(i * (bunny.vertices.rows() / 800)).cast<double>();
  // Palm down, its lowest vertex 2 cm below the bunny's top.
  ManoParams p;
  const Eigen::AngleAxisd aa(
      Eigen::Quaterniond::FromTwoVectors(palmar_direction(model), Eigen::Vector3d(0, -1, 0)));
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  p.global_rot = {static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z())};
  for (int i = 0; i < 15; ++i) p.hand_pose[static_cast<std::size_t>(3 * i + 2)] = 0.15f;
  const HandPose rest = pose_hand(model, p);
  Eigen::Index top, low;
  bunny.vertices.col(1).maxCoeff(&top);
  rest.vertices.col(1).minCoeff(&low);
  const Eigen::RowVector3f shift =
      bunny.vertices.row(top) - rest.vertices.row(low) + Eigen::RowVector3f(0, -0.02f, 0);
  for (int c = 0; c < 3; ++c) p.transl[static_cast<std::size_t>(c)] = shift[c];

  const PointsXf before = pose_hand(model, p).vertices;
  ObjectMesh hand_before{before, model.faces, {}};
  const double pd0 = penetration_depth_cm(before, bunny),
               pv0 = penetration_volume_cm3(seal_mesh(hand_before), bunny);
  ASSERT_GT(pd0, 0.3);
  ASSERT_GT(pv0, 0.1);
  const RefineHandReport report = refine_hand(model, physics, bunny, points, p);
  const PointsXf after = pose_hand(model, p).vertices;
  ObjectMesh hand_after{after, model.faces, {}};
  const double pd1 = penetration_depth_cm(after, bunny),
               pv1 = penetration_volume_cm3(seal_mesh(hand_after), bunny);
  std::printf(
      "PD %.3f -> %.3f cm, PV %.3f -> %.3f cm3, %d iterations, MPVPE to the start %.2f mm\n", pd0,
      pd1, pv0, pv1, report.iterations, mpvpe_mm(after, before));
  EXPECT_LT(pd1, 0.05);
  EXPECT_LT(pv1, 0.01);
  EXPECT_EQ(report.final_penetration, 0.0);
  EXPECT_LT(report.final_loss, report.initial_loss);
  EXPECT_TRUE(in_contact(after, bunny));     // touching, within 5 mm
  EXPECT_LT(mpvpe_mm(after, before), 20.0);  // pushed out, not thrown away
  EXPECT_GT(mpvpe_mm(after, before), 2.0);
}

}  // namespace
}  // namespace freehoi
