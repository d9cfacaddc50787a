#include "systems/touch/touch_losses.hpp"

#include <cmath>
#include <vector>

namespace freehoi::touch {

torch::Tensor focal_loss(const torch::Tensor& logits, const torch::Tensor& target, double alpha,
                         double gamma) {
  auto p = torch::sigmoid(logits);
  auto ce = torch::binary_cross_entropy_with_logits(logits, target, {}, {}, at::Reduction::None);
  auto p_t = p * target + (1 - p) * (1 - target);
  auto alpha_t = alpha * target + (1 - alpha) * (1 - target);
  return (alpha_t * torch::pow(1 - p_t, gamma) * ce).mean();
}

torch::Tensor dice_loss(const torch::Tensor& logits, const torch::Tensor& target) {
  auto p = torch::sigmoid(logits).flatten(1);
  auto y = target.flatten(1);
  auto dice = (2 * (p * y).sum(1) + 1) / (p.sum(1) + y.sum(1) + 1);
  return (1 - dice).mean();
}

torch::Tensor kl_loss(const torch::Tensor& mu, const torch::Tensor& logvar) {
  return (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp()).sum(1)).mean();
}

NoiseSchedule::NoiseSchedule(int t) : steps(t) {
  const auto f = [t](double s) {
    const double c = std::cos((s / t + 0.008) / 1.008 * M_PI / 2);
    return c * c;
  };
  std::vector<float> abar(static_cast<std::size_t>(t));
  double prod = 1;
  for (int i = 0; i < t; ++i) {
    const double beta = std::min(1 - f(i + 1) / f(i), 0.999);
    prod *= 1 - beta;
    abar[static_cast<std::size_t>(i)] = static_cast<float>(prod);
  }
  alpha_bar = torch::tensor(abar);
}

torch::Tensor NoiseSchedule::add_noise(const torch::Tensor& x0, const torch::Tensor& step,
                                       const torch::Tensor& noise) const {
  std::vector<std::int64_t> shape(static_cast<std::size_t>(x0.dim()), 1);
  shape[0] = x0.size(0);
  auto a = alpha_bar.index_select(0, step).reshape(shape);
  return a.sqrt() * x0 + (1 - a).sqrt() * noise;
}

}  // namespace freehoi::touch
