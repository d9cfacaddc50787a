#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "build_paths.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/physics/refinement_loss.hpp"

namespace freehoi {
namespace {

void cube(double s, const Eigen::Vector3d& c, PointsXd& V, FacesXi& F) {
  V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    V.row(i) = (Eigen::Vector3d(((i & 1) ? 0.5 : -0.5) * s, ((i & 2) ? 0.5 : -0.5) * s,
                                ((i & 4) ? 0.5 : -0.5) * s) +
                c)
                   .transpose();
  F.resize(12, 3);  // outward
  F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1,
      3, 5, 3, 7, 5;
}

// The bunny (sealed, 0.15 m) and the built-in hand posed so that its palm presses ~8 mm into
// the bunny's top: shared by the tests below.
struct LossScene {
  HandModel model = load_webxr_hand(test::open_data_dir() + "hand/right.glb");
  HandPhysics physics = make_hand_physics(model);
  PointsXd bunny_v;
  FacesXi bunny_f;
  std::unique_ptr<MeshDistance> bunny;
  PointsXd object_points;
  ManoParams params;
  LossScene() {
    const ObjectMesh m = seal_mesh(load_mesh_file(test::open_data_dir() + "meshes/bunny.obj", {}));
    PointsXd v = m.vertices.cast<double>();
    const Eigen::RowVector3d lo = v.colwise().minCoeff(), hi = v.colwise().maxCoeff();
    v = ((v.rowwise() - 0.5 * (lo + hi)) * (0.15 / (hi - lo).maxCoeff()));
    bunny_v = v;
    bunny_f = m.faces;
    bunny = std::make_unique<MeshDistance>(bunny_v, bunny_f);
    std::mt19937 rng(1);
    std::uniform_int_distribution<Eigen::Index> pick(0, bunny_v.rows() - 1);
    object_points.resize(600, 3);
    for (Eigen::Index i = 0; i < 600; ++i) object_points.row(i) = bunny_v.row(pick(rng));
    // Palm down (rotate the palmar direction onto -y), lowest vertex 8 mm below the top.
    const Eigen::Vector3d n = palmar_direction(model);
    const Eigen::AngleAxisd aa(Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d(0, -1, 0)));
    const Eigen::Vector3d r = aa.angle() * aa.axis();
    params.global_rot = {static_cast<float>(r.x()), static_cast<float>(r.y()),
                         static_cast<float>(r.z())};
    for (int i = 0; i < 15; ++i) params.hand_pose[static_cast<std::size_t>(3 * i + 2)] = 0.15f;
    const HandPose p = pose_hand(model, params);
    Eigen::Index top;
    bunny_v.col(1).maxCoeff(&top);
    Eigen::Index low;
    p.vertices.col(1).minCoeff(&low);
    const Eigen::Vector3d shift = bunny_v.row(top).transpose() -
                                  p.vertices.row(low).transpose().cast<double>() +
                                  Eigen::Vector3d(0, -0.008, 0);
    for (int c = 0; c < 3; ++c)
      params.transl[static_cast<std::size_t>(c)] = static_cast<float>(shift[c]);
  }
  PointsXd hand() const { return pose_hand(model, params).vertices.cast<double>(); }
};
const LossScene& scene() {
  static const LossScene s;
  return s;
}

// Distance to the nearest of all faces, by a pass over every face (the reference).
double brute_distance(const PointsXd& v, const FacesXi& f, const Eigen::Vector3d& p) {
  double best = 1e9;
  for (Eigen::Index i = 0; i < f.rows(); ++i)
    best = std::min(
        best, (closest_point_on_triangle(p, v.row(f(i, 0)).transpose(), v.row(f(i, 1)).transpose(),
                                         v.row(f(i, 2)).transpose()) -
               p)
                  .norm());
  return best;
}

// Central differences of f over the coordinates of rows `rows` of X; returns the worst
// absolute difference against `grad`, and the largest gradient magnitude seen (so a test
// can check the gradient was not trivially zero).
template <class F>
std::pair<double, double> check_gradient(F f, PointsXd X, const PointsXd& grad,
                                         const std::vector<Eigen::Index>& rows, double step) {
  double worst = 0, largest = 0;
  for (Eigen::Index r : rows)
    for (int c = 0; c < 3; ++c) {
      const double x0 = X(r, c);
      X(r, c) = x0 + step;
      const double up = f(X);
      X(r, c) = x0 - step;
      const double down = f(X);
      X(r, c) = x0;
      const double fd = (up - down) / (2 * step);
      worst = std::max(worst, std::abs(fd - grad(r, c)));
      largest = std::max(largest, std::abs(grad(r, c)));
    }
  return {worst, largest};
}

std::vector<Eigen::Index> nonzero_rows(const PointsXd& g, std::size_t at_most) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index r = 0; r < g.rows() && rows.size() < at_most; ++r)
    if (g.row(r).norm() > 0) rows.push_back(r);
  return rows;
}

