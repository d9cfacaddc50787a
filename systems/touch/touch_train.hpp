// `freehoi train`: TOUCH's training run over a sample store (paper §4, appendix), resumable.
// Torch-free header: the CLI includes it without libtorch's headers.
//
// Stages, in order: "cvae" (the text encoder and the two contact CVAEs, L_contact), then
// "diffusion" (the diffusion transformer, L_total; the text encoder frozen), then "refiner"
// (the refiner, started as a copy of the diffusion transformer, on what the frozen diffusion
// makes, with the physical losses; touch_batch.hpp's refiner_loss). "all" runs the three;
// "refiner" alone starts from another run's trained model (`init_from`).
// Each stage runs `epochs` epochs over the train split, in mini-batches of `batch` samples,
// shuffled per epoch from the seed, with Adam at `lr` (warmed up and decayed per step when
// asked, lr_schedule.hpp); with `ema_decay` a stage ends on its weights' moving average.
//
// Each stage is a graph of four step systems (engine/step_pipeline.hpp), derived from what they
// declare: "read_batch" (reads step k's samples from the store: the data set is streamed, its
// index pass keeping only ids, touch_data.hpp), "collate" (makes them a mini-batch of
// tensors), "train_step" (writes the model, the optimizer and the loss curve) and "checkpoint"
// (reads those three; every K steps and at the stage's end). The reader and the collate system
// share no state with the step, so step k + 1's batch is read and collated while step k trains;
// the checkpoint runs after its step, before the next. At most two steps' batches are in
// memory.
//
// The run directory (docs/touch.md):
//   RUN/config.json                    the TouchConfig and the options of the run
//   RUN/checkpoints/step-NNNNNNNN/     model.pt (torch::save of the whole TouchNet, which
//                                      Python opens with torch.jit.load), optimizer.pt,
//                                      rng.pt (torch's generator state), state.json;
//                                      ema.pt (the weights' average, with ema_decay)
//   RUN/latest                         the name of the last complete checkpoint
//   RUN/loss.csv, RUN/loss.png         the loss curve
// A checkpoint is written into a temporary folder, flushed, and renamed; `latest` is replaced
// by rename after it, so a run killed at any point resumes from a complete checkpoint.
// `resume` continues from `latest` with the run's own config.json; with the same seed it
// reproduces the loss curve of an uninterrupted run, whatever the threads of either.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/run_settings.hpp"
#include "systems/touch/touch_config.hpp"

