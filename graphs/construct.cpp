#include "graphs/construct.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/video/annotations.hpp"
#include "systems/video/contact_sheet.hpp"
#include "systems/video/json_entries.hpp"
#include "systems/video/pair_o2hoi.hpp"
#include "systems/video/select_clip.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

std::string find_video(const std::string& dir, const std::string& id) {
  for (const char* ext : {".webm", ".mp4", ".avi", ".mkv", ".mov"}) {
    const fs::path p = fs::path(dir) / (id + ext);
    if (fs::exists(p)) return p.string();
  }
  if (fs::is_directory(fs::path(dir) / id)) return (fs::path(dir) / id).string();
  return (fs::path(dir) / (id + ".webm")).string();  // missing: decoding reports it
}

// The clips of labels.json in file order, one entry parsed per clip pulled: the source holds
// byte ranges, not labels, so its memory does not grow with the dataset. Keeps references to
// `groups` and `result`, which must outlive it.
class ClipSource final : public EntitySource {
 public:
  ClipSource(const ConstructOptions& o, const ActionGroups& groups, ConstructResult& r)
      : labels_path_(o.input_dir + "/labels.json"),
        videos_dir_(o.input_dir + "/videos"),
        entries_(scan_json_entries(labels_path_, JsonTop::kList, "SSv2 labels")),
        groups_(groups),
        r_(r) {}
  bool next(EntityRecord& out) override {
    while (next_ < entries_.size()) {
      const std::size_t i = next_++;
      std::string why;
      std::optional<Ssv2Label> l;
      try {
        l = parse_ssv2_label(read_json_entry(labels_path_, entries_[i]), &why);
      } catch (const std::runtime_error& e) {
        why = e.what();
      }
      if (!l) {
        r_.label_errors.push_back("entry " + std::to_string(i) + ": " + why);
        continue;
      }
      ++r_.labelled;
      SourceFile src{"ssv2/" + l->id, find_video(videos_dir_, l->id),
                     l->placeholders.empty() ? "" : l->placeholders[0]};
      ClipMeta meta;
      meta.video_id = l->id;
      meta.template_label = l->template_label;
      meta.object_noun = src.category;
      try {
        meta.label = short_caption(l->template_label, l->placeholders);
      } catch (const std::invalid_argument&) {
        meta.label = l->label;  // the file's own label when slots and placeholders disagree
      }
      if (const auto g = groups_.group_of(l->template_label))
        meta.action_group = *g;
      else
        unknown_.insert(l->template_label);
      out.set_id(entity_id_from_key(src.key));
      out.emplace(std::move(src));
      out.emplace(std::move(meta));
      return true;
    }
    return false;
  }
  std::int64_t size_hint() const override { return static_cast<std::int64_t>(entries_.size()); }
  std::vector<std::string> unknown_templates() const { return {unknown_.begin(), unknown_.end()}; }

 private:
  std::string labels_path_, videos_dir_;
  std::vector<JsonEntry> entries_;
  const ActionGroups& groups_;
  ConstructResult& r_;
  std::size_t next_ = 0;
  std::set<std::string> unknown_;
};

}  // namespace

std::string ConstructResult::filter_table() const {
  std::ostringstream o;
  o << "| step | criterion | clips remaining |\n|---|---|---:|\n| 0 | labelled clips (input) | "
    << labelled - skipped << " |\n";
  for (int k = 0; k < kClipFilterSteps; ++k)
    o << "| " << k + 1 << " | " << kClipFilterStepNames[static_cast<std::size_t>(k)] << " | "
      << remaining[static_cast<std::size_t>(k)] << " |\n";
  o << "| - | O2HOI pair found | " << paired << " |\n";
  return o.str();
}

ConstructResult construct(const ConstructOptions& o, const ConstructDownstream* downstream) {
  ConstructResult result;
  const ActionGroups groups(o.action_groups.empty() ? data_path("action_groups.json")
                                                    : o.action_groups);
  const auto boxes = std::make_shared<const SomethingElseIndex>(o.input_dir + "/boxes.json");
  std::shared_ptr<const MaskProvider> masks;
  if (o.masks == "grabcut")
    masks = std::make_shared<GrabCutMaskProvider>();
  else
    masks = std::make_shared<MaskDirectoryProvider>(o.masks == "files" ? o.input_dir + "/masks"
                                                                       : o.masks);
  std::shared_ptr<const CorrespondenceProvider> matcher;
  if (o.matches == "sift")
    matcher = std::make_shared<SiftMatcher>();
  else
    matcher = std::make_shared<CorrespondenceFileProvider>(o.matches);
  if (!o.contact_sheets_dir.empty()) fs::create_directories(o.contact_sheets_dir);

  Scheduler graph;
  graph.add(make_select_clip_system(boxes, o.filter));
  graph.add(make_pair_o2hoi_system(boxes, masks, matcher, o.pairing));
  if (downstream) downstream->add_systems(graph);

  StoreWriter store(o.store_dir, component_catalog(), o.run);
  ClipSource source(o, groups, result);
  // Clips are heavy: one a message keeps all cores busy.
  PipelineOptions run = pipeline_options(downstream ? downstream->name : "construct", o.run, 1);
  run.on_entity = [&](EntityRecord& e) {
    const Failure* f = e.find<Failure>();
    const int passed = filter_steps_passed(f);
    for (int k = 0; k < passed; ++k) ++result.remaining[static_cast<std::size_t>(k)];
    const auto* fp = e.find<FramePair>();
    const auto* m = e.find<Masks>();
    // Paired: pair_o2hoi wrote its frame pair (a failed system's writes are removed; a later
    // stage may still have failed).
    if (fp && m) {
      ++result.paired;
      if (!o.contact_sheets_dir.empty())
        write_contact_sheet(o.contact_sheets_dir + "/" + e.find<ClipMeta>()->video_id + ".png", *fp,
                            *m);
    }
    if (downstream && downstream->on_entity) downstream->on_entity(e);
  };
  const PipelineSummary s = run_to_store(graph, source, store, run);
  result.skipped = s.skipped;
  result.written = s.stored;
  result.failed = s.failed;
  result.duplicates = s.duplicates;
  result.interrupted = s.interrupted;
  result.unknown_templates = source.unknown_templates();
  if (downstream && downstream->on_summary) downstream->on_summary(s);
  // The run's filter counts beside the shards (the store keeps the per-clip verdicts).
  nlohmann::json report{{"labelled", result.labelled},
                        {"skipped", result.skipped},
                        {"written", result.written},
                        {"paired", result.paired},
                        {"failed", result.failed},
                        {"duplicates", result.duplicates},
                        {"unknown_templates", result.unknown_templates},
                        {"failures", s.failures},
                        {"filter_settings", settings_to_json(o.filter)},
                        {"pairing_settings", settings_to_json(o.pairing)}};
  for (int k = 0; k < kClipFilterSteps; ++k)
    report["remaining_after_step"][kClipFilterStepNames[static_cast<std::size_t>(k)]] =
        result.remaining[static_cast<std::size_t>(k)];
  std::ofstream(o.store_dir + "/construct_report.json") << report.dump(2);
  std::ofstream(o.store_dir + "/construct_report.md") << result.filter_table();
  return result;
}

}  // namespace freehoi
