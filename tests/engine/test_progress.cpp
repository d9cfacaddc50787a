// Progress (engine/progress.hpp): the line's count, total, rate or seconds each, ETA and note.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <thread>

#include "engine/progress.hpp"

namespace freehoi {
namespace {

TEST(Progress, LineGivesCountTotalRateEtaAndTheNote) {
  Progress fast("train", 1000, 1e9, false);
  fast.tick(500);
  EXPECT_TRUE(std::regex_match(fast.line(), std::regex(R"(train 500/1000 [0-9.]+/s ETA \d+:\d\d)")))
      << fast.line();
  fast.set_note("loss 0.5 (cvae)");
  EXPECT_TRUE(std::regex_match(fast.line(),
                               std::regex(R"(train 500/1000 \S+ ETA \d+:\d\d loss 0\.5 \(cvae\))")))
      << fast.line();
  fast.set_note("");
  EXPECT_EQ(fast.line().find("loss"), std::string::npos);

  // One step in more than a second: the rate is under 1/s, shown as seconds each, and the ETA
  // is at least the remaining steps' time at that rate.
  Progress slow("train", 4, 1e9, false);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  slow.tick();
  std::smatch m;
  const std::string line = slow.line();
  ASSERT_TRUE(
      std::regex_match(line, m, std::regex(R"(train 1/4 ([0-9.]+) s each ETA (\d+):(\d\d))")))
      << line;
  const double each = std::stod(m[1]);
  EXPECT_GE(each, 1.1);
  EXPECT_GE(std::stoi(m[2]) * 60 + std::stoi(m[3]), static_cast<int>(3 * 1.1));

  Progress open_ended("scan", -1, 1e9, false);
  open_ended.tick(7);
  EXPECT_TRUE(std::regex_match(open_ended.line(), std::regex(R"(scan 7 [0-9.]+/s)")))
      << open_ended.line();
}

}  // namespace
}  // namespace freehoi
