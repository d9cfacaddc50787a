// How a training epoch draws its samples (systems/touch/epoch_order.hpp): with the weights
// the split gives (assign_splits), the labels drawn are uniform (chi-squared against equal
// counts); without weights, each sample once.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "systems/split/dataset_split.hpp"
#include "systems/touch/epoch_order.hpp"

namespace freehoi {
namespace {

// The chi-squared statistic of `counts` against equal expected counts, and its upper tail for
// 3 degrees of freedom (closed form: erfc(sqrt(x/2)) + sqrt(2x/pi) exp(-x/2)).
double chi2_sf_3(const std::map<int, double>& counts, double total) {
  const double expected = total / static_cast<double>(counts.size());
  double x = 0;
  for (const auto& [label, c] : counts) x += (c - expected) * (c - expected) / expected;
  return std::erfc(std::sqrt(x / 2)) + std::sqrt(2 * x / M_PI) * std::exp(-x / 2);
}

struct Set {
  std::vector<double> weights;
  std::vector<int> labels;
};

// 4 labels of 75, 30, 10 and 10 samples, split 4:1 by assign_splits; its training samples.
Set training_set() {
  std::vector<SplitSample> in;
  int k = 0;
  for (const auto& [label, n] :
       std::vector<std::pair<int, int>>{{3, 75}, {5, 30}, {9, 10}, {17, 10}})
    for (int i = 0; i < n; ++i)
      in.push_back({"clip-" + std::to_string(k++), static_cast<std::uint8_t>(label)});
  const std::vector<Split> out = assign_splits(in);
  Set s;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (out[i].sampling_weight > 0) {
      s.weights.push_back(out[i].sampling_weight);
      s.labels.push_back(in[i].label7);
    }
  return s;
}

TEST(EpochOrder, WeightedEpochsDrawEveryLabelEquallyOften) {
  const Set set = training_set();
  ASSERT_TRUE(weighted_epochs(set.weights));
  std::map<int, double> weighted, uniform;
  double draws = 0;
  for (std::uint64_t epoch = 0; epoch < 200; ++epoch) {
    for (std::size_t p : epoch_positions(set.weights, true, epoch)) {
      ASSERT_LT(p, set.weights.size());
      weighted[set.labels[p]] += 1;
      draws += 1;
    }
    for (std::size_t p : epoch_positions(set.weights, false, epoch)) uniform[set.labels[p]] += 1;
  }
  ASSERT_EQ(weighted.size(), 4u);
  const double p_weighted = chi2_sf_3(weighted, draws), p_uniform = chi2_sf_3(uniform, draws);
  EXPECT_GT(p_weighted, 1e-3) << "labels drawn: " << weighted[3] << " " << weighted[5] << " "
                              << weighted[9] << " " << weighted[17];
  // Each sample once: the labels as often as the set has them, far from equal.
  EXPECT_LT(p_uniform, 1e-12);
}

TEST(EpochOrder, WithoutWeightsEachSampleOnceAndTheSameSeedTheSameOrder) {
  const Set set = training_set();
  const auto a = epoch_positions(set.weights, true, 7), b = epoch_positions(set.weights, true, 7);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, epoch_positions(set.weights, true, 8));
  for (const std::vector<double>& none :
       {std::vector<double>(40, 1.0), std::vector<double>(40, 0.0), std::vector<double>{}}) {
    EXPECT_FALSE(weighted_epochs(none));
    const auto order = epoch_positions(none, true, 3);
    ASSERT_EQ(order.size(), none.size());
    EXPECT_EQ(std::set<std::size_t>(order.begin(), order.end()).size(), none.size());
  }
  std::vector<double> one_zero = set.weights;
  one_zero[0] = 0;  // a sample without Split among weighted ones: no weighted draws
  EXPECT_FALSE(weighted_epochs(one_zero));
}

}  // namespace
}  // namespace freehoi
