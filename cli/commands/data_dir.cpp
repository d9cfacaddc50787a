// freehoi data-dir: the data directory in use.
#include "graphs/data_dir.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"

namespace freehoi {
namespace {

class DataDir : public Command {
 public:
  std::string name() const override { return "data-dir"; }
  std::string help() const override {
    return "print the data directory in use: $FREEHOI_DATA_DIR, else ../share/freehoi beside "
           "the binary (an installed freehoi), else the source tree's data/";
  }
  void add_flags(CLI::App&) override {}
  int run() override {
    std::printf("%s\n", data_dir().c_str());
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> make_data_dir_command() { return std::make_unique<DataDir>(); }

}  // namespace freehoi
