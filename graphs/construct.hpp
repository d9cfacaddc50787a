// The construct graph: the start of a WildO2 construction run (paper §3.1 and appendix),
// streaming over the clips of an SSv2-style input directory into a store.
//
//   ClipSource (labels.json entries, with action group and SSC) -> select_clip (the six-step
//   filter on the Something-Else boxes) -> pair_o2hoi (decode, masks, O2HOI pairing) -> store
//   (+ a contact sheet PNG per paired clip)
//
// Input directory: labels.json (SSv2), boxes.json (Something-Else), videos/<id>.<ext> or
// videos/<id>/ (frames); optional masks/ (MaskDirectoryProvider) and matches/
// (CorrespondenceFileProvider). Clips the filter rejects become failures naming the step.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "engine/part.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/write_options.hpp"
#include "systems/video/clip_filter.hpp"
#include "systems/video/o2hoi_pairing.hpp"

namespace freehoi {

struct ConstructOptions {
  std::string input_dir;
  std::string store_dir;
  bool resume = false;
  Part part;                       // only the entities of this part (engine/part.hpp)
  std::string action_groups;       // "" = the data directory's action_groups.json
  std::string masks = "grabcut";   // "grabcut", "files" (input_dir/masks) or a directory
  std::string matches = "sift";    // "sift" or a directory of correspondence files
  std::string contact_sheets_dir;  // "" = none
  ClipFilterSettings filter;
  PairingSettings pairing;
  int threads = 0;
  std::size_t max_in_flight = 0;
  bool progress = true;
  WriteOptions write = clip_store_write_options();  // engine/store/write_options.hpp
};

struct ConstructResult {
  std::size_t labelled = 0, skipped = 0, written = 0, paired = 0, failed = 0;
  std::array<std::size_t, kClipFilterSteps> remaining{};  // clips left after each filter step
  std::vector<std::string> unknown_templates;             // SSv2 templates with no action group
  std::vector<std::string> label_errors;                  // skipped label entries
  std::vector<std::string> duplicates;                    // clips given twice, not stored
  bool interrupted = false;
  // The appendix's filtering table with this run's counts (markdown).
  std::string filter_table() const;
};

// Further stages on construct's entities in the same streaming graph (build_dataset.hpp).
struct ConstructDownstream {
  std::string name;                                        // the progress label
  std::function<void(Scheduler&)> add_systems;             // after construct's systems
  std::function<void(EntityRecord&)> on_entity;            // each finished entity
  std::function<void(const PipelineSummary&)> on_summary;  // once, after the run
};

ConstructResult construct(const ConstructOptions& options,
                          const ConstructDownstream* downstream = nullptr);

}  // namespace freehoi
