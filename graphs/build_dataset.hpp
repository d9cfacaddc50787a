// freehoi build-dataset: clips in, a WildO2-style dataset out (paper §3).
//
//   1. one streaming graph: construct's systems (clip filter, O2HOI pairing) and reconstruct's
//      (object, elevation, camera, hand, contact maps, part contacts, captions) on each clip,
//      into STORE.unsplit (construct_report.* and reconstruct_report.* beside its shards);
//   2. the split (split_store.hpp) of STORE.unsplit into STORE.
// --resume continues STORE.unsplit and makes STORE again (the split needs every sample).
#pragma once

#include "engine/part.hpp"
#include "graphs/construct.hpp"
#include "graphs/reconstruct.hpp"
#include "graphs/split_store.hpp"

namespace freehoi {

struct BuildDatasetOptions {
  ConstructOptions construct;      // input_dir, masks, matches, filter, pairing
  ReconstructOptions reconstruct;  // adapters and stage settings (its stores are unused)
  SplitSettings split;
  std::string store_dir;  // the dataset; STORE.unsplit is kept beside it
  bool resume = false;
  // Only this part (engine/part.hpp): the part's unsplit samples go to store_dir itself and
  // the split waits for `merge` of all parts (then `split`).
  Part part;
  int threads = 0;
  bool progress = true;
};

struct BuildDatasetResult {
  ConstructResult construct;
  ReconstructResult reconstruct;
  SplitStoreResult split;
  // The process's peak resident memory (engine/process_memory.hpp) in bytes, at the end of the
  // streaming graph and at the end of the run (after the split): what a run needs, for sizing
  // a scheduler's memory request (e.g. Slurm's --mem).
  std::uint64_t streaming_peak_bytes = 0, peak_bytes = 0;
};

BuildDatasetResult build_dataset(const BuildDatasetOptions& options);

}  // namespace freehoi
