#include "engine/scheduler.hpp"

#include <tbb/concurrent_queue.h>
#include <tbb/concurrent_vector.h>
#include <tbb/flow_graph.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <sstream>

#include "components/failure.hpp"
#include "components/provenance.hpp"
#include "components/source_file.hpp"

namespace freehoi {

namespace {

bool conflicts(const System& a, const System& b) {
  auto touches = [](const std::vector<ComponentRef>& list, ComponentTypeId t) {
    for (const auto& r : list)
      if (r.type == t) return true;
    return false;
  };
  for (const auto& w : a.writes)
    if (touches(b.reads, w.type) || touches(b.writes, w.type)) return true;
  for (const auto& r : a.reads)
    if (touches(b.writes, r.type)) return true;
  return false;
}

int thread_count(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

std::string describe(const ComponentAccess& e) {
  std::string s = "entity " + std::to_string(e.id());
  if (const auto* src = e.find<SourceFile>(); src && !src->key.empty()) s += " (" + src->key + ")";
  return s;
}

std::string failure_message(const ComponentAccess& e, const System& sys, const char* what) {
  return describe(e) + ": " + sys.name + ": " + what;
}

void stamp_provenance(ComponentAccess& e, const std::vector<System>& systems, std::uint64_t ran,
                      std::int64_t time_s) {
  static const ComponentRef ref = component_ref<Provenance>();
  auto& p = *static_cast<Provenance*>(e.emplace(ref));
  for (std::size_t i = 0; i < systems.size(); ++i) {
    if (!(ran >> i & 1)) continue;
    p.systems.push_back(systems[i].name);
    p.versions.push_back(systems[i].version);
    p.params_hash.push_back(entity_id_from_key(systems[i].settings_json));
    p.params.push_back(systems[i].settings_json);
  }
  p.time_unix_s = time_s;
}

// Runs system `sys` on one entity; on an exception removes its writes and returns the message.
bool run_one(const System& sys, ComponentAccess& e, std::string* error) {
  try {
    sys.run(e);
    return true;
  } catch (const std::exception& ex) {
    *error = failure_message(e, sys, ex.what());
  } catch (...) {
    *error = failure_message(e, sys, "unknown exception");
  }
  return false;
}

}  // namespace

std::int64_t run_time_unix_s() {
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) return std::atoll(epoch);
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::size_t Scheduler::add(System system) {
  if (systems_.size() == 64) throw std::length_error("at most 64 systems per scheduler");
  const std::size_t j = systems_.size();
  parents_.emplace_back();
  children_.emplace_back();
  ancestors_.push_back(0);
  for (std::size_t i = 0; i < j; ++i) {
    if (!conflicts(systems_[i], system) && !conflicts(system, systems_[i])) continue;
    ancestors_[j] |= ancestors_[i] | (std::uint64_t{1} << i);
  }
  // Keep only direct edges (no parent that is already an ancestor of another parent).
  for (std::size_t i = 0; i < j; ++i) {
    if (!(ancestors_[j] >> i & 1)) continue;
    bool implied = false;
    for (std::size_t k = i + 1; k < j && !implied; ++k)
      implied = (ancestors_[j] >> k & 1) && (ancestors_[k] >> i & 1);
    if (!implied) {
      parents_[j].push_back(i);
      children_[i].push_back(j);
    }
  }
  systems_.push_back(std::move(system));
  return j;
}

std::string Scheduler::to_dot() const {
  std::ostringstream os;
  os << "digraph systems {\n";
  for (std::size_t i = 0; i < systems_.size(); ++i) {
    os << "  s" << i << " [label=\"" << systems_[i].name << "\"];\n";
    for (std::size_t p : parents_[i]) os << "  s" << p << " -> s" << i << ";\n";
  }
  os << "}\n";
  return os.str();
}

RunStats Scheduler::run_batch(Registry& reg, const RunOptions& options) {
  // Sync point: every pool any system touches exists before anything runs in parallel.
  for (const System& s : systems_) {
    for (const auto& r : s.reads) reg.prepare(r.type, r.make_pool);
    for (const auto& w : s.writes) reg.prepare(w.type, w.make_pool);
  }
  reg.prepare<Failure>();
  reg.prepare<Provenance>();

  const std::vector<Slot> all = reg.slots();
  Slot capacity = 0;
  for (Slot s : all) capacity = std::max(capacity, s + 1);
  std::vector<std::atomic<std::uint64_t>> failed(capacity), ran(capacity);
  std::vector<tbb::concurrent_vector<std::pair<Slot, std::string>>> errors(systems_.size());
  std::atomic<bool> stop{false};
  const std::size_t n_systems = systems_.size();

  auto run_system = [&](std::size_t i) {
    if (stop.load()) return;
    const System& sys = systems_[i];
    // Candidates: entities with all reads, none of whose ancestors failed.
    std::vector<PoolBase*> reads;
    for (const auto& r : sys.reads) reads.push_back(reg.pool(r.type));
    const std::vector<Slot>* base = &all;
    for (PoolBase* p : reads)
      if (base == &all || p->size() < base->size()) base = &p->dense();
    std::vector<Slot> slots;
    slots.reserve(base->size());
    for (Slot s : *base) {
      bool ok = (failed[s].load(std::memory_order_relaxed) & ancestors_[i]) == 0;
      for (PoolBase* p : reads) ok = ok && p->contains(s);
      if (ok) slots.push_back(s);
    }
    // Sync point (this system's own write pools only): default-emplace its writes.
    for (const auto& w : sys.writes) {
      PoolBase* p = reg.pool(w.type);
      for (Slot s : slots)
        if (!p->contains(s)) p->emplace_default(s);
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slots.size()),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        if (stop.load(std::memory_order_relaxed)) return;
                        if (options.should_stop && options.should_stop()) {
                          stop.store(true);
                          return;
                        }
                        std::string error;
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          const Slot s = slots[k];
                          RegistryAccess e(reg, s);
                          if (run_one(sys, e, &error)) {
                            ran[s].fetch_or(std::uint64_t{1} << i, std::memory_order_relaxed);
                          } else {
                            failed[s].fetch_or(std::uint64_t{1} << i, std::memory_order_relaxed);
                            errors[i].emplace_back(s, std::move(error));
                          }
                        }
                      });
    // Sync point: a failed entity keeps none of this system's writes.
    for (auto& [s, msg] : errors[i])
      for (const auto& w : sys.writes) reg.pool(w.type)->erase(s);
  };

  tbb::task_arena arena(thread_count(options.threads));
  arena.execute([&] {
    tbb::flow::graph g;
    tbb::flow::broadcast_node<tbb::flow::continue_msg> start(g);
    std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
    for (std::size_t i = 0; i < n_systems; ++i)
      nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
          g, [&, i](const tbb::flow::continue_msg&) { run_system(i); }));
    for (std::size_t i = 0; i < n_systems; ++i) {
      if (parents_[i].empty()) tbb::flow::make_edge(start, *nodes[i]);
      for (std::size_t c : children_[i]) tbb::flow::make_edge(*nodes[i], *nodes[c]);
    }
    start.try_put(tbb::flow::continue_msg());
    g.wait_for_all();
  });

  // Final sync point: Failure and Provenance. The reported failure is that of the earliest
  // system (in the order added), so the result does not depend on timing.
  RunStats stats;
  stats.entities = all.size();
  stats.cancelled = stop.load();
  Pool<Failure>& failures = *reg.pool<Failure>();
  for (std::size_t i = 0; i < n_systems; ++i) {
    for (auto& [s, msg] : errors[i]) {
      const std::uint64_t mask = failed[s].load();
      if ((mask & ((std::uint64_t{1} << i) - 1)) != 0) continue;  // an earlier system failed
      failures.emplace(s, Failure{systems_[i].name, msg});
    }
  }
  for (Slot s : all) stats.failed += failed[s].load() != 0;
  if (options.record_provenance && !stats.cancelled) {
    const std::int64_t t = options.time_unix_s ? options.time_unix_s : run_time_unix_s();
    for (Slot s : all) {
      if (!ran[s].load()) continue;
      RegistryAccess e(reg, s);
      stamp_provenance(e, systems_, ran[s].load(), t);
    }
  }
  return stats;
}

