// freehoi synth-clips --out DIR: synthetic SSv2-style clips with ground truth.
#include "graphs/synth_clips.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"

namespace freehoi {
namespace {

class SynthClips : public Command {
 public:
  std::string name() const override { return "synth-clips"; }
  std::string help() const override {
    return "render synthetic SSv2-style clips with ground truth (the built-in hand poking, "
           "pushing, lifting, spinning the bundled meshes on a tiled table in front of OpenCV's "
           "sample photos)";
  }
  void add_flags(CLI::App& c) override {
    c.add_option("--out", o_.out_dir, "output directory");
    c.add_option("--clips", o_.clips, "number of clips");
    c.add_option("--first", o_.first_clip,
                 "index of the first clip: clip i is the same whatever the first, so shards of "
                 "one dataset can be written apart")
        ->check(CLI::NonNegativeNumber);
    c.add_option("--frames", o_.clip.frames, "frames per clip (at 12 fps)");
    c.add_option("--meshes", o_.mesh_files,
                 "mesh files (default: bunny_viz, cat, horse from the data directory's "
                 "open/meshes)");
    c.add_option("--backgrounds", o_.background_files,
                 "background photos (default: OpenCV samples in open/images)");
    c.add_option("--format", o_.video_extension, ".webm (VP9), .mp4 or .avi");
    c.add_option_function<std::string>(
         "--inputs", [this](const std::string& name) { o_.inputs = input_profile(name); },
         "the reconstruction's inputs: realistic (default: each tool's errors, no depth; "
         "every knob under inputs in `freehoi settings synth-clips`) or oracle (the exact "
         "mesh, metric depth, the true focal and betas, the renderer's masks)")
        ->check(CLI::IsMember({"oracle", "realistic"}));
  }
  int run() override {
    const auto ids = synth_clips(o_);
    std::printf(
        "synth-clips: %zu clips in %s, %s inputs (videos/, labels.json, boxes.json, masks/, "
        "gt/; adapter inputs: meshes/, hamer/, openpose/%s)\n",
        ids.size(), o_.out_dir.c_str(), o_.inputs.name.c_str(),
        o_.inputs.depth == "metric"     ? ", depth/"
        : o_.inputs.depth == "relative" ? ", depth-relative/"
                                        : "");
    return 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  SyntheticDatasetOptions o_;
  SettingsOf<SyntheticDatasetOptions> settings_{o_, ""};
};

}  // namespace

std::unique_ptr<Command> make_synth_clips_command() { return std::make_unique<SynthClips>(); }

}  // namespace freehoi
