#include "graphs/synth_objects.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "engine/source_file.hpp"
#include "systems/synth/everyday_objects.hpp"

namespace freehoi {

namespace {

class EverydayObjectSource final : public EntitySource {
 public:
  EverydayObjectSource(std::vector<std::string> categories, int count)
      : categories_(std::move(categories)), count_(count) {}
  bool next(EntityRecord& out) override {
    if (next_ == count_) return false;
    const std::string& category = categories_[static_cast<std::size_t>(next_) % categories_.size()];
    char key[128];
    std::snprintf(key, sizeof key, "%s/%06d", category.c_str(), next_);
    ++next_;
    SourceFile src;
    src.key = key;
    src.path = std::string("synth-objects:") + key;  // made, not read: no file
    src.category = category;
    out.set_id(entity_id_from_key(src.key));
    out.emplace(std::move(src));
    return true;
  }
  std::int64_t size_hint() const override { return count_; }

 private:
  std::vector<std::string> categories_;
  int count_ = 0;
  int next_ = 0;
};

}  // namespace

SynthObjectsResult synth_objects(const SynthObjectsOptions& o) {
  if (o.count < 1) throw std::invalid_argument("synth-objects: --count must be at least 1");
  std::vector<std::string> categories = o.categories.empty() ? everyday_categories() : o.categories;
  for (const std::string& c : categories) {
    const auto& known = everyday_categories();
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("synth-objects: no category '" + c + "' (" + list + ")");
    }
  }
  Scheduler graph;
  graph.add(make_everyday_object_system(o.seed));
  graph.add(make_sample_points_system(o.sample));
  EverydayObjectSource source(std::move(categories), o.count);
  StoreWriter store(o.store_dir, component_catalog(), o.run);
  const PipelineSummary s =
      run_to_store(graph, source, store, pipeline_options("synth-objects", o.run));
  SynthObjectsResult r;
  r.made = static_cast<std::size_t>(o.count);
  r.skipped = s.skipped;
  r.written = s.stored;
  r.failed = s.failed;
  r.interrupted = s.interrupted;
  return r;
}

}  // namespace freehoi
