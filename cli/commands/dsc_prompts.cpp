// freehoi dsc-prompts STORE --out DIR: the appendix's DSC prompts for a VLM.
#include "graphs/dsc_prompts.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"

namespace freehoi {
namespace {

class DscPrompts : public Command {
 public:
  std::string name() const override { return "dsc-prompts"; }
  std::string help() const override {
    return "write the appendix's DSC prompt and images per sample for your VLM; put its raw "
           "replies in OUT/answers/<video_id>.json and pass --dsc OUT/answers to reconstruct";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("STORE", store_, "a reconstructed store"));
    require(c.add_option("--out", out_, "output folder"));
  }
  int run() override {
    const DscPromptsResult r = write_dsc_prompts(store_, out_);
    std::printf(
        "dsc-prompts: %zu prompts in %s (prompts.jsonl), %zu samples without part contacts left "
        "out\n",
        r.written, out_.c_str(), r.skipped);
    return 0;
  }

 private:
  std::string store_, out_;
};

}  // namespace

std::unique_ptr<Command> make_dsc_prompts_command() { return std::make_unique<DscPrompts>(); }

}  // namespace freehoi
