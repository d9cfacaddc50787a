// The scheduler: derives a dependency graph from the systems' reads and writes and runs it on a
// oneTBB flow graph, in one of two modes.
//
// Graph: systems keep the order they were added in. A later system depends on an earlier one
// when they touch a common component and at least one of them writes it (write-write,
// write-read, read-write). Systems without such a conflict run concurrently, in both modes.
//
// Batch mode (run_batch): all entities are in a Registry; each system is a continue_node that
// runs data-parallel over the entities that have its reads. Structural edits (default-emplacing
// a system's writes, removing a failed entity's writes, adding Failure and Provenance) happen
// only at sync points: before and after each system's parallel loop, on pools no concurrent
// system touches, and after the whole graph. Use it for whole-set work: the registry holds
// every entity at once.
//
// Streaming mode (run_streaming): entities come one at a time from an EntitySource, a few at a
// time (`batch`) per message, with at most `max_in_flight` entities alive. Each system is a
// function_node; a message goes from the source to every system without parents, and a system
// with several parents starts on it once all of them have finished it (a gate counts them), so
// independent systems work on the same entities at the same time. When every last system has
// finished a message, a sequencer_node puts messages back in source order before one serial
// EntitySink (the store writer). Memory is bounded by max_in_flight (and the store's shard
// buffers), not by the entity count.
//
// Failures: an exception thrown by a system for one entity becomes a Failure on that entity
// (system, component, message, category and detail from a ComponentError); the system's writes
// for it are removed, systems downstream of it skip the entity, everything else still runs.
// When several systems fail, the Failure is the earliest one's (in the order added). An entity
// that arrives with a Failure (from a source, or read from a store) is passed through: no
// system runs on it. Results do not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/entity_record.hpp"
#include "engine/registry.hpp"
#include "engine/system.hpp"

namespace freehoi {

// Produces the entities of a streaming run, one per call, from one thread at a time.
class EntitySource {
 public:
  virtual ~EntitySource() = default;
  // Fills `out` (id and initial components); returns false when there are no more.
  virtual bool next(EntityRecord& out) = 0;
  // Total count if known in advance (for progress), else -1.
  virtual std::int64_t size_hint() const { return -1; }
};

// Receives finished entities in source order, from one thread at a time.
class EntitySink {
 public:
  virtual ~EntitySink() = default;
  virtual void consume(EntityRecord& entity) = 0;
};

struct RunOptions {
  int threads = 0;  // 0 = all cores
  // Streaming only: entities alive in the graph at once (0 = 4 x threads x batch), and how
  // many consecutive entities travel together as one flow-graph message.
  std::size_t max_in_flight = 0;
  std::size_t batch = 8;
  // Polled between entities; returning true stops the run (streaming: drains cleanly).
  std::function<bool()> should_stop;
  bool record_provenance = true;
  std::int64_t time_unix_s = 0;  // stamped into Provenance; 0 = now (or SOURCE_DATE_EPOCH)
  // The command that runs the graph and its settings (canonical JSON text), stamped into
  // Provenance; empty for a graph run from code.
  std::string command, command_settings;
};

struct RunStats {
  std::size_t entities = 0;  // entities that went through the graph
  std::size_t failed = 0;    // of those, failed in this run (not counting those that came failed)
  bool cancelled = false;
};

class Scheduler {
 public:
  // Adds a system; returns its index. At most 64 systems.
  std::size_t add(System system);
  const std::vector<System>& systems() const { return systems_; }

  // Direct dependencies of system i (indices of earlier systems).
  const std::vector<std::size_t>& parents(std::size_t i) const { return parents_[i]; }
  // True when system j must wait for system i (directly or transitively).
  bool depends_on(std::size_t j, std::size_t i) const { return (ancestors_[j] >> i) & 1; }
  // Graphviz text of the dependency graph.
  std::string to_dot() const;

  // The registry must not be touched by anyone else while this runs.
  RunStats run_batch(Registry& registry, const RunOptions& options = {});
  // Source and sink are called from one thread at a time (not always the same one).
  RunStats run_streaming(EntitySource& source, EntitySink& sink, const RunOptions& options = {});

 private:
  std::vector<System> systems_;
  std::vector<std::vector<std::size_t>> parents_, children_;
  std::vector<std::uint64_t> ancestors_;  // bit i set = system i is an ancestor
};

// The Provenance time stamp of a run: SOURCE_DATE_EPOCH when set (reproducible builds'
// convention, used by the determinism tests), else the current time.
std::int64_t run_time_unix_s();

}  // namespace freehoi
