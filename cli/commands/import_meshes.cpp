// freehoi import-meshes DIR --out STORE: mesh files into a store of objects.
#include "graphs/import_meshes.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/import_report.hpp"
#include "cli/run_flags.hpp"

namespace freehoi {
namespace {

class ImportMeshes : public Command {
 public:
  std::string name() const override { return "import-meshes"; }
  std::string help() const override {
    return "import mesh files (OBJ PLY STL GLB/glTF FBX 3DS OFF DAE) into a store: validate, "
           "sample N_O points, normalize";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("DIR", o_.input_dir, "directory searched recursively"), "/input_dir");
    require(c.add_option("--out", o_.store_dir, "store directory"), "/store_dir");
    add_import_flags(c, o_.load, o_.sample);
    add_run_flags(c, o_.run, kStoreFlags | kDeflateFlag,
                  "continue a store: skip files it already holds");
  }
  int run() override { return report_import(import_meshes(o_), o_.store_dir); }
  CommandSettings* settings() override { return &settings_; }

 private:
  ImportMeshesOptions o_;
  SettingsOf<ImportMeshesOptions> settings_{o_, "/store_dir"};
};

}  // namespace

std::unique_ptr<Command> make_import_meshes_command() { return std::make_unique<ImportMeshes>(); }

}  // namespace freehoi
