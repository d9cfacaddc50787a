// freehoi hand: a hand model described, its parts rendered, the model saved.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "graphs/hand_info.hpp"

namespace freehoi {
namespace {

class Hand : public Command {
 public:
  std::string name() const override { return "hand"; }
  std::string help() const override {
    return "describe a hand model and its 17 parts; render them to PNG. The default is the "
           "built-in WebXR hand (MIT, not MANO: geometric shape space, no pose blend shapes); "
           "mano-right/mano-left need your own MANO files converted by scripts/convert-mano";
  }
  void add_flags(CLI::App& c) override {
    c.add_option("--model", model_,
                 "builtin-right, builtin-left, mano-right, mano-left, or a .h5/.glb file");
    c.add_option("--parts-png", parts_png_, "write palmar and dorsal views coloured by part");
    c.add_option("--save", save_, "write the model as an HDF5 hand-model file");
  }
  int run() override {
    const HandSummary h = describe_hand(model_, parts_png_, save_);
    std::printf("hand model  %s (%s)\n", h.name.c_str(), h.left ? "left" : "right");
    std::printf("vertices    %lld, faces %lld, pose blend shapes %s\n", h.vertices, h.faces,
                h.pose_blend_shapes ? "yes" : "none");
    std::printf("fingertips  vertices %d %d %d %d %d\n", h.tips[0], h.tips[1], h.tips[2], h.tips[3],
                h.tips[4]);
    std::printf("\n%-16s %8s  category (7-bit label bit)\n", "part", "vertices");
    for (const auto& p : h.parts)
      std::printf("%-16s %8d  %s (bit %d)\n", p.part.c_str(), p.vertices, p.category.c_str(),
                  p.bit);
    if (!parts_png_.empty())
      std::printf("\nwrote %s (palmar and dorsal views coloured by part)\n", parts_png_.c_str());
    if (!save_.empty()) std::printf("wrote %s (HDF5 hand-model file)\n", save_.c_str());
    return 0;
  }

 private:
  std::string model_ = "builtin-right", parts_png_, save_;
};

}  // namespace

std::unique_ptr<Command> make_hand_command() { return std::make_unique<Hand>(); }

}  // namespace freehoi
