// freehoi: the command-line front end. Each command is a file in cli/commands/, listed in
// cli/command_table.cpp; see README.md for the tour. The same main is freehoi-touch's
// (cli/libtorch_process.hpp).
#include "cli/allocator.hpp"
#include "cli/command_line.hpp"
#include "cli/libtorch_process.hpp"

int main(int argc, char** argv) {
  // train and generate: in freehoi-touch, on tcmalloc
  freehoi::run_on_chosen_allocator(argc, argv,
                                   freehoi::program_for_command(argc > 1 ? argv[1] : ""));
  return freehoi::run_command_line(argc, argv);
}
