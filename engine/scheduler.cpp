#include "engine/scheduler.hpp"

#include <tbb/concurrent_queue.h>
#include <tbb/concurrent_vector.h>
#include <tbb/flow_graph.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <sstream>

#include "engine/declared_access.hpp"
#include "engine/failure.hpp"
#include "engine/provenance.hpp"

namespace freehoi {

namespace {

bool conflicts(const System& a, const System& b) {
  auto touches = [](const std::vector<const ComponentInfo*>& list, ComponentTypeId t) {
    for (const ComponentInfo* r : list)
      if (r->type == t) return true;
    return false;
  };
  for (const ComponentInfo* w : a.writes)
    if (touches(b.reads, w->type) || touches(b.optional_reads, w->type) ||
        touches(b.writes, w->type))
      return true;
  for (const auto* list : {&a.reads, &a.optional_reads})
    for (const ComponentInfo* r : *list)
      if (touches(b.writes, r->type)) return true;
  return false;
}

int thread_count(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

void stamp_provenance(ComponentAccess& e, const std::vector<System>& systems, std::uint64_t ran,
                      std::int64_t time_s, const RunOptions& options) {
  auto& p = e.emplace<Provenance>();
  for (std::size_t i = 0; i < systems.size(); ++i) {
    if (!(ran >> i & 1)) continue;
    const std::string text = systems[i].settings.dump();
    p.systems.push_back(systems[i].name);
    p.versions.push_back(systems[i].version);
    p.params_hash.push_back(entity_id_from_key(text));
    p.params.push_back(text);
  }
  p.time_unix_s = time_s;
  p.command = options.command;
  p.settings = options.command_settings;
}

// Runs system `sys` on one entity; on an exception fills *failure and returns false.
bool run_one(const System& sys, ComponentAccess& e, Failure* failure) {
  try {
#ifdef FREEHOI_CHECK_ACCESS
    DeclaredAccess checked(e, sys);
    sys.run(checked);
#else
    sys.run(e);
#endif
    return true;
  } catch (const ComponentError& ex) {
    *failure = Failure{sys.name, ex.component(), ex.message(), ex.category(), ex.detail().dump()};
  } catch (const std::exception& ex) {
    *failure = Failure{sys.name, "", ex.what(), "", "{}"};
  } catch (...) {
    *failure = Failure{sys.name, "", "unknown exception", "", "{}"};
  }
  return false;
}

bool has_reads(const System& sys, const ComponentAccess& e) {
  for (const ComponentInfo* r : sys.reads)
    if (!e.find(r->type)) return false;
  return true;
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
    for (const ComponentInfo* r : s.reads) reg.prepare(*r);
    for (const ComponentInfo* r : s.optional_reads) reg.prepare(*r);
    for (const ComponentInfo* w : s.writes) reg.prepare(*w);
  }
  Pool<Failure>& failures = reg.prepare<Failure>();
  reg.prepare<Provenance>();

  const std::vector<Slot> all = reg.slots();
  Slot capacity = 0;
  for (Slot s : all) capacity = std::max(capacity, s + 1);
  std::vector<std::atomic<std::uint64_t>> failed(capacity), ran(capacity);
  // Entities that come failed are passed through: every system sees them as failed upstream.
  for (Slot s : failures.dense()) failed[s].store(~std::uint64_t{0});
  std::vector<tbb::concurrent_vector<std::pair<Slot, Failure>>> errors(systems_.size());
  std::atomic<bool> stop{false};
  const std::size_t n_systems = systems_.size();

  auto run_system = [&](std::size_t i) {
    if (stop.load()) return;
    const System& sys = systems_[i];
    const std::uint64_t blocked = ancestors_[i] | (std::uint64_t{1} << i);
    // Candidates: entities with all reads, none of whose ancestors failed.
    std::vector<PoolBase*> reads;
    for (const ComponentInfo* r : sys.reads) reads.push_back(reg.pool(r->type));
    const std::vector<Slot>* base = &all;
    for (PoolBase* p : reads)
      if (base == &all || p->size() < base->size()) base = &p->dense();
    std::vector<Slot> slots;
    slots.reserve(base->size());
    for (Slot s : *base) {
      bool ok = (failed[s].load(std::memory_order_relaxed) & blocked) == 0;
      for (PoolBase* p : reads) ok = ok && p->contains(s);
      if (ok) slots.push_back(s);
    }
    // Sync point (this system's own write pools only): default-emplace its writes.
    for (const ComponentInfo* w : sys.writes) {
      PoolBase* p = reg.pool(w->type);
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
                        Failure failure;
                        for (std::size_t k = range.begin(); k != range.end(); ++k) {
                          const Slot s = slots[k];
                          RegistryAccess e(reg, s);
                          if (run_one(sys, e, &failure)) {
                            ran[s].fetch_or(std::uint64_t{1} << i, std::memory_order_relaxed);
                          } else {
                            failed[s].fetch_or(std::uint64_t{1} << i, std::memory_order_relaxed);
                            errors[i].emplace_back(s, std::move(failure));
                          }
                        }
                      });
    // Sync point: a failed entity keeps none of this system's writes.
    for (auto& [s, f] : errors[i])
      for (const ComponentInfo* w : sys.writes) reg.pool(w->type)->erase(s);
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
  for (std::size_t i = 0; i < n_systems; ++i) {
    for (auto& [s, f] : errors[i]) {
      const std::uint64_t mask = failed[s].load();
      if ((mask & ((std::uint64_t{1} << i) - 1)) != 0) continue;  // an earlier system failed
      failures.emplace(s, std::move(f));
      ++stats.failed;
    }
  }
  if (options.record_provenance && !stats.cancelled) {
    const std::int64_t t = options.time_unix_s ? options.time_unix_s : run_time_unix_s();
    for (Slot s : all) {
      const std::uint64_t r = ran[s].load();
      if (!r) continue;
      RegistryAccess e(reg, s);
      stamp_provenance(e, systems_, r, t, options);
    }
  }
  return stats;
}

namespace {

// One entity in flight and what happened to it so far. Systems running at the same time on
// it set their own bits and their own failure slot only.
struct Item {
  EntityRecord record;
  std::atomic<std::uint64_t> failed{0}, ran{0};
  std::vector<Failure> failures;  // by system index; meaningful where `failed` has the bit
};

// What travels through the graph: a few consecutive entities, so that the flow graph's
// per-message cost is shared (a no-op system costs ~0.1 us per entity instead of ~2 us).
struct Packet {
  std::uint64_t seq = 0;
  std::unique_ptr<Item[]> items;
  std::size_t count = 0;  // items[0..count) are in use
  // Per system with several parents: how many have not finished this packet yet; the last
  // entry counts the systems without children (the join before the sequencer).
  std::unique_ptr<std::atomic<int>[]> pending;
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
  const std::size_t n = systems_.size();
  RunStats stats;