TEST(MeshDistance, MovedToAPosedHandEqualsOneBuiltForThatPose) {
  // The sealed hand at rest, moved to the scene's pose, against a MeshDistance built from the
  // posed positions and a pass over every face: the same closest points and signs, around and
  // inside the hand.
  const LossScene& s = scene();
  const PointsXd posed = sealed_positions(s.physics.seal, s.hand());
  ASSERT_TRUE(s.physics.sealed_surface);
  const MeshDistance moved = s.physics.sealed_surface->moved_to(posed);
  const MeshDistance fresh(posed, s.physics.seal.faces);
  const Eigen::RowVector3d lo = posed.colwise().minCoeff(), hi = posed.colwise().maxCoeff();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0;
  for (int i = 0; i < 300; ++i) {
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c) p[c] = lo[c] - 0.01 + u(rng) * (hi[c] - lo[c] + 0.02);
    if (i % 3 == 0) p = posed.row(i % posed.rows()).transpose() + 1e-3 * Eigen::Vector3d::Random();
    const ClosestPoint a = moved.closest(p), b = fresh.closest(p);
    ASSERT_NEAR(a.distance, brute_distance(posed, s.physics.seal.faces, p), 1e-12) << i;
    EXPECT_EQ(a.distance, b.distance) << i;
    EXPECT_EQ(a.signed_distance, b.signed_distance) << i;
    inside += a.signed_distance < 0;
  }
  EXPECT_GT(inside, 20);
  EXPECT_THROW(s.physics.sealed_surface->moved_to(posed.topRows(10)), std::invalid_argument);
}

TEST(MeshDistance, MatchesBruteForceAndRayParityOnTheBunny) {
  const LossScene& s = scene();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.09, 0.09);
  int inside = 0;
  for (int i = 0; i < 150; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const double best = brute_distance(s.bunny_v, s.bunny_f, p);
    const ClosestPoint cp = s.bunny->closest(p);
    ASSERT_NEAR(cp.distance, best, 1e-12) << i;
    // Ray parity along an irrational direction (Moller-Trumbore over all faces).
    const Eigen::Vector3d dir = Eigen::Vector3d(1, 0.3183, 0.2718).normalized();
    int crossings = 0;
    for (Eigen::Index f = 0; f < s.bunny_f.rows(); ++f) {
      const Eigen::Vector3d a = s.bunny_v.row(s.bunny_f(f, 0)), b = s.bunny_v.row(s.bunny_f(f, 1)),
                            c = s.bunny_v.row(s.bunny_f(f, 2));
      const Eigen::Vector3d e1 = b - a, e2 = c - a, q = dir.cross(e2);
      const double det = e1.dot(q);
      if (std::abs(det) < 1e-15) continue;
      const Eigen::Vector3d t = p - a;
      const double bu = t.dot(q) / det, bv = dir.dot(t.cross(e1)) / det,
                   d = e2.dot(t.cross(e1)) / det;
      if (bu >= 0 && bv >= 0 && bu + bv <= 1 && d > 0) ++crossings;
    }
    const bool is_inside = crossings % 2 == 1;
    inside += is_inside;
    EXPECT_EQ(cp.signed_distance < 0, is_inside) << i << " d=" << cp.distance;
  }
  EXPECT_GT(inside, 10);
}

TEST(PhysicalLosses, PenetrationOfTwoCubesIsClosedForm) {
  // Object: 0.1 m cube at the origin. "Hand": 0.02 m cube centred on the object's top face, so
  // its 4 lower corners are 1 cm deep; one object point 5 mm above the top face is 5 mm inside
  // the hand cube (nearest face: its bottom).
  PointsXd O, H;
  FacesXi FO, FH;
  cube(0.1, {0, 0, 0}, O, FO);
  cube(0.02, {0, 0, 0.05}, H, FH);
  const MeshDistance object(O, FO);
  HandPhysics hand;
  hand.seal = seal_topology(H.cast<float>(), FH);
  PointsXd points(1, 3);
  points << 0.002, -0.001, 0.055;
  const LossTerm t = penetration_loss(H, hand, object, points);
  EXPECT_NEAR(t.value, 4 * 0.01 * 0.01 / 8 + 0.005 * 0.005, 1e-15);
  // The lower corners are pushed up (descent direction -grad is +z).
  for (int i = 0; i < 4; ++i) EXPECT_LT(t.grad_vertices(i, 2), 0) << i;
}

