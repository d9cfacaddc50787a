// Where TOUCH's training draws its random numbers: the noise, diffusion steps and condition
// drops of a step, the CVAEs' reparameterisation and every dropout mask.
// Includes torch/torch.h.
//
// libtorch's functions draw from one process-wide generator unless given one. A training step
// split into micro-batches (micro_batch.hpp) runs them on several threads; drawing from the
// shared generator, their numbers would depend on which thread got there first. Inside a
// DrawScope every draw made through the functions below on that thread comes from the scope's
// generator instead; outside one they use libtorch's default generator, as the libtorch
// functions they stand for do (the same numbers, in the same order).
#pragma once

#include <torch/torch.h>

namespace freehoi::touch {

// Routes this thread's draws to `generator` until destroyed (the previous scope's back then).
// The generator is shared with the caller (at::Generator is a reference), which keeps it.
class DrawScope {
 public:
  explicit DrawScope(at::Generator generator);
  ~DrawScope();
  DrawScope(const DrawScope&) = delete;
  DrawScope& operator=(const DrawScope&) = delete;

 private:
  c10::optional<at::Generator> previous_;
};

// The generator of this thread's scope; nullopt (libtorch's default) outside one.
c10::optional<at::Generator> draw_generator();

// torch::randn_like, torch::rand, torch::randint over the scope's generator.
torch::Tensor draw_normal_like(const torch::Tensor& like);
torch::Tensor draw_uniform(at::IntArrayRef sizes);
torch::Tensor draw_integers(std::int64_t low, std::int64_t high, at::IntArrayRef sizes);

// Dropout as libtorch 1.13 computes it on the CPU (x * Bernoulli(1 - p) / (1 - p)), the mask
// drawn from the scope's generator; `x` itself when not training or p == 0.
torch::Tensor draw_dropout(const torch::Tensor& x, double p, bool training);

}  // namespace freehoi::touch
