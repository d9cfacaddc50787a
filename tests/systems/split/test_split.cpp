// The 4:1 split per 7-bit part-contact label (closed-form counts), its determinism and the
// resampling weights; freehoi's split graph on a store.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <random>
#include <set>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "graphs/split_store.hpp"
#include "systems/split/dataset_split.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

// 20 samples of label 3, 10 of 17, 5 of 64, and one each of 1, 2, 4 (pooled: fewer than 5).
std::vector<SplitSample> samples() {
  std::vector<SplitSample> s;
  auto add = [&](int label, int n) {
    for (int i = 0; i < n; ++i)
      s.push_back({"v" + std::to_string(label) + "_" + std::to_string(i),
                   static_cast<std::uint8_t>(label)});
  };
  add(3, 20), add(17, 10), add(64, 5), add(1, 1), add(2, 1), add(4, 1);
  return s;
}

constexpr std::uint8_t kTrain = static_cast<std::uint8_t>(SplitKind::kTrain);
constexpr std::uint8_t kTest = static_cast<std::uint8_t>(SplitKind::kTest);

TEST(DatasetSplit, FourToOneInEveryLabelWithTheRareOnesPooled) {
  const auto in = samples();
  const auto out = assign_splits(in);
  std::map<int, int> test, train;
  int pooled_test = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_TRUE(out[i].split == kTrain || out[i].split == kTest);
    const int label = in[i].label7;
    if (label == 1 || label == 2 || label == 4)
      pooled_test += out[i].split == kTest;
    else
      (out[i].split == kTest ? test : train)[label]++;
  }
  EXPECT_EQ(test[3], 4);
  EXPECT_EQ(train[3], 16);
  EXPECT_EQ(test[17], 2);
  EXPECT_EQ(test[64], 1);
  EXPECT_EQ(pooled_test, 1);  // round(3 * 0.2) = 1
}

TEST(DatasetSplit, DependsOnKeysAndSeedNotOrder) {
  auto in = samples();
  const auto out = assign_splits(in, {});
  std::map<std::string, std::uint8_t> by_key;
  for (std::size_t i = 0; i < in.size(); ++i) by_key[in[i].key] = out[i].split;
  std::mt19937 rng(7);
  std::shuffle(in.begin(), in.end(), rng);
  const auto shuffled = assign_splits(in, {});
  for (std::size_t i = 0; i < in.size(); ++i)
    EXPECT_EQ(shuffled[i].split, by_key[in[i].key]) << in[i].key;
  SplitSettings other;
  other.seed = 1;
  const auto reseeded = assign_splits(in, other);
  std::set<std::string> test0, test1;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (shuffled[i].split == kTest) test0.insert(in[i].key);
    if (reseeded[i].split == kTest) test1.insert(in[i].key);
  }
  EXPECT_EQ(test0.size(), test1.size());
  EXPECT_NE(test0, test1);
}

TEST(DatasetSplit, WeightsVisitEveryUniqueLabelEqually) {
  const auto in = samples();
  const auto out = assign_splits(in);
  std::map<int, double> mass;
  double sum = 0;
  int n_train = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (out[i].split == kTest) {
      EXPECT_EQ(out[i].sampling_weight, 0.f);
      continue;
    }
    mass[in[i].label7] += out[i].sampling_weight;
    sum += out[i].sampling_weight;
    ++n_train;
  }
  EXPECT_NEAR(sum / n_train, 1.0, 1e-5);
  for (const auto& [label, m] : mass)
    EXPECT_NEAR(m, sum / static_cast<double>(mass.size()), 1e-4) << label;
}

// samples() as entities 1, 2, ... with their ClipMeta and PartContacts.
void add_samples(StoreWriter& w) {
  const auto in = samples();
  for (std::size_t i = 0; i < in.size(); ++i) {
    EntityRecord e(i + 1);
    ClipMeta meta;
    meta.video_id = in[i].key;
    e.emplace(meta);
    PartContacts pc;
    pc.label7 = in[i].label7;
    e.emplace(pc);
    w.add(e);
  }
}

TEST(SplitStore, CopiesTheStoreWithSplitsAndKeepsFailures) {
  test::TempDir dir;
  {
    StoreWriter w(dir / "in", component_catalog(), OpenMode::kCreate);
    add_samples(w);
    EntityRecord bad(1000);
    bad.emplace(ClipMeta{});
    Failure f;
    f.system = "camera_alignment";
    f.message = "diverged";
    bad.emplace(f);
    w.add(bad);
    w.close();
  }
  SplitStoreOptions o;
  o.input_store = dir / "in";
  o.output_store = dir / "out";
  o.run.progress = false;
  const SplitStoreResult r = split_store(o);
  EXPECT_EQ(r.test, 8u);
  EXPECT_EQ(r.train, 30u);
  EXPECT_EQ(r.failed, 1u);
  EXPECT_EQ(r.pooled_labels, 3u);
  StoreReader out(dir / "out", component_catalog());
  EXPECT_EQ(out.entities(), 39u);
  const auto expected = assign_splits(samples());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EntityRecord e;
    out.read(i + 1, e);
    ASSERT_NE(e.find<Split>(), nullptr) << i;
    EXPECT_EQ(e.find<Split>()->split, expected[i].split);
    EXPECT_FLOAT_EQ(e.find<Split>()->sampling_weight, expected[i].sampling_weight);
  }
  EntityRecord e;
  out.read(1000, e);
  EXPECT_EQ(e.find<Split>(), nullptr);
  EXPECT_NE(e.find<Failure>(), nullptr);
}

// `freehoi split --shard-entities K --shard-mib M` reach the output's writer: K = 10 splits the
// 38 samples into 4 shards; M = 0.001 MiB (1048 bytes) into as many as the same limit gives
// through the API, several.
TEST(SplitStore, TheCommandsShardLimitsReachTheWriter) {
  test::TempDir dir;
  {
    StoreWriter w(dir / "in", component_catalog(), OpenMode::kCreate);
    add_samples(w);
  }
  const std::string split =
      test::freehoi_bin() + " split " + (dir / "in") + " --no-progress --out ";
  ASSERT_EQ(std::system((split + (dir / "by-count") + " --shard-entities 10").c_str()), 0);
  EXPECT_EQ(StoreReader(dir / "by-count", component_catalog()).shards(), 4u);
  ASSERT_EQ(std::system((split + (dir / "by-size") + " --shard-mib 0.001").c_str()), 0);
  SplitStoreOptions o;
  o.input_store = dir / "in";
  o.output_store = dir / "api";
  o.run.progress = false;
  o.run.write.shard_bytes = static_cast<std::size_t>(0.001 * (1 << 20));
  split_store(o);
  const std::size_t api_shards = StoreReader(dir / "api", component_catalog()).shards();
  EXPECT_GT(api_shards, 1u);
  // The command's entities carry its settings in Provenance too (about 1 KB more each), so its
  // shards close sooner than the library call's; without the limit there would be one.
  EXPECT_GE(StoreReader(dir / "by-size", component_catalog()).shards(), api_shards);
  EXPECT_EQ(StoreReader(dir / "by-size", component_catalog()).entities(), 38u);
}

}  // namespace
}  // namespace freehoi
