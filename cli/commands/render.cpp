// freehoi render STORE --id ID: a PNG of one entity from three views.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "graphs/export_entity.hpp"

namespace freehoi {
namespace {

class Render : public Command {
 public:
  std::string name() const override { return "render"; }
  std::string help() const override {
    return "PNG of one entity: object and hand from three views, hand contacts in red, contact "
           "heat (within 10 mm) shaded to red";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", store_, "store directory"));
    require(c.add_option("--id", id_, "entity id"));
    c.add_option("--out", out_, "PNG file (default ID.png)");
    c.add_option("--size", size_, "pixels per view");
  }
  int run() override {
    const std::string path = render_entity_png(store_, id_, out_, size_);
    std::printf(
        "wrote %s (front, side, top; hand contacts in red, contact heat within 10 mm shaded to "
        "red)\n",
        path.c_str());
    return 0;
  }

 private:
  std::string store_, out_;
  EntityId id_ = 0;
  int size_ = 400;
};

}  // namespace

std::unique_ptr<Command> make_render_command() { return std::make_unique<Render>(); }

}  // namespace freehoi