TEST(PhysicalLosses, PenetrationGradientMatchesFiniteDifferences) {
  const LossScene& s = scene();
  const PointsXd V = s.hand();
  const LossTerm t = penetration_loss(V, s.physics, *s.bunny, s.object_points);
  ASSERT_GT(t.value, 0);
  auto f = [&](const PointsXd& X) {
    return penetration_loss(X, s.physics, *s.bunny, s.object_points).value;
  };
  const auto rows = nonzero_rows(t.grad_vertices, 12);
  ASSERT_GE(rows.size(), 10u);
  const auto [worst, largest] = check_gradient(f, V, t.grad_vertices, rows, 1e-7);
  EXPECT_LT(worst, 1e-4 * largest + 1e-9);
}

TEST(PhysicalLosses, ContactAndCycleGradientsMatchFiniteDifferences) {
  const LossScene& s = scene();
  const PointsXd V = s.hand();
  std::vector<std::uint8_t> hc(static_cast<std::size_t>(V.rows()), 0),
      oc(static_cast<std::size_t>(s.object_points.rows()), 0);
  for (std::size_t i = 0; i < hc.size(); i += 23) hc[i] = 1;
  for (std::size_t i = 0; i < oc.size(); i += 17) oc[i] = 1;
  const LossTerm con = contact_loss(V, hc, *s.bunny, s.object_points, oc);
  ASSERT_GT(con.value, 0);
  auto fc = [&](const PointsXd& X) {
    return contact_loss(X, hc, *s.bunny, s.object_points, oc).value;
  };
  auto [worst, largest] =
      check_gradient(fc, V, con.grad_vertices, nonzero_rows(con.grad_vertices, 25), 1e-7);
  EXPECT_GT(largest, 0);
  EXPECT_LT(worst, 1e-4 * largest + 1e-9);

  const double tau = 4e-6;
  const LossTerm cyc = cycle_loss(V, hc, s.object_points, oc, tau);
  ASSERT_GT(cyc.value, 0);
  // A prebuilt index over the object points gives the same loss, bit for bit; one over other
  // points is refused.
  const PointIndex index(s.object_points);
  const LossTerm indexed = cycle_loss(V, hc, s.object_points, oc, tau, &index);
  EXPECT_EQ(indexed.value, cyc.value);
  EXPECT_TRUE((indexed.grad_vertices.array() == cyc.grad_vertices.array()).all());
  const PointIndex other(s.object_points.topRows(10));
  EXPECT_THROW(cycle_loss(V, hc, s.object_points, oc, tau, &other), std::invalid_argument);
  auto fy = [&](const PointsXd& X) { return cycle_loss(X, hc, s.object_points, oc, tau).value; };
  std::tie(worst, largest) =
      check_gradient(fy, V, cyc.grad_vertices, nonzero_rows(cyc.grad_vertices, 30), 1e-8);
  EXPECT_GT(largest, 0);
  EXPECT_LT(worst, 1e-3 * largest + 1e-8);
}

