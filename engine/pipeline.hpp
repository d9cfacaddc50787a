// Running a graph: source -> systems -> store (or registry), with what every command needs
// around it, so that a graph is a short declaration:
//
//   Scheduler graph;
//   graph.add(make_import_mesh_system(o.load));
//   graph.add(make_sample_points_system(o.sample));
//   StoreWriter store(o.store_dir, component_catalog(), o.resume ? kAppend : kCreate);
//   MeshDirectorySource source(o.input_dir);
//   PipelineSummary s = run_to_store(graph, source, store, {"import-meshes", run_options});
//
// What run_to_store adds to Scheduler::run_streaming:
//   - resume: entities whose source key (SourceFile::key) the store already holds are skipped
//     before any system runs (counted in `skipped`);
//   - duplicates: an entity whose id is already in the store (the same key twice in one run)
//     is not stored and is reported in `duplicates`, never the end of the run;
//   - progress (count, rate, ETA) on stderr, and Ctrl-C: interrupted() stops taking entities,
//     those in flight finish and are stored, the store is closed (`interrupted` is set);
//   - the summary: counts and the failures by system and category.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/part.hpp"
#include "engine/registry.hpp"
#include "engine/run_settings.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_writer.hpp"

namespace freehoi {

struct PipelineOptions {
  std::string name = "run";  // progress label
  RunOptions run;            // should_stop defaults to interrupted() (engine/cancellation.hpp)
  bool progress = true;
  // Only the source's entities in this part go through the graph (part.hpp); the others are
  // counted in PipelineSummary::other_parts.
  Part part;
  // Called in source order, on the writer's thread, with each finished entity before it is
  // stored (counting results, writing a picture). It may throw only for fatal errors.
  std::function<void(EntityRecord&)> on_entity;
};

struct PipelineSummary {
  std::size_t entities = 0;  // finished by the graph (stored, or duplicates)
  std::size_t stored = 0;
  std::size_t failed = 0;               // stored with a Failure (including those that came failed)
  std::size_t skipped = 0;              // already in the store (resume)
  std::size_t other_parts = 0;          // in another part (PipelineOptions::part)
  std::vector<std::string> duplicates;  // "entity ID (KEY): id already in the store"
  // Failures by "system" and by "system/category" (category only when set).
  std::map<std::string, std::size_t> failures;
  bool interrupted = false;
};

// The options of a run named `name` (its progress label) with the command's run settings:
// progress, part, threads, entities in flight, Provenance's time and command; `batch`
// consecutive entities travel as one message (1 for heavy entities such as clips).
PipelineOptions pipeline_options(const std::string& name, const RunSettings& run,
                                 std::size_t batch = 8);

// Runs the graph over the source into the store and closes the store (errors of the store
// are rethrown as h5::StoreError after the writer has been closed).
PipelineSummary run_to_store(Scheduler& graph, EntitySource& source, StoreWriter& store,
                             const PipelineOptions& options);

// Runs the graph over the source and moves every finished entity into the registry (whole-set
// work then runs on it, in batch mode or through views).
PipelineSummary run_to_registry(Scheduler& graph, EntitySource& source, Registry& registry,
                                const PipelineOptions& options);

}  // namespace freehoi
