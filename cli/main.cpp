// freehoi: the command-line front end. Each command is a file in cli/commands/, listed in
// cli/command_table.cpp; see README.md for the tour.
#include "cli/allocator.hpp"
#include "cli/command_line.hpp"

int main(int argc, char** argv) {
  freehoi::run_on_chosen_allocator(argc, argv);  // train and generate: again, on tcmalloc
  return freehoi::run_command_line(argc, argv);
}
