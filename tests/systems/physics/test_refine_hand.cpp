// refine_hand on the bunny with the built-in hand pressed 2 cm into its top: penetration goes
// (by the PD and PV metrics, not only by the loss), contact stays, the hand stays where it was.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "systems/contact/contact_map.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/physics/refine_hand.hpp"
#include "systems/touch/tta_system.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

// The bunny, 15 cm across, centred at the origin; its points (800, metres).
struct Bunny {
  ObjectMesh mesh;
  PointsXd points;
  Bunny() {
    mesh = seal_mesh(load_mesh_file(test::open_data_dir() + "meshes/bunny.obj", {}));
    const Eigen::RowVector3f lo = mesh.vertices.colwise().minCoeff(),
                             hi = mesh.vertices.colwise().maxCoeff();
    mesh.vertices = (mesh.vertices.rowwise() - 0.5f * (lo + hi)) * (0.15f / (hi - lo).maxCoeff());
    points.resize(800, 3);
    for (Eigen::Index i = 0; i < 800; ++i)
      points.row(i) = mesh.vertices.row(i * (mesh.vertices.rows() / 800)).cast<double>();
  }
};

// Palm down, its lowest vertex `depth_m` below the bunny's top vertex.
ManoParams hand_on_top(const HandModel& model, const ObjectMesh& bunny, float depth_m) {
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
      bunny.vertices.row(top) - rest.vertices.row(low) + Eigen::RowVector3f(0, -depth_m, 0);
  for (int c = 0; c < 3; ++c) p.transl[static_cast<std::size_t>(c)] = shift[c];
  return p;
}

