// freehoi demo: the main job on the bundled open meshes (graphs/demo.hpp).
#include "graphs/demo.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/import_report.hpp"
#include "cli/print.hpp"
#include "cli/run_flags.hpp"
#include "graphs/inspect_store.hpp"

namespace freehoi {
namespace {

void print_physics(const char* what, const EvaluationReport& r) {
  std::printf("  %-34s PD %.3f cm, PV %.3f cm3, contact ratio %.3f (%zu samples)\n", what,
              r.overall.pd_cm, r.overall.pv_cm3, r.overall.contact_ratio, r.overall.samples);
}

class Demo : public Command {
 public:
  std::string name() const override { return "demo"; }
  std::string help() const override {
    return "the main job on the bundled open meshes: import them, place the built-in hand by "
           "script (poke, push, lift) and refine it with the physical losses, evaluate a noisy "
           "copy, render PNGs";
  }
  void add_flags(CLI::App& c) override {
    c.add_option("--data", o_.meshes_dir,
                 "mesh directory (\"\": open/meshes of the data directory)");
    c.add_option("--out", o_.store_dir,
                 "store directory (-hoi, -hoi-placed, -hoi-noisy, -png beside it)");
    add_import_flags(c, o_.load, o_.sample);
    add_run_flags(c, o_.run, kRunFlags | kInFlightFlag | kShardFlags | kDeflateFlag);
  }
  int run() override {
    const DemoResult r = run_demo(o_);
    if (int rc = report_import(r.import, r.objects)) return rc;
    std::printf("\n");
    print_store_summary(summarize_store(r.objects, true));
    std::printf(
        "\n%s: %zu samples (built-in WebXR hand placed by script: poke, push, lift), %zu failed\n",
        r.placed.c_str(), r.placed_result.written, r.placed_result.failed);
    std::printf("%s: the same refined with the physical losses (refine_hand), %zu failed\n",
                r.hoi.c_str(), r.hoi_result.failed);
    std::printf(
        "%s: %zu samples (the refined ones with +-0.15 rad pose and +-4 mm translation noise)\n",
        r.noisy.c_str(), r.noisy_result.written);
    if (r.interrupted) return kExitInterrupted;
    std::printf("\npenetration of the scripted samples (freehoi evaluate --pred S --gt S):\n");
    print_physics("scripted placement", r.placed_physics);
    print_physics("placement + refine_hand", r.refined_physics);
    std::printf(
        "\nfreehoi evaluate --pred %s --gt %s\n\n%s\nrendered %d samples and the hand parts to "
        "%s/\n",
        r.noisy.c_str(), r.hoi.c_str(), r.evaluation.markdown().c_str(), r.rendered, r.png.c_str());
    return r.evaluation.matched ? 0 : 1;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  DemoOptions o_;
  SettingsOf<DemoOptions> settings_{o_, "/store_dir"};
};

}  // namespace

std::unique_ptr<Command> make_demo_command() { return std::make_unique<Demo>(); }

}  // namespace freehoi