namespace {

// One entity in flight and what happened to it so far.
struct Item {
  EntityRecord record;
  std::uint64_t failed = 0, ran = 0;
  std::size_t first_failure = 0;
  std::string message;
};

// What travels through the graph: a few consecutive entities, so that the flow graph's
// per-message cost is shared (a no-op system costs ~0.1 us per entity instead of ~2 us).
struct Packet {
  std::uint64_t seq = 0;
  std::vector<Item> items;
  std::size_t count = 0;  // items[0..count) are in use
};

}  // namespace

RunStats Scheduler::run_streaming(EntitySource& source, EntitySink& sink,
                                  const RunOptions& options) {
  const int threads = thread_count(options.threads);
  const std::size_t batch = std::max<std::size_t>(1, options.batch);
  const std::size_t in_flight =
      options.max_in_flight ? options.max_in_flight : static_cast<std::size_t>(4 * threads) * batch;
  // The limiter counts packets; a packet holds up to `batch` entities.
  const std::size_t packets_in_flight = std::max<std::size_t>(1, in_flight / batch);
  const std::int64_t t = options.time_unix_s ? options.time_unix_s : run_time_unix_s();
  RunStats stats;

  // Packets are recycled through a free list: the source (serial) allocates only when the
  // list is empty, so at most packets_in_flight + a few packets ever exist.
  std::deque<std::unique_ptr<Packet>> owned;
  tbb::concurrent_queue<Packet*> free_list;
  std::uint64_t next_seq = 0;
  bool exhausted = false;

  tbb::task_arena arena(threads);
  arena.execute([&] {
    using namespace tbb::flow;
    graph g;
    input_node<Packet*> src(g, [&](tbb::flow_control& fc) -> Packet* {
      if (exhausted || (options.should_stop && options.should_stop())) {
        if (!exhausted) stats.cancelled = true;
        fc.stop();
        return nullptr;
      }
      Packet* p = nullptr;
      if (!free_list.try_pop(p)) {
        owned.push_back(std::make_unique<Packet>());
        p = owned.back().get();
        p->items.resize(batch);
      }
      p->count = 0;
      while (p->count < batch) {
        Item& it = p->items[p->count];
        it.record.clear();
        it.record.set_id(kNullEntity);
        it.failed = it.ran = 0;
        it.message.clear();
        if (!source.next(it.record)) {
          exhausted = true;
          break;
        }
        ++p->count;
      }
      if (p->count == 0) {
        free_list.push(p);
        fc.stop();
        return nullptr;
      }
      p->seq = next_seq++;
      return p;
    });
    limiter_node<Packet*> limiter(g, packets_in_flight);
    std::vector<std::unique_ptr<function_node<Packet*, Packet*>>> stages;
    for (std::size_t i = 0; i < systems_.size(); ++i) {
      stages.push_back(std::make_unique<function_node<Packet*, Packet*>>(
          g, unlimited, [this, i](Packet* p) {
            const System& sys = systems_[i];
            for (std::size_t k = 0; k < p->count; ++k) {
              Item& it = p->items[k];
              if (it.failed & ancestors_[i]) continue;
              bool has_reads = true;
              for (const auto& r : sys.reads) has_reads = has_reads && it.record.find(r.type);
              if (!has_reads) continue;
              std::string error;
              if (run_one(sys, it.record, &error)) {
                it.ran |= std::uint64_t{1} << i;
              } else {
                for (const auto& w : sys.writes) it.record.remove(w.type);
                if (!it.failed || i < it.first_failure) {
                  it.first_failure = i;
                  it.message = std::move(error);
                }
                it.failed |= std::uint64_t{1} << i;
              }
            }
            return p;
          }));
    }
    sequencer_node<Packet*> order(g, [](Packet* const& p) { return p->seq; });
    function_node<Packet*, continue_msg> writer(g, serial, [&](Packet* p) {
      for (std::size_t k = 0; k < p->count; ++k) {
        Item& it = p->items[k];
        if (it.failed) {
          it.record.emplace(Failure{systems_[it.first_failure].name, it.message});
          ++stats.failed;
        }
        if (options.record_provenance && it.ran) stamp_provenance(it.record, systems_, it.ran, t);
        sink.consume(it.record);
        ++stats.entities;
        it.record.clear();
      }
      free_list.push(p);
      return continue_msg();
    });

    make_edge(src, limiter);
    if (stages.empty()) {
      make_edge(limiter, order);
    } else {
      make_edge(limiter, *stages.front());
      for (std::size_t i = 1; i < stages.size(); ++i) make_edge(*stages[i - 1], *stages[i]);
      make_edge(*stages.back(), order);
    }
    make_edge(order, writer);
    make_edge(writer, limiter.decrementer());
    src.activate();
    g.wait_for_all();
  });
  return stats;
}

}  // namespace freehoi