namespace freehoi {

struct TouchTrainOptions {
  std::string data_store;
  std::string run_dir;
  std::string stage = "all";  // cvae | diffusion | refiner | all
  int epochs = 10;            // per stage
  int batch = 32;
  // Each step's mini-batch is cut into this many micro-batches, whose losses and gradients are
  // computed side by side, one core each (micro_batch.hpp): how a step keeps more than one
  // core busy, so best equal to `threads`. When > 1, the run's numbers follow from the seed and
  // this count, not from `threads`. Kept in config.json.
  int micro_batches = 2;
  double lr = 1e-4;
  // The refiner stage's Adam learning rate; 0: `lr` (the paper trains every stage at 1e-4). The
  // refiner starts from the trained diffusion's weights, and a rate that trains a fresh model
  // fast (3e-3 on the tests' tiny set) throws those away in its first steps.
  double refiner_lr = 0;
  // Each stage's rate per step (lr_schedule.hpp): a linear warm-up over this share of the
  // stage's steps, then constant ("none") or a cosine decay to lr_final · its rate. The
  // refiner's rate (refiner_lr) follows the same schedule. 0 / "none": the paper's constant rate.
  double lr_warmup = 0;
  std::string lr_decay = "none";
  double lr_final = 0.1;
  // The exponential moving average of each stage's weights (weight_average.hpp) at this decay,
  // which the stage keeps at its end (the checkpoint generate reads holds it; mid-stage ones hold
  // the weights and RUN/checkpoints/.../ema.pt). 0: off, the last weights kept.
  double ema_decay = 0;
  std::uint64_t seed = 0;
  int checkpoint_every = 100;    // steps (and always at the end)
  std::int64_t stop_after = -1;  // stop after this many steps in this call (tests); -1: run all
  std::string hand = "builtin-right";
  // Caption features computed outside (feature_file.hpp, groups ssc and dsc by entity id)
  // instead of the built-in text encoder: config.external_text_dim becomes their D; samples
  // without a row are skipped. Kept in config.json, so --resume uses the same file.
  std::string text_features;
  // A fresh run starts from the model of this run's latest checkpoint, with that run's model
  // config (and text features unless given): how `--stage refiner` gets its trained diffusion.
  std::string init_from;
  // "text2hoi": the Text2HOI-style baseline of Table 1, the same diffusion transformer without
  // the multi-level conditioning: every block takes the first level's global condition
  // [F^O_glb, F^H_glb, s_O, F^SSC, t] and no local features (config.first_local_block =
  // layers). With init_from, only that run's text encoder and contact CVAEs are taken (its
  // diffusion is the other architecture), so `--stage diffusion` trains the baseline's
  // transformer on the same contact model. "" (default): TOUCH.
  std::string baseline;
  // How an epoch draws its samples (epoch_order.hpp): "weights" by Split.sampling_weight when
  // the samples carry weights that differ (every part-contact label equally often), else (and
  // "uniform") each sample once in a seeded order.
  std::string sampling = "weights";
  // The paper's ablations, applied to a new run's config (apply_ablations; a resumed run keeps
  // its config.json).
  std::vector<std::string> ablate;
  TouchConfig config;
  // run.threads: libtorch's intra-op threads and oneTBB's workers (0 = all cores); run.resume
  // continues the run in run_dir from its last checkpoint; part and write are unused.
  RunSettings run;
  // The settings the caller gave explicitly, by their key in the run's config.json ("epochs",
  // "model/latent"). With --resume the run keeps its config.json: a given setting that
  // differs from it is refused, naming both values (no setting is ignored silently).
  std::vector<std::string> given;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("data_store", s.data_store, "store of samples (the train split when it has Split)");
    v("run_dir", s.run_dir, "run directory: checkpoints, loss.csv, loss.png");
    v("stage", s.stage, "cvae, diffusion, refiner (with init_from) or all");
    v("epochs", s.epochs, "epochs per stage");
    v("batch", s.batch, "samples per step");
    v("micro_batches", s.micro_batches, "micro-batches of a step computed side by side");
    v("lr", s.lr, "Adam learning rate");
    v("refiner_lr", s.refiner_lr, "the refiner stage's learning rate; 0 = lr");
    v("lr_warmup", s.lr_warmup, "share of each stage's steps warming the rate up linearly");
    v("lr_decay", s.lr_decay, "none or cosine: the rate after the warm-up");
    v("lr_final", s.lr_final, "cosine: the rate at a stage's end, as a share of its rate");
    v("ema_decay", s.ema_decay, "decay of the weights' moving average a stage keeps; 0: off");
    v("seed", s.seed, "seed of weights, batches, noise");
    v("checkpoint_every", s.checkpoint_every, "steps between checkpoints (and at the end)");
    v("hand", s.hand, "hand model");
    v("text_features", s.text_features, "HDF5 file of caption features computed outside");
    v("init_from", s.init_from, "start from the latest model of this run");
    v("baseline", s.baseline, "text2hoi: Table 1's Text2HOI-style baseline; \"\": TOUCH");
    v("sampling", s.sampling, "weights: draws by Split.sampling_weight; uniform: each once");
    v("ablate", s.ablate, "ablations of a new run: hoc, cyc, mul, dsc, ssc (apply_ablations)");
    v("config", s.config, "the model's sizes and loss weights");
    v("run", s.run, "threads (libtorch and oneTBB), progress, resume");
  }
};

struct TouchTrainStep {
  std::int64_t step = 0;
  std::string stage;
  double loss = 0;
  std::vector<double> terms;  // cvae: focal, dice, kl; diffusion: diff, global, dmap;
                              // refiner: simple, global, physics (mean L_refiner)
};

struct TouchTrainResult {
  std::int64_t steps_done = 0;
  std::int64_t total_steps = 0;
  std::size_t samples = 0;
  std::size_t skipped = 0;
  std::vector<TouchTrainStep> curve;  // the whole run's, from step 1
  bool finished = false;
  // The stages of the training graph the run used, each a list of system names.
  std::vector<std::vector<std::string>> graph;
};

// Throws std::runtime_error naming the file or setting at fault (a missing or corrupt
// checkpoint, a store with no usable sample, a config that does not match the hand model).
// The paper's ablations, each taking one thing from the full model (`config`, changed in
// place); throws std::invalid_argument for another name:
//   hoc  no hand-object contact guidance: contact_guidance = false
//   cyc  no L_cyc in the refiner's loss: refiner_cycle = 0
//   mul  a single conditioning level: first_local_block = layers (no local features)
//   dsc  no detailed caption: dsc_condition = false
//   ssc  no simple caption: ssc_condition = false
// (w/o TTA and w/o refiner are generate's --no-tta and --no-refiner.)
void apply_ablations(const std::vector<std::string>& names, TouchConfig& config);

TouchTrainResult train_touch(const TouchTrainOptions& options);

}  // namespace freehoi
