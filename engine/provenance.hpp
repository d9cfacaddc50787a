// Provenance: which systems, at which version and with which parameters, produced a sample,
// and which command with which settings ran them. Each system's settings are a JSON value
// (System::settings); they are stored as its canonical text (nlohmann's dump: keys sorted, no
// spaces), so equal settings give equal text and hash. The command's settings are the whole
// settings struct of the command (engine/settings.hpp) as the same canonical text: what
// `freehoi rerun` replays.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace freehoi {

struct Provenance {
  static constexpr const char* kName = "Provenance";
  static constexpr int kVersion = 2;  // 2: command and settings
  static constexpr int kOldestVersion = 1;

  std::vector<std::string> systems;        // in the order they were declared
  std::vector<std::string> versions;       // one per system
  std::vector<std::uint64_t> params_hash;  // FNV-1a of each system's settings text
  std::vector<std::string> params;         // each system's settings, canonical JSON text
  std::int64_t time_unix_s = 0;            // run start; SOURCE_DATE_EPOCH when set
  std::string command;                     // "" when not run by a command (a library call)
  std::string settings;                    // the command's settings, canonical JSON text

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("systems", s.systems, "");
    v("versions", s.versions, "");
    v("params_hash", s.params_hash, "");
    v("params", s.params, "json");
    v("time", s.time_unix_s, "s since 1970-01-01 UTC");
    v("command", s.command, "");
    v("settings", s.settings, "json");
  }
};

}  // namespace freehoi
