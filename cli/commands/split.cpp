// freehoi split STORE --out STORE: the 4:1 split per 7-bit label, with resampling weights.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/run_flags.hpp"
#include "graphs/split_store.hpp"

namespace freehoi {
namespace {

class SplitCommand : public Command {
 public:
  std::string name() const override { return "split"; }
  std::string help() const override {
    return "copy a store with the 4:1 train/test split per 7-bit part-contact label (rare "
           "labels pooled) and weights for resampling by unique label";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", o_.input_store, "input store (reconstructed)"), "/input_store");
    require(c.add_option("--out", o_.output_store, "output store"), "/output_store");
    c.add_option("--seed", o_.split.seed, "seed");
    c.add_option("--test-fraction", o_.split.test_fraction, "the test split's share");
    c.add_option("--min-category", o_.split.min_category, "labels with fewer samples are pooled");
    add_run_flags(c, o_.run, kRunFlags | kShardFlags);
  }
  int run() override {
    const SplitStoreResult r = split_store(o_);
    std::printf(
        "split: %zu train, %zu test, %zu failed samples copied without a split; %zu rare labels "
        "pooled\n\n",
        r.train, r.test, r.failed, r.pooled_labels);
    std::printf("| label7 | train | test |\n|---:|---:|---:|\n");
    for (const auto& [label, n] : r.by_label)
      std::printf("| %d | %zu | %zu |\n", label, n.first, n.second);
    return r.interrupted ? kExitInterrupted : 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  SplitStoreOptions o_;
  SettingsOf<SplitStoreOptions> settings_{o_, "/output_store"};
};

}  // namespace

std::unique_ptr<Command> make_split_command() { return std::make_unique<SplitCommand>(); }

}  // namespace freehoi
