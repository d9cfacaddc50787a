// Step pipelines: systems that run once per step of a loop rather than once per entity, such as
// a training run's data system (collates step k's mini-batch), step system (trains on it) and
// checkpoint system (saves the model every K steps). As with the scheduler (scheduler.hpp), the
// graph comes from what the systems declare, and it is built apart from running it.
//
// Declarations. Each system names the shared state it reads and writes ("model", "optimizer",
// "curve": any names). What a system hands to the next system of the same step (the batch)
// lives in the step's slot, a value of the user's type `Slot` made fresh for every step; it is
// not shared state.
//
// Stages (plan_step_stages). Systems keep the order they were added in. A system that touches
// shared state in common with an earlier stage, one of the two writing it, joins that stage,
// and so do all the stages after it: the system of step k must finish before that stage starts
// step k + 1. Otherwise it starts a stage of its own. A stage whose systems write no shared
// state is parallel (several steps at once); the others are serial, in step order.
//
// Running (StepPipeline::run). A oneTBB parallel_pipeline over steps [first, last): at most
// `in_flight` steps are alive at once, each stage works on its own step, so step k + 1's data
// system runs while step k trains. A system's exception ends the run: no new step starts, and
// run() rethrows it once the steps under way have stopped. Results follow only from the steps'
// order, which serial stages keep, not from the thread count.
#pragma once

#include <tbb/parallel_pipeline.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace freehoi {

struct StepSystemDecl {
  std::string name;
  std::vector<std::string> reads, writes;  // shared state
};

struct StepStage {
  std::vector<std::size_t> systems;  // indices into the declarations, in order
  bool parallel = false;             // no system of it writes shared state
};

// The stages for these declarations (the rules above).
std::vector<StepStage> plan_step_stages(const std::vector<StepSystemDecl>& systems);

template <class Slot>
class StepPipeline {
 public:
  // run(step, slot): step is the loop's step number; slot is this step's, shared by the
  // systems of the step in their order. Runs on any thread; must not touch shared state it did
  // not declare.
  using Run = std::function<void(std::int64_t step, Slot& slot)>;

  void add(std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
           Run run) {
    decls_.push_back({std::move(name), std::move(reads), std::move(writes)});
    runs_.push_back(std::move(run));
  }

  const std::vector<StepSystemDecl>& systems() const { return decls_; }
  std::vector<StepStage> stages() const { return plan_step_stages(decls_); }

  // Runs steps first .. last - 1 (in_flight >= 1). `stop`, when given, is asked before each
  // step starts, in step order; true ends the run there (the steps started still finish).
  // Returns the number of steps started.
  std::int64_t run(std::int64_t first, std::int64_t last, std::size_t in_flight,
                   const std::function<bool(std::int64_t)>& stop = {}) const {
    if (in_flight == 0) in_flight = 1;
    const std::vector<StepStage> plan = stages();
    std::int64_t next = first;
    struct Step {
      std::int64_t k;
      Slot slot;
    };
    // The steps alive, owned here: a cancelled pipeline drops the pointers it holds, and
    // these are freed when run() returns or throws.
    std::mutex alive_mutex;
    std::map<std::int64_t, std::unique_ptr<Step>> alive;
    auto source = tbb::make_filter<void, Step*>(
        tbb::filter_mode::serial_in_order, [&](tbb::flow_control& fc) -> Step* {
          if (next >= last || (stop && stop(next))) {
            fc.stop();
            return nullptr;
          }
          auto s = std::make_unique<Step>(Step{next, Slot{}});
          Step* raw = s.get();
          std::lock_guard<std::mutex> lock(alive_mutex);
          alive.emplace(next++, std::move(s));
          return raw;
        });
    tbb::filter<void, Step*> chain = source;
    for (const StepStage& stage : plan) {
      auto body = [this, systems = stage.systems](Step* s) -> Step* {
        for (std::size_t i : systems) runs_[i](s->k, s->slot);
        return s;
      };
      chain =
          chain & tbb::make_filter<Step*, Step*>(stage.parallel ? tbb::filter_mode::parallel
                                                                : tbb::filter_mode::serial_in_order,
                                                 body);
    }
    auto sink = tbb::make_filter<Step*, void>(tbb::filter_mode::serial_in_order, [&](Step* s) {
      std::unique_ptr<Step> done;  // destroyed outside the lock
      std::lock_guard<std::mutex> lock(alive_mutex);
      done = std::move(alive.at(s->k));
      alive.erase(s->k);
    });
    tbb::parallel_pipeline(in_flight, chain & sink);
    return next - first;
  }

 private:
  std::vector<StepSystemDecl> decls_;
  std::vector<Run> runs_;
};

}  // namespace freehoi
