// freehoi merge STORE... --out STORE: the parts of a --part I/N run as one store.
#include "graphs/merge.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"

namespace freehoi {
namespace {

class Merge : public Command {
 public:
  std::string name() const override { return "merge"; }
  std::string help() const override {
    return "one store from several (the parts of --part I/N runs): shards copied and "
           "renumbered, not rewritten; duplicate entity ids refused";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", o_.inputs, "input store directories"));
    require(c.add_option("--out", o_.output, "output store (must not exist, or be empty)"));
    c.add_flag("!--no-verify", o_.verify,
               "skip reading every row of the inputs (checksums) before merging");
  }
  int run() override {
    const MergeResult r = merge_parts(o_);
    std::printf("merge: %zu stores, %zu shards, %zu entities -> %s%s\n", r.stores, r.shards,
                r.entities, o_.output.c_str(), o_.verify ? " (inputs verified)" : "");
    return 0;
  }

 private:
  MergeOptions o_;
};

}  // namespace

std::unique_ptr<Command> make_merge_command() { return std::make_unique<Merge>(); }

}  // namespace freehoi
