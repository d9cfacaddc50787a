// Which executable runs a command. Linking libtorch costs every process about 0.5 s of CPU
// before main (its static initialisers; 1.4 s under ASan), and only train and generate use
// it. So `freehoi` links no libtorch and runs those two in `freehoi-touch`, built beside it:
// the same commands and flags, linked with TOUCH (systems/touch). main chooses before parsing
// anything, so freehoi-touch sees the command line as it was given.
#pragma once

#include <string>
#include <string_view>

namespace freehoi {

// Whether this executable links libtorch: true in freehoi-touch, false in freehoi (defined in
// cli/with_libtorch.cpp and cli/without_libtorch.cpp).
bool has_libtorch();

// The commands that run libtorch: train and generate.
bool command_needs_libtorch(std::string_view command);

// The executable that runs `command`: "/proc/self/exe", or, for a libtorch command in
// freehoi, freehoi-touch in this executable's directory.
std::string program_for_command(std::string_view command);

// The path of freehoi-touch beside this executable.
std::string libtorch_program();

}  // namespace freehoi
