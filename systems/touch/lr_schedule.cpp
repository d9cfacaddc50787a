#include "systems/touch/lr_schedule.hpp"

#include <cmath>
#include <stdexcept>

namespace freehoi {

void check_lr_schedule(const LrSchedule& s) {
  if (!(s.warmup >= 0 && s.warmup < 1))
    throw std::invalid_argument(
        "the learning-rate warm-up is a share of a stage's steps in "
        "[0, 1), not " +
        std::to_string(s.warmup));
  if (!(s.final >= 0 && s.final <= 1))
    throw std::invalid_argument("the learning rate's final share is in [0, 1], not " +
                                std::to_string(s.final));
  if (s.decay != "none" && s.decay != "cosine")
    throw std::invalid_argument("the learning-rate decay is none or cosine, not '" + s.decay + "'");
}

double learning_rate_at(const LrSchedule& s, double lr, std::int64_t k, std::int64_t n) {
  const auto warm = static_cast<std::int64_t>(std::llround(s.warmup * static_cast<double>(n)));
  if (k < warm) return lr * static_cast<double>(k + 1) / static_cast<double>(warm);
  if (s.decay != "cosine" || n <= warm) return lr;
  const double x = static_cast<double>(k - warm) / static_cast<double>(n - warm);
  return lr * (s.final + (1 - s.final) * 0.5 * (1 + std::cos(M_PI * x)));
}

}  // namespace freehoi