  // Room in every record for each type a system touches, so that concurrent systems never
  // grow a record's table.
  ComponentTypeId types =
      std::max(component_info<Failure>().type, component_info<Provenance>().type);
  for (const System& s : systems_) {
    for (const ComponentInfo* c : s.reads) types = std::max(types, c->type);
    for (const ComponentInfo* c : s.optional_reads) types = std::max(types, c->type);
    for (const ComponentInfo* c : s.writes) types = std::max(types, c->type);
  }
  ++types;
  std::vector<std::size_t> sinks;  // systems without children
  for (std::size_t i = 0; i < n; ++i)
    if (children_[i].empty()) sinks.push_back(i);
  auto reset_gates = [&](Packet& p) {
    for (std::size_t i = 0; i < n; ++i) p.pending[i].store(static_cast<int>(parents_[i].size()));
    p.pending[n].store(static_cast<int>(sinks.size()));
  };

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
        p->items.reset(new Item[batch]);
        for (std::size_t k = 0; k < batch; ++k) p->items[k].failures.resize(n);
        p->pending.reset(new std::atomic<int>[n + 1]);
      }
      p->count = 0;
      while (p->count < batch) {
        Item& it = p->items[p->count];
        it.record.clear();
        it.record.set_id(kNullEntity);
        it.failed.store(0, std::memory_order_relaxed);
        it.ran.store(0, std::memory_order_relaxed);
        if (!source.next(it.record)) {
          exhausted = true;
          break;
        }
        it.record.reserve(types);
        if (it.record.find<Failure>())
          it.failed.store(~std::uint64_t{0}, std::memory_order_relaxed);
        ++p->count;
      }
      if (p->count == 0) {
        free_list.push(p);
        fc.stop();
        return nullptr;
      }
      p->seq = next_seq++;
      reset_gates(*p);
      return p;
    });
    limiter_node<Packet*> limiter(g, packets_in_flight);

