// freehoi synth-objects --out STORE --count N: parametric everyday objects into a store of
// objects (as import-meshes writes one).
#include "graphs/synth_objects.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/print.hpp"
#include "cli/run_flags.hpp"

namespace freehoi {
namespace {

class SynthObjects : public Command {
 public:
  std::string name() const override { return "synth-objects"; }
  std::string help() const override {
    return "make parametric everyday objects at real sizes (mug, cup, bottle, can, bowl, plate, "
           "box, book, phone, remote, ball, apple, banana, knife, spoon, spray_bottle) into a "
           "store of objects, the category as the object noun";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("--out", o_.store_dir, "store directory"), "/store_dir");
    c.add_option("--count", o_.count, "objects to make, the categories in turn")
        ->check(CLI::PositiveNumber);
    c.add_option("--categories", o_.categories, "comma-separated categories (default: all)")
        ->delimiter(',');
    c.add_option("--seed", o_.seed, "the shapes' seed (each object's key is mixed in)");
    c.add_option("--points", o_.sample.num_points, "N_O surface points per object");
    add_run_flags(c, o_.run, kStoreFlags | kDeflateFlag,
                  "continue a store: make only the objects it does not hold");
  }
  int run() override {
    const SynthObjectsResult r = synth_objects(o_);
    std::printf(
        "synth-objects: %zu objects, %zu already in the store, %zu written (%zu failed)%s\n",
        r.made, r.skipped, r.written, r.failed, r.interrupted ? ", INTERRUPTED" : "");
    return r.interrupted ? report_interrupted(o_.store_dir) : 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  SynthObjectsOptions o_;
  SettingsOf<SynthObjectsOptions> settings_{o_, "/store_dir"};
};

}  // namespace

std::unique_ptr<Command> make_synth_objects_command() { return std::make_unique<SynthObjects>(); }

}  // namespace freehoi
