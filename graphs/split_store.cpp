#include "graphs/split_store.hpp"

#include <filesystem>
#include <stdexcept>
#include <unordered_map>

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_source.hpp"
#include "engine/store/store_writer.hpp"

namespace freehoi {

namespace fs = std::filesystem;

SplitStoreResult split_store(const SplitStoreOptions& o) {
  if (o.replace_output && fs::exists(o.output_store)) {
    if (!fs::exists(fs::path(o.output_store) / "freehoi-store.json"))
      throw std::runtime_error("split: " + o.output_store +
                               " exists and is not a freehoi store; not replacing it");
    fs::remove_all(o.output_store);
  }
  StoreReader input(o.input_store, component_catalog());
  std::vector<SplitSample> samples;
  SplitStoreResult r;
  StoreSource first_pass(input, {"ClipMeta", "PartContacts", "Failure"});
  for (EntityRecord e(0); first_pass.next(e);) {
    const ClipMeta* meta = e.find<ClipMeta>();
    const PartContacts* contacts = e.find<PartContacts>();
    if (e.find<Failure>() || !meta || !contacts) continue;
    samples.push_back({meta->video_id, contacts->label7});
  }
  const std::vector<Split> splits = assign_splits(samples, o.split);
  auto by_key = std::make_shared<std::unordered_map<std::string, Split>>();
  std::map<int, std::size_t> label_count;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    (*by_key)[samples[i].key] = splits[i];
    ++label_count[samples[i].label7];
    auto& [train, test] = r.by_label[samples[i].label7];
    (splits[i].split == static_cast<std::uint8_t>(SplitKind::kTest) ? test : train) += 1;
    (splits[i].split == static_cast<std::uint8_t>(SplitKind::kTest) ? r.test : r.train) += 1;
  }
  for (const auto& [label, n] : label_count)
    r.pooled_labels += n < static_cast<std::size_t>(o.split.min_category);

  Scheduler graph;
  System s = make_system("split", [by_key](const ClipMeta& meta, const PartContacts&, Split& out) {
    const auto it = by_key->find(meta.video_id);
    if (it == by_key->end())
      throw ComponentError("ClipMeta", "video id " + meta.video_id + " was not in the first pass");
    out = it->second;
  });
  s.settings = settings_to_json(o.split);
  graph.add(std::move(s));
  StoreSource source(input);
  StoreWriter store(o.output_store, component_catalog(), OpenMode::kCreate, o.run.write);
  const PipelineSummary summary =
      run_to_store(graph, source, store, pipeline_options("split", o.run));
  r.failed = summary.failed;
  r.interrupted = summary.interrupted;
  return r;
}

}  // namespace freehoi
