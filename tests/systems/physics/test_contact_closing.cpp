// The contact closing of stage 3 and of generation (systems/physics/contact_closing.hpp) on a scene
// with known ground truth: a synthetic poke's true hand touching the bunny, moved back off the
// surface.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "systems/contact/contact_map.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/sample_points.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/mesh/solid_grid.hpp"
#include "systems/physics/contact_closing.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/synth/synthetic_clip.hpp"
#include "systems/touch/settle_contact_system.hpp"

namespace freehoi {
namespace {

struct PokeScene {
  HandModel model = load_hand_model("builtin-right");
  HandPhysics physics = make_hand_physics(model);
  ObjectMesh object;  // sealed, world frame, metres
  PointsXd points;    // on its surface
  ManoParams truth;   // touching it
  PokeScene() {
    MeshLoadSettings load;
    load.drop_degenerate_faces = true;
    const ObjectMesh bunny = load_mesh_file(test::open_data_dir() + "meshes/bunny_viz.ply", load);
    SyntheticClipSettings set;
    set.action = "poke";
    const SyntheticClip clip = render_synthetic_clip(
        bunny, "bunny", model, cv::imread(test::open_data_dir() + "images/building.jpg"), set);
    const int t = (clip.contact_first + clip.contact_last) / 2;
    const auto ti = static_cast<std::size_t>(t);
    object = seal_mesh(clip.object);
    object.vertices =
        ((object.vertices.cast<double>() * clip.object_rotation[ti].transpose()).rowwise() +
         clip.object_offset_m[ti].transpose())
            .cast<float>();
    points = sample_surface_points(object, 3000, 1).points_m();
    truth = clip.hand[ti];
  }
  // The hand moved off the surface in 0.5 mm steps, each along the direction from the object
  // to the hand's deepest (or nearest) vertex, until its gap is at least `gap_m`.
  ManoParams backed_off(double gap_m) const {
    const MeshDistance surface(object.vertices.cast<double>(), object.faces);
    ManoParams h = truth;
    for (int step = 0; step < 200; ++step) {
      const PointsXf V = pose_hand(model, h).vertices;
      double best = 1e9;
      Eigen::Vector3d away = Eigen::Vector3d::UnitY();
      for (Eigen::Index v = 0; v < V.rows(); ++v) {
        const Eigen::Vector3d p = V.row(v).cast<double>().transpose();
        const ClosestPoint c = surface.closest(p);
        if (c.signed_distance < best)  // inside, the surface is the way out
          best = c.signed_distance,
          away = (c.signed_distance < 0 ? -1.0 : 1.0) * (p - c.point).normalized();
      }
      if (best >= gap_m) break;
      for (int k = 0; k < 3; ++k) h.transl[k] += static_cast<float>(5e-4 * away[k]);
    }
    return h;
  }
};

const PokeScene& scene() {
  static const PokeScene s;
  return s;
}

double hand_map_iou(const PokeScene& s, const ManoParams& a, const ManoParams& b) {
  const auto ma = compute_contact_maps(s.points, pose_hand(s.model, a).vertices.cast<double>());
  const auto mb = compute_contact_maps(s.points, pose_hand(s.model, b).vertices.cast<double>());
  double i = 0, u = 0;
  for (std::size_t v = 0; v < ma.hand.size(); ++v)
    i += ma.hand[v] && mb.hand[v], u += ma.hand[v] || mb.hand[v];
  return u > 0 ? i / u : 0;
}

TEST(ContactClosing, PullsAHandThatStopsShortOntoTheObject) {
  const PokeScene& s = scene();
  EXPECT_LT(hand_object_gap_m(pose_hand(s.model, s.truth).vertices, s.object), 0.002);
  ManoParams hand = s.backed_off(0.005);
  const double gap = hand_object_gap_m(pose_hand(s.model, hand).vertices, s.object);
  EXPECT_GE(gap, 0.005);
  EXPECT_LT(gap, 0.0056);
  const double iou_before = hand_map_iou(s, hand, s.truth);
  const ContactClosingResult r = close_contact(s.model, s.physics, s.object, s.points, hand);
  ASSERT_TRUE(r.applied);
  EXPECT_NEAR(r.gap_before_m, gap, 1e-9);
  EXPECT_GT(r.attracted, 0);
  const PointsXf V = pose_hand(s.model, hand).vertices;
  EXPECT_NEAR(r.gap_after_m, hand_object_gap_m(V, s.object), 1e-9);
  EXPECT_LT(r.gap_after_m, 0.002) << "before: " << gap;
  // Nothing pushed inside, the hand moved by millimetres, and its contact map nearer the
  // truth's.
  const InsideTest inside(s.object.vertices, s.object.faces);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    EXPECT_FALSE(inside.inside(V.row(v).cast<double>().transpose())) << "vertex " << v;
  const ManoParams start = s.backed_off(0.005);
  const Eigen::Vector3f moved =
      Eigen::Vector3f(hand.transl.data()) - Eigen::Vector3f(start.transl.data());
  EXPECT_LT(moved.norm(), 0.01);
  const double iou_after = hand_map_iou(s, hand, s.truth);
  std::printf(
      "[ info ] gap %.2f -> %.2f mm, %d vertices attracted, hand contact IoU with the "
      "truth %.2f -> %.2f\n",
      gap * 1e3, r.gap_after_m * 1e3, r.attracted, iou_before, iou_after);
  EXPECT_GT(iou_after, iou_before);
}

TEST(ContactClosing, LeavesTouchingAndFarHandsAlone) {
  const PokeScene& s = scene();
  for (const double gap : {0.0, 0.02}) {
    ManoParams hand = s.backed_off(gap);
    const ManoParams before = hand;
    const ContactClosingResult r = close_contact(s.model, s.physics, s.object, s.points, hand);
    EXPECT_FALSE(r.applied) << gap;
    EXPECT_EQ(r.attracted, 0) << gap;
    EXPECT_EQ(hand.hand_pose, before.hand_pose) << gap;
    EXPECT_EQ(r.gap_after_m, r.gap_before_m);
  }
  ManoParams hand = s.backed_off(0.005);
  ContactClosingSettings off;
  off.enabled = false;
  EXPECT_FALSE(close_contact(s.model, s.physics, s.object, s.points, hand, off).applied);
  EXPECT_THROW(close_contact(s.model, s.physics, ObjectMesh{}, s.points, hand),
               std::invalid_argument);
}

// Generation's reach (3 cm): the 2 cm gap that reconstruction's 1 cm leaves (test above) is
// closed, without pushing the hand inside.
TEST(ContactClosing, GenerationsSettingsCloseAGapOfTwoCentimetres) {
  const PokeScene& s = scene();
  ManoParams hand = s.backed_off(0.02);
  const ContactClosingResult r =
      close_contact(s.model, s.physics, s.object, s.points, hand, generation_contact_closing());
  std::printf("[ info ] gap %.2f -> %.2f mm\n", r.gap_before_m * 1e3, r.gap_after_m * 1e3);
  ASSERT_TRUE(r.applied);
  EXPECT_GE(r.gap_before_m, 0.02);
  EXPECT_LT(r.gap_after_m, 0.005);  // touching by the evaluation's 5 mm
  EXPECT_EQ(penetration_depth_cm(pose_hand(s.model, hand).vertices, s.object), 0.0);
}

}  // namespace
}  // namespace freehoi
