// The learning rate of each training step (systems/touch/lr_schedule.hpp) against PyTorch's own
// schedulers (LinearLR, CosineAnnealingLR, SequentialLR; tests/python/lr_schedule_reference.py).
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "systems/touch/lr_schedule.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

struct Case {
  int steps;
  double warmup, final;  // final < 0: decay "none"
};

// One line of rates per case, from one Python run.
std::vector<std::vector<double>> reference(double lr, const std::vector<Case>& cases) {
  std::ostringstream args;
  args.precision(17);
  args << lr;
  for (const Case& c : cases) args << " " << c.steps << " " << c.warmup << " " << c.final;
  std::string out;
  EXPECT_EQ(test::run_python("lr_schedule_reference.py", args.str(), &out), 0) << out;
  std::istringstream in(out);
  std::vector<std::vector<double>> all;
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    all.emplace_back();
    for (double r; row >> r;) all.back().push_back(r);
  }
  return all;
}

TEST(LrSchedule, WarmUpAndCosineAreTorchsSchedulers) {
  const std::vector<Case> cases{
      {40, 0.1, 0.1}, {40, 0, 0.05}, {25, 0.2, 0}, {30, 0.1, -1}, {7, 0.5, 0.1}};
  const auto want = reference(2e-3, cases);
  ASSERT_EQ(want.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const LrSchedule s{c.warmup, c.final < 0 ? "none" : "cosine", c.final < 0 ? 0.1 : c.final};
    ASSERT_EQ(want[i].size(), static_cast<std::size_t>(c.steps));
    for (int k = 0; k < c.steps; ++k)
      EXPECT_NEAR(learning_rate_at(s, 2e-3, k, c.steps), want[i][static_cast<std::size_t>(k)],
                  1e-15)
          << "step " << k << " of " << c.steps << ", warm-up " << c.warmup << ", final " << c.final;
  }
  // The paper's constant rate by default.
  for (int k = 0; k < 10; ++k) EXPECT_EQ(learning_rate_at(LrSchedule{}, 1e-4, k, 10), 1e-4);
}

TEST(LrSchedule, SettingsOutOfRangeAreRefused) {
  EXPECT_NO_THROW(check_lr_schedule(LrSchedule{0.1, "cosine", 0.1}));
  EXPECT_THROW(check_lr_schedule(LrSchedule{1.0, "none", 0.1}), std::invalid_argument);
  EXPECT_THROW(check_lr_schedule(LrSchedule{-0.1, "none", 0.1}), std::invalid_argument);
  EXPECT_THROW(check_lr_schedule(LrSchedule{0, "linear", 0.1}), std::invalid_argument);
  EXPECT_THROW(check_lr_schedule(LrSchedule{0, "cosine", 1.5}), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
