// Every freehoi command (one file each in cli/commands/), in the order --help lists them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cli/command.hpp"

namespace freehoi {

std::vector<std::unique_ptr<Command>> make_commands();
// The command of that name, or nullptr.
std::unique_ptr<Command> make_command(const std::string& name);

}  // namespace freehoi
