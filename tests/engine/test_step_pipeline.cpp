#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "engine/step_pipeline.hpp"

namespace freehoi {
namespace {

std::vector<std::vector<std::size_t>> groups(const std::vector<StepStage>& stages) {
  std::vector<std::vector<std::size_t>> g;
  for (const auto& s : stages) g.push_back(s.systems);
  return g;
}

TEST(StepPipeline, StagesFollowTheDeclarations) {
  // A training loop: the data system shares nothing written, the checkpoint reads what the step
  // writes, so it stays with the step.
  const auto training = plan_step_stages({{"collate", {"dataset"}, {}},
                                          {"train_step", {}, {"model", "optimizer", "curve"}},
                                          {"checkpoint", {"model", "optimizer", "curve"}, {}}});
  EXPECT_EQ(groups(training), (std::vector<std::vector<std::size_t>>{{0}, {1, 2}}));
  EXPECT_TRUE(training[0].parallel);
  EXPECT_FALSE(training[1].parallel);
  // A later system that reads what the first stage writes pulls every stage after it in.
  const auto merged = plan_step_stages({{"a", {}, {"x"}}, {"b", {}, {"y"}}, {"c", {"x"}, {}}});
  EXPECT_EQ(groups(merged), (std::vector<std::vector<std::size_t>>{{0, 1, 2}}));
  // Readers of the same state do not conflict; writers of different state neither.
  const auto apart =
      plan_step_stages({{"a", {"r"}, {}}, {"b", {"r"}, {}}, {"c", {}, {"p"}}, {"d", {}, {"q"}}});
  EXPECT_EQ(groups(apart), (std::vector<std::vector<std::size_t>>{{0}, {1}, {2}, {3}}));
  EXPECT_TRUE(apart[1].parallel);
  EXPECT_FALSE(apart[3].parallel);
  // A write after a write of the same state.
  const auto ww = plan_step_stages({{"a", {}, {"m"}}, {"b", {}, {"m"}}});
  EXPECT_EQ(groups(ww), (std::vector<std::vector<std::size_t>>{{0, 1}}));
}

struct Slot {
  std::int64_t square = -1;
};

TEST(StepPipeline, StepsRunInOrderAndTheNextBatchOverlapsTheStep) {
  tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  std::atomic<std::int64_t> data_started{-1};
  std::vector<std::int64_t> trained;
  std::vector<std::int64_t> saved;
  bool overlapped = false;
  StepPipeline<Slot> p;
  p.add("collate", {"dataset"}, {}, [&](std::int64_t k, Slot& s) {
    std::int64_t seen = data_started.load();
    while (seen < k && !data_started.compare_exchange_weak(seen, k)) {
    }
    s.square = k * k;
  });
  p.add("train_step", {}, {"model"}, [&](std::int64_t k, Slot& s) {
    ASSERT_EQ(s.square, k * k);  // the slot carries the data system's value
    if (k == 0) {  // wait (at most 20 s) for step 1's data system: it must not wait for us
      const auto t0 = std::chrono::steady_clock::now();
      while (data_started.load() < 1 &&
             std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
        std::this_thread::yield();
      overlapped = data_started.load() >= 1;
    }
    trained.push_back(k);
  });
  p.add("checkpoint", {"model"}, {}, [&](std::int64_t k, Slot&) {
    if (k % 4 == 3) saved.push_back(k);
  });
  EXPECT_EQ(p.run(0, 12, 2), 12);
  EXPECT_TRUE(overlapped);
  std::vector<std::int64_t> expected(12);
  for (int i = 0; i < 12; ++i) expected[static_cast<std::size_t>(i)] = i;
  EXPECT_EQ(trained, expected);
  EXPECT_EQ(saved, (std::vector<std::int64_t>{3, 7, 11}));
  // From a later step, stopping early.
  trained.clear();
  EXPECT_EQ(p.run(5, 12, 3, [](std::int64_t k) { return k >= 8; }), 3);
  EXPECT_EQ(trained, (std::vector<std::int64_t>{5, 6, 7}));
}

TEST(StepPipeline, AThrowingSystemEndsTheRunWithItsException) {
  std::vector<std::int64_t> trained;
  StepPipeline<Slot> p;
  p.add("collate", {}, {}, [](std::int64_t k, Slot& s) { s.square = k * k; });
  p.add("train_step", {}, {"model"}, [&](std::int64_t k, Slot&) {
    if (k == 3) throw std::runtime_error("loss is not finite at step 3");
    trained.push_back(k);
  });
  try {
    p.run(0, 100, 4);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "loss is not finite at step 3");
  }
  EXPECT_EQ(trained, (std::vector<std::int64_t>{0, 1, 2}));  // nothing after the failure
}

}  // namespace
}  // namespace freehoi