    // One node per system, then the gates that wait for all of a system's parents.
    std::vector<std::unique_ptr<function_node<Packet*, Packet*>>> stages;
    for (std::size_t i = 0; i < n; ++i) {
      stages.push_back(
          std::make_unique<function_node<Packet*, Packet*>>(g, unlimited, [this, i](Packet* p) {
            const System& sys = systems_[i];
            // An ancestor failed, or the entity came failed (all bits set).
            const std::uint64_t blocked = ancestors_[i] | (std::uint64_t{1} << i);
            for (std::size_t k = 0; k < p->count; ++k) {
              Item& it = p->items[k];
              if (it.failed.load(std::memory_order_acquire) & blocked) continue;
              if (!has_reads(sys, it.record)) continue;
              if (run_one(sys, it.record, &it.failures[i])) {
                it.ran.fetch_or(std::uint64_t{1} << i, std::memory_order_relaxed);
              } else {
                for (const ComponentInfo* w : sys.writes) it.record.remove(w->type);
                it.failed.fetch_or(std::uint64_t{1} << i, std::memory_order_acq_rel);
              }
            }
            return p;
          }));
    }
    using Gate = multifunction_node<Packet*, std::tuple<Packet*>>;
    auto make_gate = [&](std::size_t slot) {
      return std::make_unique<Gate>(g, unlimited, [slot](Packet* p, Gate::output_ports_type& out) {
        if (p->pending[slot].fetch_sub(1, std::memory_order_acq_rel) == 1)
          std::get<0>(out).try_put(p);
      });
    };
    std::vector<std::unique_ptr<Gate>> gates;
    for (std::size_t j = 0; j < n; ++j) {
      if (parents_[j].empty()) {
        make_edge(limiter, *stages[j]);
      } else if (parents_[j].size() == 1) {
        make_edge(*stages[parents_[j][0]], *stages[j]);
      } else {
        gates.push_back(make_gate(j));
        for (std::size_t p : parents_[j]) make_edge(*stages[p], *gates.back());
        make_edge(output_port<0>(*gates.back()), *stages[j]);
      }
    }
    sequencer_node<Packet*> order(g, [](Packet* const& p) { return p->seq; });
    if (n == 0) {
      make_edge(limiter, order);
    } else if (sinks.size() == 1) {
      make_edge(*stages[sinks[0]], order);
    } else {
      gates.push_back(make_gate(n));
      for (std::size_t s : sinks) make_edge(*stages[s], *gates.back());
      make_edge(output_port<0>(*gates.back()), order);
    }

    function_node<Packet*, continue_msg> writer(g, serial, [&](Packet* p) {
      for (std::size_t k = 0; k < p->count; ++k) {
        Item& it = p->items[k];
        const bool came_failed = it.record.find<Failure>() != nullptr;
        const std::uint64_t failed = came_failed ? 0 : it.failed.load();
        if (failed) {
          const auto first = static_cast<std::size_t>(std::countr_zero(failed));
          it.record.emplace(std::move(it.failures[first]));
          ++stats.failed;
        }
        const std::uint64_t ran = it.ran.load();
        if (options.record_provenance && ran)
          stamp_provenance(it.record, systems_, ran, t, options);
        sink.consume(it.record);
        ++stats.entities;
        it.record.clear();
      }
      free_list.push(p);
      return continue_msg();
    });

    make_edge(src, limiter);
    make_edge(order, writer);
    make_edge(writer, limiter.decrementer());
    src.activate();
    g.wait_for_all();
  });
  return stats;
}

}  // namespace freehoi
