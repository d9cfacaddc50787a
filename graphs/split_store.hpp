// freehoi split: a store's samples copied to a new store with their Split (train/test and the
// resampling weight, systems/split/dataset_split.hpp). Two passes over the input: the labels
// (PartContacts, ClipMeta only), then a streaming copy that adds Split. Failed samples pass
// through without a Split.
#pragma once

#include <cstddef>
#include <map>
#include <string>

#include "engine/store/write_options.hpp"
#include "systems/split/dataset_split.hpp"

namespace freehoi {

struct SplitStoreOptions {
  std::string input_store, output_store;
  SplitSettings split;
  // The output may already be a store (an earlier split of the same samples, as --resume of
  // build-dataset and synth-hoi leaves it): it is removed and made again. Anything else at
  // the output path is refused, never removed.
  bool replace_output = false;
  int threads = 0;
  bool progress = true;
  WriteOptions write = clip_store_write_options();  // of the output store
};

struct SplitStoreResult {
  std::size_t train = 0, test = 0, failed = 0;
  std::size_t pooled_labels = 0;  // 7-bit labels with fewer than min_category samples
  std::map<int, std::pair<std::size_t, std::size_t>> by_label;  // label7 -> (train, test)
  bool interrupted = false;
};

SplitStoreResult split_store(const SplitStoreOptions& options);

}  // namespace freehoi
