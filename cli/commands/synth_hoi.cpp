// freehoi synth-hoi --objects STORE --out STORE: a TOUCH training set of scripted interactions.
#include "graphs/synth_hoi.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/run_flags.hpp"

namespace freehoi {
namespace {

class SynthHoi : public Command {
 public:
  std::string name() const override { return "synth-hoi"; }
  std::string help() const override {
    return "a TOUCH training set without licensed data: scripted interactions (poke, push, "
           "lift; randomised approach direction, finger, depth, roll, curl) on the objects of a "
           "store, refined with the physical losses, with contact maps, part contacts, SSC, the "
           "rule-based DSC and the 4:1 split. Scripted poses, not captured ones";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("--objects", o_.objects_store, "an import-meshes store"),
            "/objects_store");
    require(c.add_option("--out", o_.out_store, "output store (OUT.unsplit kept beside)"),
            "/out_store");
    c.add_option("--samples", o_.samples, "number of samples");
    c.add_option("--seed", o_.seed, "placement seed");
    c.add_option("--split-seed", o_.split.seed, "split seed");
    c.add_option("--hand", o_.hand, "hand model");
    c.add_option("--object-size-m", o_.object_size_m,
                 "longest side of each object, metres; 0: the store's sizes (synth-objects' are "
                 "real)");
    c.add_option("--iterations", o_.refinement.iterations, "refinement iterations at most");
    c.add_option("--max-pd-cm", o_.max_pd_cm, "refined samples deeper than this fail (cm)");
    add_run_flags(c, o_.run, kRunFlags | kResumeFlag | kPartFlag,
                  "continue OUT.unsplit (a larger --samples adds the rest), split again");
  }
  int run() override {
    const SynthHoiResult r = synth_hoi(o_);
    std::printf(
        "synth-hoi: %zu samples written to %s%s, %zu failed, %zu already there, %zu left to "
        "other parts%s\n",
        r.written, o_.out_store.c_str(), o_.run.part.whole() ? ".unsplit" : "", r.failed, r.skipped,
        r.other_parts, r.interrupted ? ", INTERRUPTED" : "");
    for (const auto& [why, n] : r.failures) std::printf("  failed in %s: %zu\n", why.c_str(), n);
    if (r.interrupted) return kExitInterrupted;
    std::printf(
        "\n| %zu plausible samples | PD mean (cm) | PD max (cm) | PV mean (cm^3) | in contact "
        "|\n|---|---:|---:|---:|---:|\n",
        r.refined.samples);
    for (const auto* row : {&r.placed, &r.refined})
      std::printf("| %s | %.3f | %.3f | %.3f | %.0f %% |\n",
                  row == &r.placed ? "placed" : "refined", row->pd_cm, row->max_pd_cm, row->pv_cm3,
                  100 * row->contact);
    if (!o_.run.part.whole()) {
      std::printf("\npart %s: freehoi merge the parts' stores, then freehoi split\n",
                  o_.run.part.to_string().c_str());
      return 0;
    }
    std::printf("\nsplit into %s: %zu train, %zu test (%zu labels, %zu pooled)\n",
                o_.out_store.c_str(), r.split.train, r.split.test, r.split.by_label.size(),
                r.split.pooled_labels);
    return 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  SynthHoiOptions o_;
  SettingsOf<SynthHoiOptions> settings_{o_, "/out_store"};
};

}  // namespace

std::unique_ptr<Command> make_synth_hoi_command() { return std::make_unique<SynthHoi>(); }

}  // namespace freehoi
