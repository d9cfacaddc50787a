// The task graph's parallelism (engine issue): a streaming graph of two independent CPU-bound
// systems (and a light third that joins them), on 1 and 2 threads, in two shapes:
//   entities  2000 light entities: data and task parallelism together
//   one       1 heavy entity: only the DAG can use the second core (its two systems must run
//             at the same time; there is no other entity to work on)
// beside the same graph with the two systems chained (each also writes a shared component, so
// the scheduler must order them): on "one" the chain cannot gain from a second thread.
// Prints one JSON line per run: {"shape", "graph", "threads", "seconds"}.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/scheduler.hpp"

namespace freehoi {
namespace {

struct Seed {
  int v = 0;
};
struct A {
  double v = 0;
};
struct B {
  double v = 0;
};
struct Shared {  // written by both systems in the chained graph
  double v = 0;
};
struct Joined {
  double v = 0;
};

double burn(int n, double x) {
  double acc = x;
  for (int k = 0; k < n; ++k) acc = std::sqrt(acc * acc + k);
  return acc;
}

class Source : public EntitySource {
 public:
  explicit Source(int n) : n_(n) {}
  bool next(EntityRecord& out) override {
    if (i_ == n_) return false;
    out.set_id(static_cast<EntityId>(i_));
    out.emplace(Seed{i_++});
    return true;
  }

 private:
  int n_, i_ = 0;
};

struct Sink : EntitySink {
  double sum = 0;
  void consume(EntityRecord& e) override { sum += e.find<Joined>() ? e.find<Joined>()->v : 0; }
};

double run(bool chained, int entities, int work, int threads, std::size_t batch) {
  Scheduler s;
  if (chained) {
    s.add(make_system(
        "a", [work](const Seed& z, A& a, Shared& sh) { a.v = burn(work, z.v), sh.v += 1; }));
    s.add(make_system(
        "b", [work](const Seed& z, B& b, Shared& sh) { b.v = burn(work, z.v + 1), sh.v += 1; }));
  } else {
    s.add(make_system("a", [work](const Seed& z, A& a) { a.v = burn(work, z.v); }));
    s.add(make_system("b", [work](const Seed& z, B& b) { b.v = burn(work, z.v + 1); }));
  }
  s.add(make_system("join", [](const A& a, const B& b, Joined& j) { j.v = a.v + b.v; }));
  Source src(entities);
  Sink sink;
  RunOptions o;
  o.threads = threads;
  o.batch = batch;
  o.record_provenance = false;
  const auto t0 = std::chrono::steady_clock::now();
  s.run_streaming(src, sink, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (sink.sum == 0) std::fprintf(stderr, "no results\n");
  return seconds;
}

}  // namespace
}  // namespace freehoi

int main(int argc, char** argv) {
  using freehoi::run;
  const double scale = argc > 1 ? std::atof(argv[1]) : 1.0;  // --quick passes 0.25
  struct Shape {
    const char* name;
    int entities, work;
    std::size_t batch;
  } shapes[] = {{"entities", 2000, static_cast<int>(20000 * scale), 8},
                {"one", 1, static_cast<int>(60000000 * scale), 1}};
  for (const Shape& sh : shapes)
    for (bool chained : {false, true})
      for (int threads : {1, 2}) {
        double best = 1e30;
        for (int rep = 0; rep < 3; ++rep)
          best = std::min(best, run(chained, sh.entities, sh.work, threads, sh.batch));
        std::printf("%s\n", nlohmann::json{{"shape", sh.name},
                                           {"graph", chained ? "chained" : "independent"},
                                           {"threads", threads},
                                           {"seconds", best}}
                                .dump()
                                .c_str());
        std::fflush(stdout);
      }
}
