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

#include "engine/pipeline.hpp"
#include "engine/run_settings.hpp"
#include "systems/video/clip_filter.hpp"
#include "systems/video/o2hoi_pairing.hpp"

namespace freehoi {

// What construct does to each clip: the stand-ins or adapters and the stages' settings
// (build-dataset takes them as they are).
struct ConstructStages {
  std::string action_groups;       // "" = the data directory's action_groups.json
  std::string masks = "grabcut";   // "grabcut", "files" (input_dir/masks) or a directory
  std::string matches = "sift";    // "sift" or a directory of correspondence files
  std::string contact_sheets_dir;  // "" = none
  ClipFilterSettings filter;
  PairingSettings pairing;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("action_groups", s.action_groups, "action-group table; \"\" = the data directory's");
    v("masks", s.masks, "grabcut (SAM2's stand-in), files (DIR/masks) or a mask directory");
    v("matches", s.matches, "sift (RoMa's stand-in) or a directory of correspondence files");
    v("contact_sheets_dir", s.contact_sheets_dir, "one PNG per paired clip here; \"\" = none");
    v("filter", s.filter, "");
    v("pairing", s.pairing, "");
  }
};

struct ConstructOptions : ConstructStages {
  std::string input_dir;
  std::string store_dir;
  RunSettings run = clip_store_run_settings();

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("input_dir", s.input_dir, "labels.json, boxes.json, videos/, optional masks/");
    v("store_dir", s.store_dir, "the store written");
    ConstructStages::visit(s, v);
    v("run", s.run, "");
  }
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
