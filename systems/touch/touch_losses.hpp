// TOUCH's training losses and noise schedule (paper §4 and appendix). Includes torch/torch.h.
//
//   L_focal = mean_i  -alpha_t (1 - p_t)^gamma log p_t,  p_t = p if y = 1 else 1 - p,
//             alpha_t = alpha if y = 1 else 1 - alpha        (alpha 0.25, gamma 2: Lin et al.)
//   L_dice  = mean_b  1 - (2 sum_i p y + 1) / (sum_i p + sum_i y + 1)   (smoothed by 1)
//   L_KL    = mean_b  -1/2 sum_k (1 + logvar - mu^2 - exp(logvar))
//   L_contact = L_focal + L_dice + beta L_KL
// Noise: x_t = sqrt(abar_t) x_0 + sqrt(1 - abar_t) eps, the cosine schedule of Nichol &
// Dhariwal (2021), abar_t = f(t + 1) / f(0), f(t) = cos^2(((t / T) + 0.008) / 1.008 pi / 2),
// per-step beta clipped at 0.999; steps t = 0 .. T - 1.
#pragma once

#include <torch/torch.h>

namespace freehoi::touch {

torch::Tensor focal_loss(const torch::Tensor& logits, const torch::Tensor& target,
                         double alpha = 0.25, double gamma = 2.0);
torch::Tensor dice_loss(const torch::Tensor& logits, const torch::Tensor& target);
torch::Tensor kl_loss(const torch::Tensor& mu, const torch::Tensor& logvar);

struct NoiseSchedule {
  explicit NoiseSchedule(int steps);
  int steps;
  torch::Tensor alpha_bar;  // (T,) float32
  // x_0, noise: (B, ...); step: (B,) int64 in [0, T).
  torch::Tensor add_noise(const torch::Tensor& x0, const torch::Tensor& step,
                          const torch::Tensor& noise) const;
};

}  // namespace freehoi::touch