// L_cyc against a plain dense softmin over every point (no cut-off, no k-d tree), for the
// temperature the refiner uses (1 mm^2), a wider one, and one where every point has weight.
TEST(PhysicalLosses, CycleLossMatchesADenseSoftmin) {
  const LossScene& s = scene();
  const PointsXd& O = s.object_points;
  auto soft = [](const Eigen::Vector3d& y, const PointsXd& P, double tau) {
    Eigen::VectorXd d = (P.rowwise() - y.transpose()).rowwise().squaredNorm();
    const Eigen::VectorXd w = (-(d.array() - d.minCoeff()) / tau).exp().matrix();
    return Eigen::Vector3d((P.transpose() * w) / w.sum());
  };
  for (const double shift_m : {0.0, 0.004}) {
    PointsXd V = s.hand();
    V.col(2).array() += shift_m;
    std::vector<std::uint8_t> hc(static_cast<std::size_t>(V.rows()), 0),
        oc(static_cast<std::size_t>(O.rows()), 0);
    for (std::size_t i = 0; i < hc.size(); i += 7) hc[i] = 1;
    for (std::size_t i = 0; i < oc.size(); i += 5) oc[i] = 1;
    for (const double tau : {1e-6, 1e-5, 1.0}) {
      double ref_h = 0, ref_o = 0;
      int nh = 0, no = 0;
      for (Eigen::Index a = 0; a < V.rows(); ++a)
        if (hc[static_cast<std::size_t>(a)]) {
          const Eigen::Vector3d h = V.row(a).transpose();
          ref_h += (soft(soft(h, O, tau), V, tau) - h).cwiseAbs().sum(), ++nh;
        }
      for (Eigen::Index b = 0; b < O.rows(); ++b)
        if (oc[static_cast<std::size_t>(b)]) {
          const Eigen::Vector3d o = O.row(b).transpose();
          ref_o += (soft(soft(o, V, tau), O, tau) - o).cwiseAbs().sum(), ++no;
        }
      const double ref = ref_h / nh + ref_o / no;
      ASSERT_GT(ref, 0);
      EXPECT_NEAR(cycle_loss(V, hc, O, oc, tau).value, ref, 1e-12 * ref)
          << "tau " << tau << " m^2, hand shifted " << shift_m << " m";
    }
  }
}

TEST(PhysicalLosses, CycleLossIsZeroForMatchingPointSets) {
  // The hand's contact vertices are themselves object points: every cycle returns home.
  PointsXd V(3, 3), O(3, 3);
  V << 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0;
  O = V;
  const std::vector<std::uint8_t> all(3, 1);
  EXPECT_NEAR(cycle_loss(V, all, O, all, 1e-7).value, 0.0, 1e-12);
  // Shift the object by 1 mm along x: hand -> object -> hand still returns home, object ->
  // hand -> object too; so a rigid offset is invisible to L_cyc (the contact term handles it).
  O.col(0).array() += 0.001;
  EXPECT_NEAR(cycle_loss(V, all, O, all, 1e-7).value, 0.0, 1e-9);
}

TEST(PhysicalLosses, AnatomyLimitsAreClosedFormWithFiniteDifferenceGradient) {
  const LossScene& s = scene();
  const AnatomyLimits& a = s.physics.anatomy;
  std::array<double, 45> pose{};
  EXPECT_EQ(anatomy_loss(a, pose).value, 0.0);
  // Index PIP (joint 2): bending 60 degrees towards the palm is allowed; hyperextending
  // 20 degrees costs (20 deg)^2; a 10 degree twist costs (10 deg)^2.
  const Eigen::Matrix3d& F = a.frame[2];
  auto set = [&](const Eigen::Vector3d& aa) {
    for (int c = 0; c < 3; ++c) pose[static_cast<std::size_t>(3 + c)] = aa[c];
  };
  const double deg = M_PI / 180;
  set(60 * deg * F.col(2));
  EXPECT_NEAR(anatomy_loss(a, pose).value, 0.0, 1e-15);
  set(-20 * deg * F.col(2));
  EXPECT_NEAR(anatomy_loss(a, pose).value, std::pow(20 * deg, 2), 1e-12);
  set(10 * deg * F.col(0));
  EXPECT_NEAR(anatomy_loss(a, pose).value, std::pow(10 * deg, 2), 1e-12);
  // Positive bend moves the fingertip towards the palm.
  ManoParams bent;
  for (int c = 0; c < 3; ++c)
    bent.hand_pose[static_cast<std::size_t>(3 + c)] = static_cast<float>(60 * deg * F(c, 2));
  const HandPose rest = pose_hand(s.model, ManoParams{}), p = pose_hand(s.model, bent);
  const Eigen::Vector3d palmar = palmar_direction(s.model);
  EXPECT_GT((p.joints.row(8) - rest.joints.row(8)).cast<double>().dot(palmar.transpose()), 0.005);
  // Gradient by finite differences at a random pose.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (auto& x : pose) x = u(rng);
  const LossTerm t = anatomy_loss(a, pose);
  for (int i = 0; i < 45; ++i) {
    auto q = pose;
    q[static_cast<std::size_t>(i)] += 1e-6;
    const double up = anatomy_loss(a, q).value;
    q[static_cast<std::size_t>(i)] -= 2e-6;
    const double down = anatomy_loss(a, q).value;
    EXPECT_NEAR((up - down) / 2e-6, t.grad_pose[i], 1e-6) << i;
  }
}

