// An exponential moving average of a stage's trained parameters (`freehoi train`), the weights
// a stage keeps at its end. Includes torch/torch.h.
//
// After the stage's u-th optimiser step (u = 1, 2, ...), with θ_u the parameters it made:
//   θ̄_1 = θ_1,   θ̄_u = d_u θ̄_(u-1) + (1 - d_u) θ_u,   d_u = min(decay, (1 + u) / (10 + u))
// The ramp (1 + u) / (10 + u) is TensorFlow's ExponentialMovingAverage with num_updates: early
// in a short stage the average follows the weights instead of holding the first, untrained
// ones. A diffusion model sampled from the average of its last weights rather than the last
// weights themselves is the field's practice (Ho et al. 2020, decay 0.9999; Karras et al. 2024).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace freehoi::touch {

class WeightAverage {
 public:
  // The average of `params` (not owned: the stage's parameters, alive while this is), decay in
  // (0, 1).
  WeightAverage(std::vector<torch::Tensor> params, double decay);

  // After an optimiser step: fold the parameters' values in (u = updates() + 1 above).
  void update();
  std::int64_t updates() const { return updates_; }
  // d_u above for update u.
  static double decay_at(double decay, std::int64_t u);

  // Writes the average into the parameters (the stage's end).
  void copy_to_params() const;

  // The average and its count, for a checkpoint (torch::save of a tensor list: the count as
  // a one-element int64 tensor, then the averages in parameter order).
  void save(const std::string& file) const;
  // Throws std::runtime_error naming `file` when it holds another shape of average.
  void load(const std::string& file);

 private:
  std::vector<torch::Tensor> params_, average_;
  double decay_;
  std::int64_t updates_ = 0;
};

}  // namespace freehoi::touch
