// freehoi rerun STORE --out STORE2: the command a store's Provenance records, run again with
// the same settings (and the same Provenance time) into STORE2.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/allocator.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/command_table.hpp"
#include "cli/libtorch_process.hpp"
#include "graphs/inspect_store.hpp"

namespace freehoi {
namespace {

class Rerun : public Command {
 public:
  std::string name() const override { return "rerun"; }
  std::string help() const override {
    return "run again the command a store's Provenance records, with the same settings and "
           "Provenance time, into --out: the same inputs give the same store, byte for byte. "
           "Paths in the settings are as that command was given them (run from the same "
           "directory)";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", store_, "a store written by a freehoi command"));
    require(c.add_option("--out", out_, "the store to write (must not exist, or be empty)"));
    c.add_flag("--dry-run", dry_run_, "print the command and its settings, run nothing");
  }
  int run() override {
    const std::vector<RecordedRun> runs = recorded_runs(store_);
    if (runs.empty())
      throw std::runtime_error(store_ +
                               ": its Provenance records no command (written by a "
                               "freehoi older than rerun, or by code)");
    if (runs.size() > 1) {
      std::string all;
      for (const auto& r : runs)
        all += "\n  " + r.command + " (" + std::to_string(r.entities) + " entities)";
      throw std::runtime_error(store_ + " was written by " + std::to_string(runs.size()) +
                               " runs with different settings (resumed or merged):" + all +
                               "\nrerun replays one run");
    }
    const RecordedRun& r = runs[0];
    const auto cmd = make_command(r.command);
    if (!cmd || !cmd->settings() || cmd->settings()->output_key().empty())
      throw std::runtime_error(store_ + ": its command '" + r.command + "' cannot be rerun here");
    nlohmann::json settings = r.settings;  // recorded without the output and the run's how
    settings[nlohmann::json::json_pointer(cmd->settings()->output_key())] = out_;
    settings["run"]["provenance_time_s"] = r.time_unix_s;
    cmd->settings()->from_json(settings, store_ + "'s Provenance");
    if (!dry_run_ && command_needs_libtorch(r.command) &&
        !has_libtorch()) {  // freehoi-touch replays it
      std::string program = libtorch_program(), rerun = "rerun", dash_out = "--out";
      char* argv[] = {program.data(),  rerun.data(), store_.data(),
                      dash_out.data(), out_.data(),  nullptr};
      run_on_chosen_allocator(5, argv, program);  // does not return
    }
    std::printf("rerun: freehoi %s with the settings of %s (%zu entities), into %s\n",
                r.command.c_str(), store_.c_str(), r.entities, out_.c_str());
    if (dry_run_) {
      std::printf("%s\n", cmd->settings()->to_json().dump(2).c_str());
      return 0;
    }
    return run_command(*cmd);
  }

 private:
  std::string store_, out_;
  bool dry_run_ = false;
};

}  // namespace

std::unique_ptr<Command> make_rerun_command() { return std::make_unique<Rerun>(); }

}  // namespace freehoi