TEST(PhysicalLosses, SelfPenetrationIsZeroAtRestAndCatchesCrossedFingers) {
  const LossScene& s = scene();
  const HandPose rest = pose_hand(s.model, ManoParams{});
  EXPECT_EQ(self_penetration_loss(s.physics.self, rest.vertices.cast<double>(),
                                  rest.joints.cast<double>())
                .value,
            0.0);
  // Swing the index finger across the middle finger (spread about its palmar axis).
  ManoParams crossed;
  const Eigen::Matrix3d& F = s.physics.anatomy.frame[1];
  for (const double sign : {1.0, -1.0}) {
    for (int c = 0; c < 3; ++c)
      crossed.hand_pose[static_cast<std::size_t>(c)] = static_cast<float>(sign * 0.5 * F(c, 1));
    const HandPose p = pose_hand(s.model, crossed);
    const PointsXd V = p.vertices.cast<double>();
    const Keypoints21d K = p.joints.cast<double>();
    const LossTerm t = self_penetration_loss(s.physics.self, V, K);
    if (t.value == 0) continue;  // swung away from the middle finger
    auto fv = [&](const PointsXd& X) { return self_penetration_loss(s.physics.self, X, K).value; };
    auto [worst, largest] =
        check_gradient(fv, V, t.grad_vertices, nonzero_rows(t.grad_vertices, 25), 1e-8);
    EXPECT_LT(worst, 1e-4 * largest + 1e-10);
    PointsXd Kd = K;
    auto fk = [&](const PointsXd& X) {
      return self_penetration_loss(s.physics.self, V, Keypoints21d(X)).value;
    };
    const PointsXd gk = t.grad_keypoints;
    std::tie(worst, largest) = check_gradient(fk, Kd, gk, nonzero_rows(gk, 21), 1e-8);
    EXPECT_GT(largest, 0);
    EXPECT_LT(worst, 1e-4 * largest + 1e-10);
    SUCCEED();
    return;
  }
  FAIL() << "neither direction of the index spread reached the middle finger";
}

TEST(PhysicalLosses, RefinementGradientMatchesFiniteDifferencesAndDescentSeparates) {
  const LossScene& s = scene();
  HoiScene hoi;
  hoi.object_surface = s.bunny.get();
  hoi.object_points = s.object_points;
  hoi.object_contact.assign(static_cast<std::size_t>(s.object_points.rows()), 0);
  hoi.hand_contact.assign(static_cast<std::size_t>(s.model.num_vertices()), 0);
  for (std::size_t i = 0; i < hoi.hand_contact.size(); i += 31) hoi.hand_contact[i] = 1;
  for (std::size_t i = 0; i < hoi.object_contact.size(); i += 29) hoi.object_contact[i] = 1;
  PhysicsWeights w;
  w.cycle_tau_m2 = 4e-6;
  HandParameterVector x = pack_hand_parameters(s.params);
  const RefinementLoss r = refinement_loss(s.model, s.physics, x, hoi, w);
  EXPECT_GT(r.penetration, 0);
  EXPECT_GT(r.contact, 0);
  EXPECT_NEAR(r.total,
              100 * r.penetration + 100 * r.contact + 10 * r.cycle + 1e4 * r.self + 0.1 * r.anatomy,
              1e-12);
  // Translation and global rotation: finite differences of the total.
  for (int i = 55; i < 61; ++i) {
    HandParameterVector a = x, b = x;
    a[i] += 1e-7;
    b[i] -= 1e-7;
    const double fd = (refinement_loss(s.model, s.physics, a, hoi, w, false).total -
                       refinement_loss(s.model, s.physics, b, hoi, w, false).total) /
                      2e-7;
    EXPECT_NEAR(fd, r.gradient[i], 2e-3 * std::abs(r.gradient[i]) + 1e-6) << i;
  }
  // Gradient steps on the translation alone lower the penetration.
  PhysicsWeights pen_only;
  pen_only.contact = pen_only.cycle = pen_only.self = pen_only.anatomy = 0;
  double before = refinement_loss(s.model, s.physics, x, hoi, pen_only, false).penetration;
  for (int step = 0; step < 20; ++step) {
    const RefinementLoss g = refinement_loss(s.model, s.physics, x, hoi, pen_only);
    x.tail<3>() -=
        1e-4 * g.gradient.tail<3>() / std::max(g.gradient.tail<3>().norm(), 1e-12);  // 0.1 mm steps
  }
  const double after = refinement_loss(s.model, s.physics, x, hoi, pen_only, false).penetration;
  EXPECT_LT(after, 0.6 * before);
}

}  // namespace
}  // namespace freehoi
