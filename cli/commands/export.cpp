// freehoi export STORE --id ID: an entity's object mesh or a point cloud, to a file.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "graphs/export_entity.hpp"

namespace freehoi {
namespace {

class Export : public Command {
 public:
  std::string name() const override { return "export"; }
  std::string help() const override {
    return "write an entity's object mesh (assimp) or a point cloud as PCD (PCL)";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", store_, "store directory"));
    require(c.add_option("--id", id_, "entity id (from query)"));
    c.add_option("--format", format_, "obj, ply, glb (the mesh) or pcd (a point cloud)")
        ->check(CLI::IsMember({"obj", "ply", "glb", "pcd"}));
    c.add_option("--cloud", cloud_,
                 "with --format pcd: object (ObjectPoints) or zone (ContactZone), metres")
        ->check(CLI::IsMember({"object", "zone"}));
    c.add_option("--out", out_, "output file (default ID.FORMAT)");
  }
  int run() override {
    const ExportedFile f = export_entity(store_, id_, format_, cloud_, out_);
    if (format_ == "pcd")
      std::printf("wrote %s (%lld points, metres)\n", f.path.c_str(), f.rows);
    else
      std::printf("wrote %s (%lld vertices, %lld faces)\n", f.path.c_str(), f.rows, f.faces);
    return 0;
  }

 private:
  std::string store_, format_ = "obj", cloud_ = "object", out_;
  EntityId id_ = 0;
};

}  // namespace

std::unique_ptr<Command> make_export_command() { return std::make_unique<Export>(); }

}  // namespace freehoi
