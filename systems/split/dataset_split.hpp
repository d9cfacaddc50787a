// The WildO2 train/test split (paper §4.1: "For each hand part contact category, we perform a
// random 4:1 split").
//
// Readings of what the paper leaves open (documented in docs/reconstruction.md):
//   - a sample's category is its 7-bit part-contact label (PartContacts.label7);
//   - categories with fewer than `min_category` samples are the rarer ones: they are pooled
//     into one category, so each still gets its share of test samples;
//   - within a category the samples are ordered by a seeded hash of their key and the first
//     round(n * test_fraction) go to test, the rest to train (n = 1 stays in train);
//   - resampling by unique label: every training sample carries the weight
//       w = N_train / (L * n_label)   (N_train training samples, L distinct labels among them,
//                                      n_label training samples with its label)
//     so drawing training samples with probability proportional to w visits every unique
//     7-bit label equally often, and the weights' mean is 1. Test samples have weight 0.
// Deterministic: the result depends on the keys, labels and seed only, not on their order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "components/split.hpp"

namespace freehoi {

struct SplitSettings {
  double test_fraction = 0.2;  // 4:1
  int min_category = 5;        // categories smaller than this are pooled
  std::uint64_t seed = 0;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("test_fraction", s.test_fraction, "4:1");
    v("min_category", s.min_category, "categories smaller than this are pooled");
    v("seed", s.seed, "split seed");
  }
};

struct SplitSample {
  std::string key;          // stable identity, e.g. the video id
  std::uint8_t label7 = 0;  // PartContacts.label7
};

// One Split per sample, in the order given.
std::vector<Split> assign_splits(const std::vector<SplitSample>& samples,
                                 const SplitSettings& settings = {});

}  // namespace freehoi
