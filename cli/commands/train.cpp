// freehoi train --data STORE --out RUN: TOUCH on libtorch (graphs/train.hpp).
#include "graphs/train.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/run_flags.hpp"

namespace freehoi {
namespace {

// The flags that set a run's settings (config.json's keys): --resume refuses one given again
// with another value, instead of ignoring it.
struct RunSettingFlag {
  const char* flag;
  const char* key;
};
constexpr RunSettingFlag kRunSettingFlags[] = {{"--data", "data"},
                                               {"--stage", "stage"},
                                               {"--from", "init_from"},
                                               {"--baseline", "baseline"},
                                               {"--sampling", "sampling"},
                                               {"--epochs", "epochs"},
                                               {"--batch", "batch"},
                                               {"--micro-batches", "micro_batches"},
                                               {"--lr", "lr"},
                                               {"--refiner-lr", "refiner_lr"},
                                               {"--lr-warmup", "lr_warmup"},
                                               {"--lr-decay", "lr_decay"},
                                               {"--lr-final", "lr_final"},
                                               {"--ema-decay", "ema_decay"},
                                               {"--text-features", "text_features"},
                                               {"--refiner-physics", "model/refiner_physics"},
                                               {"--seed", "seed"},
                                               {"--hand", "hand"},
                                               {"--latent", "model/latent"},
                                               {"--layers", "model/layers"},
                                               {"--first-local-block", "model/first_local_block"},
                                               {"--points", "model/object_points"}};

class Train : public Command {
 public:
  std::string name() const override { return "train"; }
  std::string help() const override {
    return "train TOUCH (paper §4) on a sample store with libtorch on the CPU: the contact "
           "CVAEs (stage cvae), then the multi-level diffusion transformer (stage diffusion), "
           "then the refiner on the frozen diffusion's output with the physical losses (stage "
           "refiner); checkpoints every K steps, --resume continues the run. Text features come "
           "from the built-in hashed-n-gram encoder (not Qwen-7B) unless --text-features gives "
           "them";
  }
  void add_flags(CLI::App& c) override {
    cmd_ = &c;
    require(c.add_option("--data", o_.data_store,
                         "store of samples (ObjectPoints, ManoParams, ContactMaps, Captions; the "
                         "train split when it has Split)"),
            "/data_store");
    require(c.add_option("--out", o_.run_dir, "run directory (checkpoints, loss.csv, loss.png)"),
            "/run_dir");
    c.add_option("--stage", o_.stage, "cvae, diffusion, refiner (with --from) or all")
        ->check(CLI::IsMember({"cvae", "diffusion", "refiner", "all"}));
    c.add_option("--from", o_.init_from,
                 "start a new run from the latest model of this run (and its model config), "
                 "e.g. --stage refiner on a run whose diffusion is trained");
    c.add_option("--baseline", o_.baseline,
                 "text2hoi: Table 1's Text2HOI-style baseline, the same transformer without the "
                 "multi-level conditioning (every block the global condition of the first level, "
                 "no local contact features); with --from RUN --stage diffusion it keeps RUN's "
                 "text encoder and contact CVAEs. Not Text2HOI itself")
        ->check(CLI::IsMember({"text2hoi"}));
    c.add_option("--sampling", o_.sampling,
                 "weights: each epoch draws its samples by Split.sampling_weight (with "
                 "replacement), so every 7-bit part-contact label is seen equally often, when "
                 "the split gave weights; uniform: each sample once an epoch")
        ->check(CLI::IsMember({"weights", "uniform"}));
    c.add_option("--ablate", o_.ablate,
                 "the paper's ablations of a new run, one or more of: hoc (no contact "
                 "guidance: the denoiser sees no contact maps), cyc (no L_cyc in the refiner), "
                 "mul (one conditioning level, no local features), dsc (no detailed caption, "
                 "in the denoiser nor the contact CVAEs), ssc (no simple caption); w/o TTA and "
                 "w/o refiner are generate's --no-tta and --no-refiner")
        ->check(CLI::IsMember({"hoc", "cyc", "mul", "dsc", "ssc"}))
        ->delimiter(',');
    c.add_option("--epochs", o_.epochs, "epochs per stage");
    c.add_option("--batch", o_.batch, "samples per step");
    c.add_option("--micro-batches", o_.micro_batches,
                 "each step's batch cut into this many micro-batches computed side by side, one "
                 "core each (best equal to --threads); above 1, the results follow from it and "
                 "the seed, not from --threads")
        ->check(CLI::PositiveNumber);
    c.add_option("--lr", o_.lr, "Adam learning rate");
    c.add_option("--refiner-lr", o_.refiner_lr,
                 "the refiner stage's learning rate (0: --lr); it starts from the trained "
                 "diffusion, which a high rate undoes");
    c.add_option("--lr-warmup", o_.lr_warmup,
                 "share of each stage's steps over which the rate rises linearly to its value "
                 "(0: none, the paper's constant rate)")
        ->check(CLI::Range(0.0, 0.99));
    c.add_option("--lr-decay", o_.lr_decay,
                 "none: the rate constant after the warm-up; cosine: decayed to --lr-final of it "
                 "by the stage's end")
        ->check(CLI::IsMember({"none", "cosine"}));
    c.add_option("--lr-final", o_.lr_final, "cosine: the rate at a stage's end, as a share")
        ->check(CLI::Range(0.0, 1.0));
    c.add_option("--ema-decay", o_.ema_decay,
                 "keep each stage's exponential moving average of its weights at this decay "
                 "(e.g. 0.999; the ramp (1+u)/(10+u) caps it early on) instead of its last "
                 "weights; 0: off")
        ->check(CLI::Range(0.0, 0.999999));
    c.add_option("--text-features", o_.text_features,
                 "HDF5 file of caption features computed outside (e.g. Qwen-7B's 4096-d): "
                 "ssc/ids, ssc/features (N, D), dsc/ids, dsc/features by entity id; projected to "
                 "512 by the paper's MLP + GELU + LayerNorm instead of the built-in hashed-n-gram "
                 "encoder. Token features (BERT / MPNet's 768-d per token): features (N, L, D) "
                 "with lengths (N,), pooled by attention (a learned query) instead");
    c.add_option("--refiner-physics", o_.config.refiner_physics,
                 "weight of L_refiner (the physical losses at the paper's weights) in the "
                 "refiner's loss (measured; 1 is the paper's table read literally)");
    c.add_option("--seed", o_.seed, "seed of weights, batches, noise");
    c.add_option("--checkpoint-every", o_.checkpoint_every, "steps");
    c.add_option("--hand", o_.hand, "hand model");
    c.add_option("--latent", o_.config.latent, "transformer width");
    c.add_option("--layers", o_.config.layers, "transformer blocks");
    c.add_option("--first-local-block", o_.config.first_local_block,
                 "first block with the local condition");
    c.add_option("--points", o_.config.object_points, "N_O object points");
    add_run_flags(c, o_.run, kRunFlags | kResumeFlag,
                  "continue the run in --out from its last checkpoint");
  }
  // A run setting in a --settings file is given too: config.json's key for each leaf.
  void settings_file_read(const nlohmann::json& file) override {
    for (const auto& [key, value] : file.items()) {
      if (key == "run") continue;  // how it runs, not the run's settings
      if (key == "config" && value.is_object()) {
        for (const auto& [k, v] : value.items()) o_.given.push_back("model/" + k);
        continue;
      }
      o_.given.push_back(key == "data_store" ? "data" : key);
    }
  }
  int run() override {
    for (const auto& [flag, key] : kRunSettingFlags)
      if (cmd_->get_option(flag)->count() > 0) o_.given.push_back(key);
    const TouchTrainResult r = train(o_);
    std::printf("train: %lld/%lld steps on %zu samples (%zu skipped)%s\n",
                static_cast<long long>(r.steps_done), static_cast<long long>(r.total_steps),
                r.samples, r.skipped, r.finished ? "" : ", not finished");
    std::string stages;  // "read_batch | collate | train_step, checkpoint": stages apart overlap
    for (const auto& stage : r.graph) {
      stages += stages.empty() ? "" : " | ";
      for (std::size_t i = 0; i < stage.size(); ++i) stages += (i ? ", " : "") + stage[i];
    }
    if (!stages.empty()) std::printf("train: graph %s\n", stages.c_str());
    if (!r.curve.empty())
      std::printf("train: first loss %.6g, last loss %.6g (%s); curve in %s/loss.png\n",
                  r.curve.front().loss, r.curve.back().loss, r.curve.back().stage.c_str(),
                  o_.run_dir.c_str());
    return 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  TouchTrainOptions o_;
  SettingsOf<TouchTrainOptions> settings_{o_, ""};
  CLI::App* cmd_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_train_command() { return std::make_unique<Train>(); }

}  // namespace freehoi
