// freehoi show STORE --id ID: one entity's components as JSON.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/command.hpp"
#include "graphs/inspect_store.hpp"

namespace freehoi {
namespace {

class Show : public Command {
 public:
  std::string name() const override { return "show"; }
  std::string help() const override { return "print one entity's components as JSON"; }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", store_, "store directory"));
    require(c.add_option("--id", id_, "entity id"));
    c.add_flag("--full", full_, "print whole arrays (default: row count and first rows)");
  }
  int run() override {
    std::cout << entity_json(store_, id_, full_).dump(2) << "\n";
    return 0;
  }

 private:
  std::string store_;
  EntityId id_ = 0;
  bool full_ = false;
};

}  // namespace

std::unique_ptr<Command> make_show_command() { return std::make_unique<Show>(); }

}  // namespace freehoi
