// freehoi recovery STORE --clips DIR: a reconstruction against synth-clips' ground truth.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "graphs/synth_clips.hpp"

namespace freehoi {
namespace {

class RecoveryCommand : public Command {
 public:
  std::string name() const override { return "recovery"; }
  std::string help() const override {
    return "how well a reconstructed store recovers the ground truth of the synth-clips it was "
           "made from: elevation, camera rotation and translation, MPVPE, contact IoU, PD, PV";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", store_, "a store reconstruct or build-dataset wrote"));
    require(c.add_option("--clips", clips_, "the synth-clips directory"));
    c.add_option("--format", format_, "markdown or json")
        ->check(CLI::IsMember({"markdown", "json"}));
  }
  int run() override {
    const RecoveryTable t = recovery(store_, clips_);
    std::printf("%s\n", format_ == "json" ? t.json().dump(2).c_str() : t.markdown().c_str());
    return t.samples.empty() ? 1 : 0;
  }

 private:
  std::string store_, clips_, format_ = "markdown";
};

}  // namespace

std::unique_ptr<Command> make_recovery_command() { return std::make_unique<RecoveryCommand>(); }

}  // namespace freehoi
