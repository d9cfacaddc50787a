#include "cli/command_line.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "cli/allocator.hpp"
#include "cli/command_table.hpp"

namespace freehoi {

namespace {

// The value of `--settings F` (or --settings=F) after the command's name, or "".
std::string settings_argument(int argc, char** argv, int from) {
  for (int i = from; i < argc; ++i) {
    if (std::strcmp(argv[i], "--") == 0) break;
    if (std::strcmp(argv[i], "--settings") == 0 && i + 1 < argc) return argv[i + 1];
    if (std::strncmp(argv[i], "--settings=", 11) == 0) return argv[i] + 11;
  }
  return "";
}

// True when the settings give `key` (a JSON pointer) a value that is not empty.
bool given_in(const nlohmann::json& settings, const std::string& key) {
  if (key.empty()) return false;
  const nlohmann::json::json_pointer at(key);
  if (!settings.contains(at)) return false;
  const auto& v = settings[at];
  return !(v.is_null() || (v.is_string() && v.get<std::string>().empty()) ||
           (v.is_array() && v.empty()));
}

}  // namespace

nlohmann::json recorded_settings(CommandSettings& s) {
  nlohmann::json j = s.to_json();
  if (!s.output_key().empty()) {
    const nlohmann::json::json_pointer out(s.output_key());
    j[out.parent_pointer()].erase(out.back());
  }
  if (j.contains("run"))
    for (const char* k :
         {"threads", "progress", "resume", "part", "max_in_flight", "provenance_time_s"})
      j["run"].erase(k);
  return j;
}

nlohmann::json read_settings_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SettingsError(path + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw SettingsError(path + ": not JSON: " + e.what());
  }
}

int run_command(Command& command) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keep stdout and stderr lines in order
  install_interrupt_handlers();
  try {
    if (CommandSettings* s = command.settings(); s && s->run()) {
      s->run()->command = command.name();
      s->run()->command_settings = recorded_settings(*s).dump();
      // One Provenance time for every store the command writes (demo writes five).
      if (s->run()->provenance_time_s == 0) s->run()->provenance_time_s = run_time_unix_s();
    }
    return command.run();
  } catch (const QueryError& e) {
    std::fprintf(stderr, "freehoi %s: bad --where expression: %s\n", command.name().c_str(),
                 e.what());
    return 2;
  } catch (const SettingsError& e) {
    std::fprintf(stderr, "freehoi %s: %s\n", command.name().c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "freehoi %s: %s\n", command.name().c_str(), e.what());
    return 1;
  }
}

int run_command_line(int argc, char** argv) {
  CLI::App app{
      "freehoi: build, store and use 3D hand-object interaction datasets.\n"
      "Stores are directories of HDF5 shards (docs/store-format.md). `freehoi COMMAND --help` "
      "for a command's flags; `freehoi settings COMMAND` for all its settings."};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", [] {
    return std::string("freehoi 0.1.0\nallocator: ") + allocator_in_use() +
           " (train and generate run on tcmalloc, the rest on glibc; FREEHOI_ALLOCATOR "
           "overrides: cli/allocator.hpp)";
  });
  std::vector<std::unique_ptr<Command>> commands = make_commands();
  std::vector<CLI::App*> subs;
  std::string settings_file;
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c->name(), c->help());
    // A settings file is read before the flags, so that a flag given on the line wins.
    if (CommandSettings* s = c->settings()) {
      for (int i = 1; i < argc; ++i) {
        if (argv[i] != c->name()) continue;
        const std::string file = settings_argument(argc, argv, i + 1);
        if (file.empty()) break;
        try {
          const nlohmann::json j = read_settings_file(file);
          s->from_json(j, file);
          c->settings_file_read(j);
        } catch (const SettingsError& e) {
          std::fprintf(stderr, "freehoi %s: %s\n", c->name().c_str(), e.what());
          return 2;
        }
        break;
      }
      sub->add_option("--settings", settings_file,
                      "JSON of the command's settings (`freehoi settings " + c->name() +
                          "` prints them all); read first, flags given win");
    }
    c->add_flags(*sub);
    subs.push_back(sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (!subs[i]->parsed()) continue;
    Command& c = *commands[i];
    const nlohmann::json settings = c.settings() ? c.settings()->to_json() : nlohmann::json();
    for (const Command::Required& r : c.required())
      if (r.flag->count() == 0 && !given_in(settings, r.key)) {
        std::fprintf(stderr,
                     "freehoi %s: %s is required%s\nRun with --help for more information.\n",
                     c.name().c_str(), r.flag->get_name().c_str(),
                     r.key.empty() ? "" : (" (or " + r.key.substr(1) + " in --settings)").c_str());
        return 2;
      }
    return run_command(c);
  }
  return 2;  // require_subcommand(1) makes this unreachable
}

}  // namespace freehoi
