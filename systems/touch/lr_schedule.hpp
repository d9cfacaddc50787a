// The learning rate of each training step (`freehoi train`): a linear warm-up, then constant or
// a cosine decay, per stage. Torch-free.
//
// A stage of n steps (k = 0 .. n-1 its steps, 0-based), base rate lr (Adam's, 1/step), warm-up
// W = round(warmup · n) steps, final fraction f:
//   k < W             lr_k = lr · (k + 1) / W
//   k >= W, "none"    lr_k = lr
//   k >= W, "cosine"  lr_k = lr · (f + (1 - f) · (1 + cos(π · (k - W) / (n - W))) / 2)
// so the cosine starts at lr right after the warm-up and would reach f · lr one step after the
// last (Loshchilov & Hutter 2017, SGDR, without restarts; the warm-up as Goyal et al. 2017).
// The paper trains at a constant 1e-4; warm-up 0 and decay "none" is that.
#pragma once

#include <cstdint>
#include <string>

namespace freehoi {

struct LrSchedule {
  double warmup = 0;           // share of a stage's steps spent warming up, in [0, 1)
  std::string decay = "none";  // "none" or "cosine"
  double final = 0.1;          // cosine: the rate at the stage's end, as a share of lr
};

// Throws std::invalid_argument for a warm-up outside [0, 1), a final share outside [0, 1] or
// another decay.
void check_lr_schedule(const LrSchedule& schedule);

// lr_k above, for step k (0 <= k < n) of a stage of n steps.
double learning_rate_at(const LrSchedule& schedule, double lr, std::int64_t k, std::int64_t n);

}  // namespace freehoi