TEST(RefineHand, RemovesPenetrationAndKeepsContact) {
  const HandModel model = load_webxr_hand(test::open_data_dir() + "hand/right.glb");
  const HandPhysics physics = make_hand_physics(model);
  const Bunny b;
  const ObjectMesh& bunny = b.mesh;
  const PointsXd& points = b.points;
  ManoParams p = hand_on_top(model, bunny, 0.02f);  // 2 cm in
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

// Test-time adaptation's settings with given contact targets. The truth: the hand resting on
// the bunny's top (pressed 2 cm in, then refined out); its contact maps are the targets. The
// pose moves, global placement included, and no pose deeper than the start is kept.
struct FingerScene {
  HandModel model = load_webxr_hand(test::open_data_dir() + "hand/right.glb");
  HandPhysics physics = make_hand_physics(model);
  Bunny b;
  ManoParams truth_params;
  PointsXf truth;
  ContactMaps targets;
  FingerScene() {
    truth_params = hand_on_top(model, b.mesh, 0.02f);
    refine_hand(model, physics, b.mesh, b.points, truth_params);
    truth = pose_hand(model, truth_params).vertices;
    const ContactMapResult maps = compute_contact_maps(b.points, truth.cast<double>());
    targets.object = maps.object;
    targets.hand = maps.hand;
  }
  // The truth with every finger joint turned by `bend_rad` about its third axis.
  ManoParams bent(float bend_rad) const {
    ManoParams p = truth_params;
    for (int i = 0; i < 15; ++i) p.hand_pose[static_cast<std::size_t>(3 * i + 2)] += bend_rad;
    return p;
  }
  double pd(const ManoParams& p) const {
    return penetration_depth_cm(pose_hand(model, p).vertices, b.mesh);
  }
  double pv(const ManoParams& p) const {
    return penetration_volume_cm3(
        seal_mesh(ObjectMesh{pose_hand(model, p).vertices, model.faces, {}}), b.mesh);
  }
  double to_truth_mm(const ManoParams& p) const {
    return mpvpe_mm(pose_hand(model, p).vertices, truth);
  }
};

TEST(TestTimeAdaptation, BringsLiftedFingersBackToTheirContacts) {
  const FingerScene s;
  ASSERT_EQ(penetration_depth_cm(s.truth, s.b.mesh), 0.0);
  ASSERT_GT(std::count(s.targets.hand.begin(), s.targets.hand.end(), 1), 0);
  ManoParams p = s.bent(0.4f);  // the fingers lifted off the bunny
  const double mm0 = s.to_truth_mm(p);
  // The finger pose alone: the fingers go back to the truth's.
  RefineHandSettings fingers = tta_settings(150);
  fingers.move_global = false;
  ManoParams q = p;
  const RefineHandReport report =
      refine_hand(s.model, s.physics, s.b.mesh, s.b.points, q, fingers, &s.targets);
  std::printf("fingers: MPVPE to the truth %.2f -> %.2f mm, PD %.3f cm\n", mm0, s.to_truth_mm(q),
              s.pd(q));
  EXPECT_EQ(report.iterations, 150);  // all of them: no stop at the first free pose
  EXPECT_LT(report.final_loss, report.initial_loss);
  EXPECT_LT(s.to_truth_mm(q), 0.3 * mm0);
  EXPECT_LT(s.pd(q), 0.05);
  EXPECT_EQ(std::vector<float>(q.transl.begin(), q.transl.end()),
            std::vector<float>(s.truth_params.transl.begin(), s.truth_params.transl.end()));
  // The default, with the global placement free: a lower loss than the fingers' alone, at no
  // penetration, but the hand moves off the truth (the loss's minimum is not at the truth's
  // pose: its contact maps are thresholded at 4.5 mm). The trade measured in docs/touch.md.
  const RefineHandReport free =
      refine_hand(s.model, s.physics, s.b.mesh, s.b.points, p, tta_settings(150), &s.targets);
  std::printf("global free: loss %.4f (fingers %.4f), MPVPE to the truth %.2f mm, PD %.3f cm\n",
              free.final_loss, report.final_loss, s.to_truth_mm(p), s.pd(p));
  EXPECT_LT(free.final_loss, report.final_loss);
  EXPECT_LT(s.pd(p), 0.05);
}

TEST(TestTimeAdaptation, BringsAHandShiftedOffItsObjectOntoIt) {
  const FingerScene s;
  ManoParams p = s.truth_params;
  p.transl[1] += 0.008f;  // 8 mm above the bunny, the pose the truth's
  ASSERT_FALSE(in_contact(pose_hand(s.model, p).vertices, s.b.mesh));
  const double mm0 = s.to_truth_mm(p);
  refine_hand(s.model, s.physics, s.b.mesh, s.b.points, p, tta_settings(150), &s.targets);
  std::printf("MPVPE to the truth %.2f -> %.2f mm, PD %.3f cm\n", mm0, s.to_truth_mm(p), s.pd(p));
  EXPECT_TRUE(in_contact(pose_hand(s.model, p).vertices, s.b.mesh));
  EXPECT_LT(s.to_truth_mm(p), mm0);
  EXPECT_LT(s.pd(p), 0.05);
  // With the finger pose alone the hand stays where it was put.
  RefineHandSettings fingers = tta_settings(150);
  fingers.move_global = false;
  ManoParams q = s.truth_params;
  q.transl[1] += 0.008f;
  refine_hand(s.model, s.physics, s.b.mesh, s.b.points, q, fingers, &s.targets);
  EXPECT_EQ(q.transl[1], s.truth_params.transl[1] + 0.008f);
}

TEST(TestTimeAdaptation, FingersThatSankInComeOutSome) {
  const FingerScene s;
  ManoParams p = s.bent(-0.4f);  // the fingers curled into the bunny
  const double pd0 = s.pd(p), pv0 = s.pv(p);
  ASSERT_GT(pd0, 0.2);
  refine_hand(s.model, s.physics, s.b.mesh, s.b.points, p, tta_settings(150), &s.targets);
  const double pd1 = s.pd(p), pv1 = s.pv(p);
  std::printf("PD %.3f -> %.3f cm, PV %.3f -> %.3f cm3\n", pd0, pd1, pv0, pv1);
  EXPECT_LT(pd1, 0.9 * pd0);
  EXPECT_LT(pv1, 0.9 * pv0);

  ContactMaps wrong = s.targets;
  wrong.object.resize(10);
  try {
    refine_hand(s.model, s.physics, s.b.mesh, s.b.points, p, tta_settings(1), &wrong);
    FAIL() << "targets of the wrong size were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("10 object contact targets for 800 object points"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace freehoi
