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
  std::string input_dir;  // as construct's
  std::string store_dir;  // the dataset; STORE.unsplit is kept beside it
  ConstructStages construct;
  ReconstructStages reconstruct;
  SplitSettings split;
  // run.resume continues STORE.unsplit and makes the split again; run.part: only this part,
  // whose unsplit samples go to store_dir itself, the split waiting for `merge` of all parts
  // (then `split`). run.write: the unsplit store's and the split's shards.
  RunSettings run = clip_store_run_settings();

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("input_dir", s.input_dir, "labels.json, boxes.json, videos/, optional masks/");
    v("store_dir", s.store_dir, "the dataset store (STORE.unsplit beside it)");
    v("construct", s.construct, "");
    v("reconstruct", s.reconstruct, "");
    v("split", s.split, "");
    v("run", s.run, "");
  }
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
