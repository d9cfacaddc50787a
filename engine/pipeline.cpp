#include "engine/pipeline.hpp"

#include "engine/cancellation.hpp"
#include "engine/failure.hpp"
#include "engine/progress.hpp"
#include "engine/source_file.hpp"

namespace freehoi {

namespace {

// Skips the entities of other parts and those whose source key is in `done`.
class ResumeSource final : public EntitySource {
 public:
  ResumeSource(EntitySource& inner, const std::unordered_set<std::string>* done, Part part,
               PipelineSummary& summary)
      : inner_(inner), done_(done), part_(part), summary_(summary) {}
  bool next(EntityRecord& out) override {
    while (inner_.next(out)) {
      if (!part_.contains(out.id())) {
        ++summary_.other_parts;
        out.clear();
        continue;
      }
      const auto* src = out.find<SourceFile>();
      if (done_ && src && done_->count(src->key)) {
        ++summary_.skipped;
        out.clear();
        continue;
      }
      return true;
    }
    return false;
  }
  std::int64_t size_hint() const override {
    const std::int64_t n = inner_.size_hint();
    const auto done = static_cast<std::int64_t>(done_ ? done_->size() : 0);
    // With parts, about 1/N of the source (the exact count is known only at the end).
    return n < 0 ? n : std::max<std::int64_t>(0, (n + part_.count - 1) / part_.count - done);
  }

 private:
  EntitySource& inner_;
  const std::unordered_set<std::string>* done_;
  Part part_;
  PipelineSummary& summary_;
};

class CountingSink final : public EntitySink {
 public:
  CountingSink(const PipelineOptions& o, PipelineSummary& s, Progress& p,
               std::function<bool(EntityRecord&)> store)
      : o_(o), s_(s), p_(p), store_(std::move(store)) {}
  void consume(EntityRecord& e) override {
    ++s_.entities;
    p_.tick();
    if (o_.on_entity) o_.on_entity(e);
    const auto* f = e.find<Failure>();
    const std::string system = f ? f->system : "", category = f ? f->category : "";
    if (!store_(e)) return;  // may move the components away
    ++s_.stored;
    if (f) {
      ++s_.failed;
      ++s_.failures[system];
      if (!category.empty()) ++s_.failures[system + "/" + category];
    }
  }

 private:
  const PipelineOptions& o_;
  PipelineSummary& s_;
  Progress& p_;
  std::function<bool(EntityRecord&)> store_;
};

std::string key_of(const EntityRecord& e) {
  const auto* src = e.find<SourceFile>();
  return src ? src->key : "";
}

PipelineSummary run(Scheduler& graph, EntitySource& source,
                    const std::unordered_set<std::string>* done, const PipelineOptions& o,
                    std::function<bool(EntityRecord&)> store) {
  PipelineSummary summary;
  ResumeSource resumed(source, done, o.part, summary);
  Progress progress(o.name, resumed.size_hint(), 1.0, o.progress);
  CountingSink sink(o, summary, progress, std::move(store));
  RunOptions run = o.run;
  if (!run.should_stop) run.should_stop = [] { return interrupted(); };
  const RunStats stats = graph.run_streaming(resumed, sink, run);
  progress.finish();
  summary.interrupted = stats.cancelled;
  return summary;
}

}  // namespace

PipelineOptions pipeline_options(const std::string& name, const RunSettings& r, std::size_t batch) {
  PipelineOptions o;
  o.name = name;
  o.progress = r.progress;
  o.part = r.part;
  o.run.threads = r.threads;
  o.run.max_in_flight = r.max_in_flight;
  o.run.batch = batch;
  o.run.time_unix_s = r.provenance_time_s;
  o.run.command = r.command;
  o.run.command_settings = r.command_settings;
  return o;
}

PipelineSummary run_to_store(Scheduler& graph, EntitySource& source, StoreWriter& store,
                             const PipelineOptions& o) {
  std::vector<std::string> duplicates;
  auto add = [&](EntityRecord& e) {
    if (store.contains(e.id())) {
      duplicates.push_back("entity " + std::to_string(e.id()) + " (" + key_of(e) +
                           "): its id is already in the store (a source key given twice?); "
                           "not stored");
      return false;
    }
    store.add(e);
    return true;
  };
  // The keys finished before this run (the writer's set grows as this run adds entities).
  const std::unordered_set<std::string> done = store.finished_keys();
  PipelineSummary summary;
  try {
    summary = run(graph, source, &done, o, add);
  } catch (...) {
    try {
      store.close();  // keeps what was finished; a store error was already reported
    } catch (...) {
    }
    throw;
  }
  store.close();
  summary.duplicates = std::move(duplicates);
  return summary;
}

PipelineSummary run_to_registry(Scheduler& graph, EntitySource& source, Registry& registry,
                                const PipelineOptions& o) {
  return run(graph, source, nullptr, o, [&](EntityRecord& e) {
    registry.adopt(e);
    return true;
  });
}

}  // namespace freehoi
