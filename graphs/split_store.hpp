// freehoi split: a store's samples copied to a new store with their Split (train/test and the
// resampling weight, systems/split/dataset_split.hpp). Two passes over the input: the labels
// (PartContacts, ClipMeta only), then a streaming copy that adds Split. Failed samples pass
// through without a Split.
#pragma once

#include <cstddef>
#include <map>
#include <string>

#include "engine/run_settings.hpp"
#include "systems/split/dataset_split.hpp"

namespace freehoi {

struct SplitStoreOptions {
  std::string input_store;
  std::string output_store;
  SplitSettings split;
  // The output may already be a store (an earlier split of the same samples, as --resume of
  // build-dataset and synth-hoi leaves it): it is removed and made again. Anything else at
  // the output path is refused, never removed.
  bool replace_output = false;
  RunSettings run = clip_store_run_settings();  // resume: see replace_output

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("input_store", s.input_store, "store of reconstructed samples");
    v("output_store", s.output_store, "the store written, with Split");
    v("split", s.split, "");
    v("replace_output", s.replace_output, "an earlier split at the output is made again");
    v("run", s.run, "");
  }
};

struct SplitStoreResult {
  std::size_t train = 0, test = 0, failed = 0;
  std::size_t pooled_labels = 0;  // 7-bit labels with fewer than min_category samples
  std::map<int, std::pair<std::size_t, std::size_t>> by_label;  // label7 -> (train, test)
  bool interrupted = false;
};

SplitStoreResult split_store(const SplitStoreOptions& options);

}  // namespace freehoi
