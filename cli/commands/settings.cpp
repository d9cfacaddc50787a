// freehoi settings COMMAND [--describe]: a command's settings and their defaults.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "cli/command_table.hpp"

namespace freehoi {
namespace {

class Settings : public Command {
 public:
  std::string name() const override { return "settings"; }
  std::string help() const override {
    return "print a command's settings with their defaults, as the JSON `--settings F.json` "
           "reads (a file need hold only what it changes), or with --describe one line each: "
           "key, default, unit and meaning";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("COMMAND", command_, "a command that runs a graph (e.g. reconstruct)"));
    c.add_flag("--describe", describe_, "one line a setting: key, default, unit and meaning");
  }
  int run() override {
    const auto cmd = make_command(command_);
    CommandSettings* s = cmd ? cmd->settings() : nullptr;
    if (!s) {
      std::string with;
      for (const auto& c : make_commands())
        if (c->settings()) with += (with.empty() ? "" : ", ") + c->name();
      throw SettingsError("'" + command_ + "' has no settings; these do: " + with);
    }
    if (!describe_) {
      std::cout << s->to_json().dump(2) << "\n";
      return 0;
    }
    for (const SettingDescription& d : s->describe())
      std::printf("%-48s %-14s %s\n", d.path.c_str(), d.value.dump().c_str(), d.about.c_str());
    return 0;
  }

 private:
  std::string command_;
  bool describe_ = false;
};

}  // namespace

std::unique_ptr<Command> make_settings_command() { return std::make_unique<Settings>(); }

}  // namespace freehoi
