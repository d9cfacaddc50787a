// Scheduler figures (Google Benchmark): per-entity overhead of a no-op system over 1M entities
// in batch and streaming mode, and the 1 -> 2 thread scaling of a CPU-bound system.
// Provenance stamping is off: these measure the scheduler itself.
#include <benchmark/benchmark.h>

#include <cmath>

#include "engine/scheduler.hpp"

namespace freehoi {
namespace {

struct Value {
  double v = 0;
};
struct Result {
  double v = 0;
};

Registry& registry_of(std::size_t n) {
  static Registry r;
  static std::size_t made = 0;
  if (made != n) {
    r.clear();
    for (std::size_t i = 0; i < n; ++i) r.emplace(r.create(), Value{double(i)});
    made = n;
  }
  return r;
}

void BM_BatchNoop(benchmark::State& state) {
  const std::size_t n = 1'000'000;
  Registry& r = registry_of(n);
  Scheduler s;
  s.add(make_system("noop", [](const Value&) {}));
  RunOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.record_provenance = false;
  for (auto _ : state) s.run_batch(r, o);
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["ns_per_entity"] = benchmark::Counter(
      state.iterations() * n, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BatchNoop)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_BatchCpuBound(benchmark::State& state) {
  const std::size_t n = 20'000;
  Registry& r = registry_of(n);
  Scheduler s;
  s.add(make_system("work", [](const Value& v, Result& out) {
    double acc = v.v;
    for (int k = 0; k < 4000; ++k) acc = std::sin(acc) + 1.0001 * k;  // ~40 us
    out.v = acc;
  }));
  RunOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.record_provenance = false;
  for (auto _ : state) s.run_batch(r, o);
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_BatchCpuBound)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

class Counting final : public EntitySource {
 public:
  explicit Counting(std::size_t n) : n_(n) {}
  bool next(EntityRecord& out) override {
    if (i_ == n_) return false;
    out.set_id(i_++);
    out.emplace(Value{1});
    return true;
  }

 private:
  std::size_t n_, i_ = 0;
};
class Discard final : public EntitySink {
 public:
  void consume(EntityRecord&) override {}
};

void BM_StreamNoop(benchmark::State& state) {
  const std::size_t n = 1'000'000;
  Scheduler s;
  s.add(make_system("noop", [](const Value&) {}));
  RunOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.record_provenance = false;
  for (auto _ : state) {
    Counting src(n);
    Discard sink;
    s.run_streaming(src, sink, o);
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["ns_per_entity"] = benchmark::Counter(
      state.iterations() * n, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_StreamNoop)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace freehoi

BENCHMARK_MAIN();
