// RunSettings: how a command runs a graph, the same for every command: threads, progress,
// resume, part, the in-flight bound, and the chunks and shards of the store it writes.
// Defined once here, embedded in every graph's options as `run` (the CLI parses it once,
// cli/run_flags.hpp), and turned into the pipeline's options by pipeline_options()
// (engine/pipeline.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/part.hpp"
#include "engine/store/write_options.hpp"

namespace freehoi {

struct RunSettings {
  int threads = 0;                // worker threads; 0 = all cores
  bool progress = true;           // a progress line on stderr
  bool resume = false;            // continue the output store, skipping what it holds
  Part part;                      // only the entities of this part (part.hpp)
  std::size_t max_in_flight = 0;  // entities in memory at once; 0 = 4 x threads
  WriteOptions write;             // the output store's chunks and shards
  // The time stamped into Provenance, s since 1970; 0 = the run's start (or
  // SOURCE_DATE_EPOCH). `freehoi rerun` sets the original store's.
  std::int64_t provenance_time_s = 0;
  // The command that runs the graph and its settings (canonical JSON), for Provenance: filled
  // by the command table (cli/command.hpp), not a setting of its own.
  std::string command, command_settings;

  // threads, with 0 resolved to the machine's cores.
  int worker_threads() const;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("threads", s.threads, "worker threads; 0 = all cores");
    v("progress", s.progress, "a progress line on stderr");
    v("resume", s.resume, "continue the output store, skipping what it holds");
    v("part", s.part, "only this part's entities (--part I/N)");
    v("max_in_flight", s.max_in_flight, "entities in memory at once; 0 = 4 x threads");
    v("write", s.write, "the output store's chunks and shards");
    v("provenance_time_s", s.provenance_time_s, "s since 1970 in Provenance; 0 = now");
  }
};

// The default run settings of a graph that writes a clip store (write_options.hpp).
inline RunSettings clip_store_run_settings() {
  RunSettings run;
  run.write = clip_store_write_options();
  return run;
}

}  // namespace freehoi
