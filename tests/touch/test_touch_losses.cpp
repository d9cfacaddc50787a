// TOUCH's losses and noise schedule against closed forms, and the hand model's autograd
// function against finite differences of the C++ forward it wraps.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "product_util.hpp"
#include "systems/hand/hand_jacobian.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/solid_grid.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/touch/hand_autograd.hpp"
#include "systems/touch/physics_autograd.hpp"
#include "systems/touch/touch_losses.hpp"

namespace freehoi::touch {
namespace {

TEST(TouchLosses, ClosedForms) {
  // Focal: logit 0 (p = 1/2) on a positive: 0.25 * (1/2)^2 * ln 2; on a negative: 0.75 * ...
  auto l0 = torch::zeros({1, 2});
  auto y = torch::tensor({1.f, 0.f}).reshape({1, 2});
  EXPECT_NEAR(focal_loss(l0, y).item<double>(), (0.25 + 0.75) / 2 * 0.25 * std::log(2.0), 1e-6);
  // A confident right answer costs almost nothing, a confident wrong one a lot.
  auto good = torch::tensor({8.f, -8.f}).reshape({1, 2});
  EXPECT_LT(focal_loss(good, y).item<double>(), 1e-6);
  EXPECT_GT(focal_loss(-good, y).item<double>(), 1.0);
  // Dice: p = 1/2 everywhere on y = (1, 0): 1 - (2 * 0.5 + 1) / (1 + 1 + 1) = 1/3.
  EXPECT_NEAR(dice_loss(l0, y).item<double>(), 1.0 / 3, 1e-6);
  // KL of N(mu, e^logvar) from N(0, I): mu = 1, logvar = 0 over 4 dims: 4 * 1/2.
  EXPECT_NEAR(kl_loss(torch::ones({2, 4}), torch::zeros({2, 4})).item<double>(), 2.0, 1e-6);
  // logvar = ln 2, mu = 0: -1/2 (1 + ln 2 - 2) per dim.
  EXPECT_NEAR(kl_loss(torch::zeros({1, 1}), torch::full({1, 1}, std::log(2.0))).item<double>(),
              -0.5 * (1 + std::log(2.0) - 2), 1e-6);
}

TEST(TouchLosses, CosineSchedule) {
  NoiseSchedule s(100);
  auto a = s.alpha_bar;
  ASSERT_EQ(a.size(0), 100);
  // abar_t = f(t + 1) / f(0), f(t) = cos^2(((t / T) + s) / (1 + s) pi / 2).
  const auto f = [](double t) {
    const double c = std::cos((t / 100 + 0.008) / 1.008 * M_PI / 2);
    return c * c;
  };
  for (int t : {0, 10, 50, 90}) EXPECT_NEAR(a[t].item<double>(), f(t + 1) / f(0), 1e-5) << t;
  EXPECT_LT(a[99].item<double>(), 1e-3);
  for (int t = 1; t < 100; ++t) EXPECT_LT(a[t].item<double>(), a[t - 1].item<double>());
  auto x0 = torch::ones({2, 3}), noise = torch::full({2, 3}, 2.0);
  auto xt = s.add_noise(x0, torch::tensor({0, 50}, torch::kInt64), noise);
  const double a50 = a[50].item<double>();
  EXPECT_NEAR(xt[1][0].item<double>(), std::sqrt(a50) + 2 * std::sqrt(1 - a50), 1e-5);
}

TEST(HandAutograd, MatchesTheForwardAndFiniteDifferences) {
  auto hand = labelled_hand("builtin-right");
  const HandModel& m = hand->model;
  torch::manual_seed(1);
  auto params = (torch::rand({2, 61}, torch::kFloat64) - 0.5) * 0.6;
  params.requires_grad_(true);
  auto out = hand_forward(m, params, /*with_vertices=*/true);
  const auto v = m.num_vertices();
  ASSERT_EQ(out.sizes(), (std::vector<std::int64_t>{2, v + 21, 3}));
  // Values: the C++ forward.
  for (int b = 0; b < 2; ++b) {
    auto p = params[b].detach().contiguous();
    const double* x = p.data_ptr<double>();
    std::vector<double> verts(3 * v), keys(63);
    pose_hand_d(m, x, x + 10, x + 55, x + 58, verts.data(), keys.data());
    EXPECT_NEAR(out[b][5][1].item<double>(), verts[3 * 5 + 1], 1e-12);
    EXPECT_NEAR(out[b][v + 20][2].item<double>(), keys[62], 1e-12);
  }
  // Gradient of a random linear functional of the keypoints, against central differences.
  // Keypoints alone (no skinning) are the same as the full forward's.
  auto keys = hand_forward(m, params);
  EXPECT_LT((keys - out.slice(1, v, v + 21)).abs().max().item<double>(), 1e-12);
  auto w = torch::randn({2, 21, 3}, torch::kFloat64);
  (keys * w).sum().backward();
  auto grad = params.grad().clone();
  const double eps = 1e-6;
  double worst = 0, largest = 0;
  for (int b = 0; b < 2; ++b)
    for (int k = 0; k < 61; ++k) {
      auto p = params.detach().clone();
      p[b][k] += eps;
      const double up = (hand_forward(m, p) * w).sum().item<double>();
      p[b][k] -= 2 * eps;
      const double down = (hand_forward(m, p) * w).sum().item<double>();
      const double fd = (up - down) / (2 * eps);
      worst = std::max(worst, std::abs(fd - grad[b][k].item<double>()));
      largest = std::max(largest, std::abs(fd));
    }
  EXPECT_LT(worst, 1e-6 * std::max(1.0, largest)) << "largest derivative " << largest;
  EXPECT_GT(largest, 1e-3);  // the functional does depend on the parameters
  // float32 inputs give float32 outputs and gradients.
  auto pf = params.detach().to(torch::kFloat32).requires_grad_(true);
  auto kf = hand_forward(m, pf);
  EXPECT_EQ(kf.scalar_type(), torch::kFloat32);
  kf.sum().backward();
  EXPECT_EQ(pf.grad().scalar_type(), torch::kFloat32);
  EXPECT_THROW(hand_forward(m, torch::zeros({2, 60})), std::invalid_argument);
}

// L_refiner as an autograd function: its values are refinement_loss's, its backward is the
// output gradient times refinement_loss's parameter gradient, and that matches central
// differences of the wrapped function itself. The scene: a 4 cm ball the rest hand sinks into.
TEST(PhysicsAutograd, MatchesTheRefinementLossAndFiniteDifferences) {
  auto hand = labelled_hand("builtin-right");
  const HandModel& m = hand->model;
  const HandPhysics physics = make_hand_physics(m);
  const ObjectMesh ball = test::sphere_mesh(0.04, 3);
  const MeshDistance surface(ball.vertices.cast<double>(), ball.faces);
  const InsideTest inside(ball.vertices, ball.faces);
  HoiScene scene;
  scene.object_surface = &surface;
  scene.object_inside = &inside;
  scene.object_points = ball.vertices.cast<double>();
  scene.object_contact.assign(static_cast<std::size_t>(ball.vertices.rows()), 0);
  scene.hand_contact.assign(static_cast<std::size_t>(m.num_vertices()), 0);
  for (std::size_t i = 0; i < scene.hand_contact.size(); i += 31) scene.hand_contact[i] = 1;
  for (std::size_t i = 0; i < scene.object_contact.size(); i += 29) scene.object_contact[i] = 1;
  PhysicsWeights w;
  w.cycle_tau_m2 = 4e-6;

  // Two hands: the rest hand moved so its vertex centroid is 3.5 cm from the ball's centre
  // (its palm inside), and the same with the fingers bent a little.
  const Eigen::Vector3d centroid = m.v_template.colwise().mean().transpose();
  auto params = torch::zeros({2, 61}, torch::kFloat64);
  for (int k = 0; k < 3; ++k)
    params.index_put_({torch::indexing::Slice(), 58 + k}, -centroid[k] + (k == 1 ? 0.035 : 0.0));
  torch::manual_seed(3);
  params[1].slice(0, 10, 55) += 0.2 * torch::rand({45}, torch::kFloat64);
  params.requires_grad_(true);
  const std::vector<const HoiScene*> scenes{&scene, &scene};
  torch::Tensor terms;
  auto loss = physics_loss(m, physics, params, scenes, w, &terms);
  ASSERT_EQ(loss.sizes(), (std::vector<std::int64_t>{2}));
  ASSERT_EQ(terms.sizes(), (std::vector<std::int64_t>{2, 5}));
  std::vector<RefinementLoss> ref;
  for (int b = 0; b < 2; ++b) {
    auto p = params[b].detach().contiguous();
    const HandParameterVector x = Eigen::Map<const HandParameterVector>(p.data_ptr<double>());
    ref.push_back(refinement_loss(m, physics, x, scene, w));
    EXPECT_NEAR(loss[b].item<double>(), ref[b].total, 1e-12 * std::abs(ref[b].total));
    EXPECT_NEAR(terms[b][0].item<double>(), ref[b].penetration, 1e-15);
    EXPECT_NEAR(terms[b][1].item<double>(), ref[b].contact, 1e-15);
  }
  EXPECT_GT(ref[0].penetration, 0) << "the scene must penetrate";
  EXPECT_GT(ref[0].contact, 0);
  (loss * torch::tensor({0.7, -1.3}, torch::kFloat64)).sum().backward();
  auto grad = params.grad();
  double worst = 0;
  for (int b = 0; b < 2; ++b)
    for (int k = 0; k < 61; ++k)
      worst = std::max(
          worst, std::abs(grad[b][k].item<double>() - (b == 0 ? 0.7 : -1.3) * ref[b].gradient[k]));
  EXPECT_LT(worst, 1e-12 * std::max(1.0, ref[0].gradient.cwiseAbs().maxCoeff()));

  // Central differences of the wrapped function along the global placement and one finger.
  torch::NoGradGuard no_grad;
  for (int k : {12, 55, 56, 57, 58, 59, 60}) {
    auto a = params.detach().clone(), b = params.detach().clone();
    a[0][k] += 1e-7;
    b[0][k] -= 1e-7;
    const double fd = (physics_loss(m, physics, a, scenes, w)[0].item<double>() -
                       physics_loss(m, physics, b, scenes, w)[0].item<double>()) /
                      2e-7;
    EXPECT_NEAR(fd, ref[0].gradient[k], 2e-3 * std::abs(ref[0].gradient[k]) + 1e-6) << k;
  }
  EXPECT_GT(ref[0].gradient.tail<3>().norm(), 1e-3);  // the placement does matter

  // float32 in, float32 out; mismatched sizes are errors.
  auto f = physics_loss(m, physics, params.detach().to(torch::kFloat32), scenes, w);
  EXPECT_EQ(f.scalar_type(), torch::kFloat32);
  EXPECT_THROW(physics_loss(m, physics, params.detach(), {&scene}, w), std::invalid_argument);
  EXPECT_THROW(physics_loss(m, physics, torch::zeros({2, 60}), scenes, w), std::invalid_argument);
  HoiScene empty;
  EXPECT_THROW(physics_loss(m, physics, params.detach(), {&scene, &empty}, w),
               std::invalid_argument);
}

}  // namespace
}  // namespace freehoi::touch
