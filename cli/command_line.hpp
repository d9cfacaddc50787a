// One command line run: `freehoi COMMAND [FLAGS]`, dispatched to the command table.
#pragma once

#include "cli/command.hpp"

namespace freehoi {

// Exit status: the command's own; 2 for a bad command line, a bad --settings file or a bad
// --where expression; 1 for any other error (its message on stderr, one line).
int run_command_line(int argc, char** argv);

// Runs a command whose settings are final: Provenance gets its name and settings, and its
// errors become the exit statuses above. (rerun runs the recorded command through it.)
int run_command(Command& command);

// What Provenance records of a command's settings: all but the path of the store it writes
// (rerun names it anew) and the run settings that do not change what is written (threads,
// progress, resume, part, max_in_flight, provenance_time_s). So one command run into two
// stores, on any thread count, resumed or in parts, records the same settings, and the stores
// hold the same entities.
nlohmann::json recorded_settings(CommandSettings& settings);

// The JSON of a settings file; throws SettingsError naming the file.
nlohmann::json read_settings_file(const std::string& path);

}  // namespace freehoi
