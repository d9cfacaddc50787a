// freehoi construct DIR --out STORE: SSv2-style clips -> O2HOI frame pairs (graphs/construct.hpp).
#include "graphs/construct.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/print.hpp"
#include "cli/run_flags.hpp"
#include "cli/stage_flags.hpp"

namespace freehoi {
namespace {

class Construct : public Command {
 public:
  std::string name() const override { return "construct"; }
  std::string help() const override {
    return "WildO2 front end: SSv2 clips -> six-step filter -> masks -> O2HOI frame pairs, into "
           "a store. Built-in stand-ins: GrabCut masks from the boxes (not SAM2), SIFT matches "
           "(not RoMa)";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("DIR", o_.input_dir,
                         "labels.json (SSv2), boxes.json (Something-Else), videos/, optional "
                         "masks/"),
            "/input_dir");
    require(c.add_option("--out", o_.store_dir, "store directory"), "/store_dir");
    add_construct_flags(c, o_);
    add_run_flags(c, o_.run, kStoreFlags, "continue a store: skip clips it already holds");
  }
  int run() override {
    const ConstructResult r = construct(o_);
    std::printf(
        "construct: %zu labelled clips, %zu already in the store, %zu written, %zu paired, %zu "
        "failed or filtered\n\n%s",
        r.labelled, r.skipped, r.written, r.paired, r.failed, r.filter_table().c_str());
    for (const auto& t : r.unknown_templates)
      std::printf("unknown template (no action group): %s\n", t.c_str());
    for (const auto& e : r.label_errors) std::printf("labels.json %s\n", e.c_str());
    print_duplicates(r.duplicates);
    std::printf(
        "\nwhy clips stopped: freehoi query %s --where status=failed --json; freehoi info %s\n",
        o_.store_dir.c_str(), o_.store_dir.c_str());
    return r.interrupted ? kExitInterrupted : 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  ConstructOptions o_;
  SettingsOf<ConstructOptions> settings_{o_, "/store_dir"};
};

}  // namespace

std::unique_ptr<Command> make_construct_command() { return std::make_unique<Construct>(); }

}  // namespace freehoi
