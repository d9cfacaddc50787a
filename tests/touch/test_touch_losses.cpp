// TOUCH's losses and noise schedule against closed forms, and the hand model's autograd
// function against finite differences of the C++ forward it wraps.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "systems/hand/hand_jacobian.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/touch/hand_autograd.hpp"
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

}  // namespace
}  // namespace freehoi::touch
