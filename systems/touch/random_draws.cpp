#include "systems/touch/random_draws.hpp"

namespace freehoi::touch {
namespace {
thread_local c10::optional<at::Generator> current;
}

DrawScope::DrawScope(at::Generator generator) : previous_(current) {
  current = std::move(generator);
}

DrawScope::~DrawScope() { current = previous_; }

c10::optional<at::Generator> draw_generator() { return current; }

torch::Tensor draw_normal_like(const torch::Tensor& like) {
  return torch::empty_like(like).normal_(0, 1, current);
}

torch::Tensor draw_uniform(at::IntArrayRef sizes) { return torch::rand(sizes, current); }

torch::Tensor draw_integers(std::int64_t low, std::int64_t high, at::IntArrayRef sizes) {
  return torch::randint(low, high, sizes, current, torch::kInt64);
}

torch::Tensor draw_dropout(const torch::Tensor& x, double p, bool training) {
  if (!training || p == 0) return x;
  if (p >= 1) return x * 0;
  auto mask = torch::empty_like(x).bernoulli_(1 - p, current);
  mask.div_(1 - p);
  return x * mask;
}

}  // namespace freehoi::touch
