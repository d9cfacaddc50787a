// freehoi reconstruct CONSTRUCT_STORE --out STORE: O2HOI pairs -> 3D hand-object samples.
#include "graphs/reconstruct.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/print.hpp"
#include "cli/run_flags.hpp"
#include "cli/stage_flags.hpp"

namespace freehoi {
namespace {

class Reconstruct : public Command {
 public:
  std::string name() const override { return "reconstruct"; }
  std::string help() const override {
    return "WildO2 3D stages on a construct store's O2HOI pairs: object mesh, elevation search, "
           "camera alignment, hand refinement, contact maps and part contacts. Built-in "
           "stand-ins: mesh-library retrieval (not InstantMesh), OpenPose-keypoint fit (not "
           "HaMeR), silhouette score (not CLIP)";
  }
  void add_flags(CLI::App& c) override {
    require(
        c.add_option("CONSTRUCT_STORE", o_.construct_store, "the store freehoi construct wrote"),
        "/construct_store");
    require(c.add_option("--out", o_.store_dir, "output store"), "/store_dir");
    add_reconstruct_flags(c, o_);
    add_run_flags(c, o_.run, kStoreFlags);
  }
  int run() override {
    const ReconstructResult r = reconstruct(o_);
    std::printf(
        "reconstruct: %zu samples read, %zu already in the output, %zu written, %zu "
        "reconstructed%s\n\n%s",
        r.read, r.skipped, r.written, r.reconstructed, r.interrupted ? ", INTERRUPTED" : "",
        r.report_table().c_str());
    print_duplicates(r.duplicates);
    return r.interrupted ? kExitInterrupted : 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  ReconstructOptions o_;
  SettingsOf<ReconstructOptions> settings_{o_, "/store_dir"};
};

}  // namespace

std::unique_ptr<Command> make_reconstruct_command() { return std::make_unique<Reconstruct>(); }

}  // namespace freehoi
