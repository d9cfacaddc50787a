// One freehoi command: its name, its help, its flags and what it runs. Each command is a file
// in cli/commands/ and a line in cli/command_table.cpp; main() only dispatches.
//
// A command that runs a graph keeps everything it does in its graph's options struct, a
// settings struct (engine/settings.hpp) exposed through settings(). The table then gives it,
// with no code of its own:
//   --settings F.json   F read into the struct before the flags (a flag given wins);
//   freehoi settings COMMAND [--describe]   the defaults;
//   Provenance          the command and its final settings, stamped on every entity written;
//   freehoi rerun STORE --out STORE2        those settings run again into STORE2.
// Its flags bind to the struct's fields, so each default is the struct's, written once.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "graphs/command_support.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace freehoi {

inline constexpr int kExitInterrupted = 130;

// A command's settings struct, seen without its type.
class CommandSettings {
 public:
  virtual ~CommandSettings() = default;
  virtual nlohmann::json to_json() const = 0;
  // Throws SettingsError naming the key at fault; `where` names the file.
  virtual void from_json(const nlohmann::json& json, const std::string& where) = 0;
  virtual std::vector<SettingDescription> describe() const = 0;
  // Where Provenance's command and settings are filled in before the run; nullptr for a
  // command that writes no store.
  virtual RunSettings* run() = 0;
  // The key of the store the command writes (rerun points it at --out); "" for none.
  virtual const std::string& output_key() const = 0;
};

template <class Options>
class SettingsOf final : public CommandSettings {
 public:
  SettingsOf(Options& options, std::string output_key)
      : options_(options), output_key_(std::move(output_key)) {}
  nlohmann::json to_json() const override { return settings_to_json(options_); }
  void from_json(const nlohmann::json& json, const std::string& where) override {
    try {
      settings_from_json(options_, json);
    } catch (const SettingsError& e) {
      throw SettingsError(where + ": " + e.what());
    }
  }
  std::vector<SettingDescription> describe() const override { return describe_settings(options_); }
  RunSettings* run() override {
    if constexpr (requires { options_.run; })
      return &options_.run;
    else
      return nullptr;
  }
  const std::string& output_key() const override { return output_key_; }

 private:
  Options& options_;
  std::string output_key_;
};

class Command {
 public:
  virtual ~Command() = default;
  virtual std::string name() const = 0;
  virtual std::string help() const = 0;
  // Adds the command's flags to its subcommand, bound to this object's members.
  virtual void add_flags(CLI::App& cmd) = 0;
  // After the flags are parsed: runs, prints what it made, returns the exit status.
  virtual int run() = 0;
  // The settings struct of a command that runs a graph; nullptr for one that only reads.
  virtual CommandSettings* settings() { return nullptr; }
  // Called with a --settings file's JSON once it is read into settings().
  virtual void settings_file_read(const nlohmann::json& file) {}

  // Flags that must be given unless a --settings file sets their key (a JSON pointer into the
  // settings, "/input_dir"): the table checks them after parsing.
  struct Required {
    CLI::Option* flag;
    std::string key;
  };
  const std::vector<Required>& required() const { return required_; }

 protected:
  // Marks `flag` required; `key` is its settings key ("" for a command without settings).
  CLI::Option* require(CLI::Option* flag, std::string key = "") {
    required_.push_back({flag, std::move(key)});
    return flag;
  }

 private:
  std::vector<Required> required_;
};

}  // namespace freehoi
