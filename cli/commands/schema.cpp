// freehoi schema: every component's schema as JSON.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/command.hpp"
#include "graphs/inspect_store.hpp"

namespace freehoi {
namespace {

class Schema : public Command {
 public:
  std::string name() const override { return "schema"; }
  std::string help() const override { return "print every component's schema as JSON"; }
  void add_flags(CLI::App&) override {}
  int run() override {
    std::cout << schemas_json().dump(2) << "\n";
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> make_schema_command() { return std::make_unique<Schema>(); }

}  // namespace freehoi
