// freehoi build-dataset DIR --out STORE: construct + reconstruct in one graph, then the split.
#include "graphs/build_dataset.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/print.hpp"
#include "cli/run_flags.hpp"
#include "cli/stage_flags.hpp"

namespace freehoi {
namespace {

class BuildDataset : public Command {
 public:
  std::string name() const override { return "build-dataset"; }
  std::string help() const override {
    return "clips -> WildO2-style dataset in one streaming graph (construct + reconstruct), "
           "then the split; the same stand-ins as construct and reconstruct";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("DIR", o_.input_dir, "as construct's DIR"), "/input_dir");
    require(c.add_option("--out", o_.store_dir, "the dataset store (STORE.unsplit kept beside)"),
            "/store_dir");
    add_construct_flags(c, o_.construct);
    add_reconstruct_flags(c, o_.reconstruct);
    c.add_option("--seed", o_.split.seed, "split seed");
    add_run_flags(c, o_.run, kStoreFlags, "continue STORE.unsplit, then split again");
  }
  int run() override {
    const BuildDatasetResult r = build_dataset(o_);
    std::printf("build-dataset: %zu labelled clips, %zu paired, %zu reconstructed%s\n\n%s\n%s",
                r.construct.labelled, r.construct.paired, r.reconstruct.reconstructed,
                r.construct.interrupted ? ", INTERRUPTED" : "", r.construct.filter_table().c_str(),
                r.reconstruct.report_table().c_str());
    if (r.construct.interrupted) return kExitInterrupted;
    std::printf("\nsplit into %s: %zu train, %zu test\n", o_.store_dir.c_str(), r.split.train,
                r.split.test);
    std::printf(
        "peak resident memory: %.0f MiB after the streaming graph, %.0f MiB with the split\n",
        r.streaming_peak_bytes / 1048576.0, r.peak_bytes / 1048576.0);
    print_duplicates(r.construct.duplicates);
    return 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  BuildDatasetOptions o_;
  SettingsOf<BuildDatasetOptions> settings_{o_, "/store_dir"};
};

}  // namespace

std::unique_ptr<Command> make_build_dataset_command() { return std::make_unique<BuildDataset>(); }

}  // namespace freehoi
