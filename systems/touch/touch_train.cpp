#include "systems/touch/touch_train.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <stdexcept>

#include "components/split.hpp"
#include "engine/entity_record.hpp"
#include "engine/progress.hpp"
#include "engine/registry.hpp"
#include "engine/step_pipeline.hpp"
#include "engine/store/shard_file.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/touch/checkpoint_files.hpp"
#include "systems/touch/epoch_order.hpp"
#include "systems/touch/loss_curve.hpp"
#include "systems/touch/lr_schedule.hpp"
#include "systems/touch/micro_batch.hpp"
#include "systems/touch/refiner_scene.hpp"
#include "systems/touch/run_vocabulary.hpp"
#include "systems/touch/touch_batch.hpp"
#include "systems/touch/touch_config_json.hpp"
#include "systems/touch/weight_average.hpp"

namespace freehoi {
namespace fs = std::filesystem;
using nlohmann::json;
using touch::TouchNet;

namespace {

struct StagePlan {
  std::string name;
  std::int64_t first_step = 0, steps = 0;  // global steps [first, first + steps)
};

json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("train: cannot read " + path.string());
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error("train: " + path.string() + " is not valid JSON: " + e.what());
  }
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("train: cannot write " + tmp.string());
  }
  fsync_path(tmp.string(), false);
  fs::rename(tmp, path);
  fsync_path(path.parent_path().string(), true);
}

torch::Tensor rng_state() {
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  return gen.get_state();
}

void set_rng_state(const torch::Tensor& state) {
  auto gen = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(gen.mutex());
  gen.set_state(state);
}

json curve_json(const std::vector<TouchTrainStep>& curve) {
  json a = json::array();
  for (const auto& s : curve)
    a.push_back({{"step", s.step}, {"stage", s.stage}, {"loss", s.loss}, {"terms", s.terms}});
  return a;
}

std::vector<TouchTrainStep> curve_from_json(const json& a) {
  std::vector<TouchTrainStep> c;
  for (const auto& e : a)
    c.push_back({e.at("step").get<std::int64_t>(), e.at("stage").get<std::string>(),
                 e.at("loss").get<double>(), e.at("terms").get<std::vector<double>>()});
  return c;
}

void write_curve_files(const fs::path& run, const std::vector<TouchTrainStep>& curve) {
  std::string csv = "step,stage,loss,term0,term1,term2\n";
  std::vector<LossPoint> pts;
  for (const auto& s : curve) {
    char line[256];
    std::snprintf(line, sizeof line, "%lld,%s,%.9g", static_cast<long long>(s.step),
                  s.stage.c_str(), s.loss);
    csv += line;
    for (double t : s.terms) {
      std::snprintf(line, sizeof line, ",%.9g", t);
      csv += line;
    }
    csv += "\n";
    pts.push_back({static_cast<long>(s.step), s.stage, s.loss});
  }
  write_file_atomic(run / "loss.csv", csv);
  write_loss_curve_png(pts, (run / "loss.png").string());
}

// The run's settings as config.json keeps them.
json run_config(const TouchTrainOptions& o) {
  return {{"model", o.config},
          {"stage", o.stage},
          {"epochs", o.epochs},
          {"batch", o.batch},
          {"micro_batches", o.micro_batches},
          {"lr", o.lr},
          {"refiner_lr", o.refiner_lr},
          {"lr_warmup", o.lr_warmup},
          {"lr_decay", o.lr_decay},
          {"lr_final", o.lr_final},
          {"ema_decay", o.ema_decay},
          {"seed", o.seed},
          {"hand", o.hand},
          {"data", o.data_store},
          {"text_features", o.text_features},
          {"init_from", o.init_from},
          {"baseline", o.baseline},
          {"sampling", o.sampling}};
}

// checkpoints/step-N: written under a temporary name, flushed, renamed; then `latest`.
void write_checkpoint(const fs::path& run, TouchNet& net, torch::optim::Optimizer& opt,
                      const touch::WeightAverage* ema, std::int64_t step, const std::string& stage,
                      const std::vector<TouchTrainStep>& curve) {
  char name[32];
  std::snprintf(name, sizeof name, "step-%08lld", static_cast<long long>(step));
  const fs::path dir = run / "checkpoints" / name;
  const fs::path tmp = run / "checkpoints" / (std::string(name) + ".tmp");
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  torch::save(net, (tmp / "model.pt").string());
  torch::save(opt, (tmp / "optimizer.pt").string());
  torch::save(rng_state(), (tmp / "rng.pt").string());
  std::vector<std::string> files{"model.pt", "optimizer.pt", "rng.pt"};
  if (ema) {
    ema->save((tmp / "ema.pt").string());
    files.push_back("ema.pt");
  }
  {
    std::ofstream out(tmp / "state.json");
    out << json{{"step", step},
                {"stage", stage},
                {"sha256", checkpoint_checksums(tmp, files)},
                {"curve", curve_json(curve)}}
               .dump()
        << "\n";
    if (!out.flush())
      throw std::runtime_error("train: cannot write " + (tmp / "state.json").string());
  }
  files.push_back("state.json");
  for (const std::string& f : files) fsync_path((tmp / f).string(), false);
  fs::remove_all(dir);
  fs::rename(tmp, dir);
  fsync_path((run / "checkpoints").string(), true);
  write_file_atomic(run / "latest", std::string(name) + "\n");
  // Keep the last two checkpoints.
  std::vector<fs::path> all;
  for (const auto& e : fs::directory_iterator(run / "checkpoints"))
    if (e.is_directory() && e.path().filename().string().rfind("step-", 0) == 0 &&
        e.path().extension() != ".tmp")
      all.push_back(e.path());
  std::sort(all.begin(), all.end());
  for (std::size_t i = 0; i + 2 < all.size(); ++i) fs::remove_all(all[i]);
  write_curve_files(run, curve);
}

// The name of a run's last complete checkpoint (RUN/latest); empty when it has none.
std::string latest_name(const fs::path& run) {
  std::ifstream in(run / "latest");
  std::string name;
  in >> name;
  return name;
}

// Loads a checkpoint's file into `into` (a model, an optimizer, a tensor); `what` names the
// file's role in errors ("checkpoint", "--from model"). Verify the file first
// (verify_checkpoint_file).
template <class T>
void load_checkpoint_file(T& into, const fs::path& file, const std::string& what) {
  try {
    torch::load(into, file.string());
  } catch (const c10::Error& e) {
    throw std::runtime_error(
        "train: " + what + " " + file.string() +
        " cannot be read (corrupt, or another model's): " + e.what_without_backtrace());
  }
}

void load_model(TouchNet& net, const fs::path& file, const std::string& what) {
  load_checkpoint_file(net, file, what);
}

std::uint64_t epoch_seed(std::uint64_t seed, std::size_t stage, std::int64_t epoch) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stage), static_cast<std::uint32_t>(epoch)};
  std::uint32_t words[2];
  seq.generate(words, words + 2);
  return (std::uint64_t(words[0]) << 32) | words[1];
}

}  // namespace

void apply_ablations(const std::vector<std::string>& names, TouchConfig& config) {
  for (const std::string& n : names) {
    if (n == "hoc")
      config.contact_guidance = false;
    else if (n == "cyc")
      config.refiner_cycle = 0;
    else if (n == "mul")
      config.first_local_block = config.layers;
    else if (n == "dsc")
      config.dsc_condition = false;
    else if (n == "ssc")
      config.ssc_condition = false;
    else
      throw std::invalid_argument("ablation '" + n + "': give hoc, cyc, mul, dsc or ssc");
  }
}

TouchTrainResult train_touch(const TouchTrainOptions& o) {
  if (o.stage != "cvae" && o.stage != "diffusion" && o.stage != "refiner" && o.stage != "all")
    throw std::runtime_error("train: --stage must be cvae, diffusion, refiner or all, got '" +
                             o.stage + "'");
  if (o.batch <= 0 || o.epochs < 0)
    throw std::runtime_error("train: --batch must be positive and --epochs not negative");
  const fs::path run(o.run_dir);
  const int threads = o.run.worker_threads();
  at::set_num_threads(threads);
  tbb::global_control tbb_threads(tbb::global_control::max_allowed_parallelism,
                                  static_cast<std::size_t>(threads));

  // The run's settings: from config.json when resuming, else from the options (written now).
  TouchTrainOptions opt = o;
  const bool resumed_config = o.run.resume && fs::exists(run / "config.json");
  if (resumed_config) {
    const json c = read_json(run / "config.json");
    const json asked = run_config(o);
    for (const std::string& key : o.given) {
      const json::json_pointer at("/" + key);
      if (!asked.contains(at) || !c.contains(at) || asked[at] == c[at]) continue;
      if (key == "data" && fs::weakly_canonical(asked[at].get<std::string>()) ==
                               fs::weakly_canonical(c[at].get<std::string>()))
        continue;  // the same store, spelled another way
      throw std::runtime_error("train: --resume continues the run with its own settings, and " +
                               key + " was " + c[at].dump() + " there (" +
                               (run / "config.json").string() + ") but is " + asked[at].dump() +
                               " here: leave it out, or train a new run (another --out)");
    }
    opt.config = c.at("model").get<TouchConfig>();
    opt.stage = c.at("stage").get<std::string>();
    opt.epochs = c.at("epochs").get<int>();
    opt.batch = c.at("batch").get<int>();
    opt.micro_batches = c.value("micro_batches", 1);  // runs from before micro-batches: 1
    opt.lr = c.at("lr").get<double>();
    opt.refiner_lr = c.value("refiner_lr", 0.0);
    opt.lr_warmup = c.value("lr_warmup", 0.0);  // runs from before the schedule: constant
    opt.lr_decay = c.value("lr_decay", std::string("none"));
    opt.lr_final = c.value("lr_final", 0.1);
    opt.ema_decay = c.value("ema_decay", 0.0);
    opt.seed = c.at("seed").get<std::uint64_t>();
    opt.hand = c.at("hand").get<std::string>();
    opt.text_features = c.value("text_features", std::string());
    opt.init_from = c.value("init_from", std::string());
    opt.baseline = c.value("baseline", std::string());
    opt.sampling = c.value("sampling", std::string("uniform"));  // runs from before: uniform
  }
  if (opt.sampling != "weights" && opt.sampling != "uniform")
    throw std::runtime_error("train: --sampling must be weights or uniform, not '" + opt.sampling +
                             "'");
  const LrSchedule lr_schedule{opt.lr_warmup, opt.lr_decay, opt.lr_final};
  try {
    check_lr_schedule(lr_schedule);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("train: ") + e.what());
  }
  if (!(opt.ema_decay == 0 || (opt.ema_decay > 0 && opt.ema_decay < 1)))
    throw std::runtime_error("train: --ema-decay is 0 (off) or in (0, 1), not " +
                             std::to_string(opt.ema_decay));
  if (!opt.baseline.empty() && opt.baseline != "text2hoi")
    throw std::runtime_error("train: --baseline must be text2hoi (or not given), not '" +
                             opt.baseline + "'");
  // A fresh run that starts from another run's trained model (e.g. --stage refiner on a run
  // whose cvae and diffusion stages are done): that run's model config and text features.
  fs::path init_model;
  if (!opt.init_from.empty() && !resumed_config) {
    const fs::path from(opt.init_from);
    const json c = read_json(from / "config.json");
    opt.config = c.at("model").get<TouchConfig>();
    if (opt.text_features.empty()) opt.text_features = c.value("text_features", std::string());
    const std::string name = latest_name(from);
    if (name.empty())
      throw std::runtime_error("train: --from " + from.string() + " has no checkpoint (" +
                               (from / "latest").string() + " is missing)");
    init_model = from / "checkpoints" / name / "model.pt";
    verify_checkpoint_file(init_model.parent_path(), "model.pt", "train: --from model");
  }
  const TouchConfig init_config = opt.config;  // what init_model was made with
  if (opt.baseline == "text2hoi") opt.config.first_local_block = opt.config.layers;
  if (!resumed_config) {
    try {
      apply_ablations(opt.ablate, opt.config);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("train: ") + e.what());
    }
  }
  const bool with_refiner = opt.stage == "all" || opt.stage == "refiner";
  if (opt.stage == "refiner" && opt.init_from.empty())
    throw std::runtime_error(
        "train: --stage refiner trains on a frozen, trained diffusion model: give the run that "
        "has it with --from RUN (or train --stage all)");
  auto labelled = labelled_hand(opt.hand);
  const HandModel& hand = labelled->model;
  if (opt.config.hand_vertices == 0)
    opt.config.hand_vertices = static_cast<int>(hand.num_vertices());
  if (opt.config.hand_vertices != hand.num_vertices())
    throw std::runtime_error("train: the config has " + std::to_string(opt.config.hand_vertices) +
                             " hand vertices, hand model " + hand.name + " has " +
                             std::to_string(hand.num_vertices()));

  // The training set, streamed (touch_data.hpp): the index pass here, the samples read from
  // the store again by the data system each step.
  TouchSampleSource data(opt.data_store, opt.config.object_points, labelled->labels,
                         static_cast<std::uint8_t>(SplitKind::kTrain), with_refiner);
  if (!opt.text_features.empty()) {
    const OutsideText text = data.use_text_features(opt.text_features);
    auto kind = [](int dim, bool tokens) {
      return std::to_string(dim) + (tokens ? "-d token" : "-d") + " text features";
    };
    if ((resumed_config || !init_model.empty()) && (opt.config.external_text_dim != text.dim ||
                                                    opt.config.external_text_tokens != text.tokens))
      throw std::runtime_error("train: " + opt.text_features + " has " +
                               kind(text.dim, text.tokens) +
                               ", the run (or --from) was made with " +
                               kind(opt.config.external_text_dim, opt.config.external_text_tokens));
    opt.config.external_text_dim = text.dim;
    opt.config.external_text_tokens = text.tokens;
  }
  for (const auto& p : data.skipped())
    std::cerr << "train: skipped entity " << p.id << " (" << p.key << "): " << p.component << " "
              << p.what << "\n";
  if (data.size() == 0)
    throw std::runtime_error("train: no usable training sample in " + opt.data_store + " (" +
                             std::to_string(data.skipped().size()) + " skipped)");

  std::vector<double> weights(data.size());
  for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = data.sampling_weight(i);
  if (opt.sampling == "weights" && weighted_epochs(weights))
    std::cerr << "train: epochs drawn by Split.sampling_weight (every part-contact label "
                 "equally often; --sampling uniform for each sample once)\n";

  std::vector<StagePlan> plan;
  const auto n = static_cast<std::int64_t>(data.size());
  const std::int64_t per_epoch = (n + opt.batch - 1) / opt.batch;
  std::int64_t first = 0;
  for (const char* s : {"cvae", "diffusion", "refiner"})
    if (opt.stage == "all" || opt.stage == s) {
      plan.push_back({s, first, per_epoch * opt.epochs});
      first += per_epoch * opt.epochs;
    }
  const std::int64_t total = first;

  torch::manual_seed(opt.seed);
  TouchNet net(opt.config);
  if (!init_model.empty() && init_config.first_local_block == opt.config.first_local_block) {
    load_model(net, init_model, "--from model");
  } else if (!init_model.empty()) {  // another transformer: the text side and the CVAEs only
    TouchNet source(init_config);
    load_model(source, init_model, "--from model");
    torch::NoGradGuard no_grad;
    auto mine = net->named_parameters();
    for (const auto& p : source->named_parameters()) {
      const std::string& k = p.key();
      if (k.rfind("text", 0) == 0 || k.rfind("object_cvae.", 0) == 0 ||
          k.rfind("hand_cvae.", 0) == 0)
        mine[k].copy_(p.value());
    }
  }
  std::int64_t step = 0;
  std::string ckpt_stage;
  std::vector<TouchTrainStep> curve;
  fs::path resume_dir;
  if (o.run.resume && fs::exists(run / "latest")) {
    resume_dir = run / "checkpoints" / latest_name(run);
    // Every file, whether this run reads it or not (optimizer.pt is read only mid-stage): a
    // corrupt checkpoint is refused as a whole.
    for (const char* f : {"model.pt", "optimizer.pt", "rng.pt"})
      verify_checkpoint_file(resume_dir, f, "train: checkpoint");
    if (opt.ema_decay > 0) verify_checkpoint_file(resume_dir, "ema.pt", "train: checkpoint");
    load_model(net, resume_dir / "model.pt", "checkpoint");
    const json st = read_json(resume_dir / "state.json");
    step = st.at("step").get<std::int64_t>();
    ckpt_stage = st.at("stage").get<std::string>();
    curve = curve_from_json(st.at("curve"));
    torch::Tensor rng;
    load_checkpoint_file(rng, resume_dir / "rng.pt", "checkpoint");
    set_rng_state(rng);
    std::cerr << "train: resuming " << run.string() << " at step " << step << "/" << total << "\n";
  } else {
    fs::create_directories(run / "checkpoints");
    write_file_atomic(run / "config.json", run_config(opt).dump(2) + "\n");
    // The words the built-in text encoder learns from: this run's captions and, --from, the
    // run whose encoder it takes (generate names a caption's words outside them).
    if (opt.text_features.empty()) {
      std::set<std::string> words = data.words();
      if (!opt.init_from.empty())
        if (const auto from = read_run_vocabulary(opt.init_from))
          words.insert(from->begin(), from->end());
      write_file_atomic(run / "vocabulary.json", run_vocabulary_text(words));
    }
  }

  touch::NoiseSchedule schedule(opt.config.diffusion_steps);
  // The refiner stage's object side: each distinct mesh's closest-point and inside structures.
  std::unique_ptr<RefinerObjects> objects;
  std::unique_ptr<HandPhysics> physics;
  if (with_refiner) {
    objects = std::make_unique<RefinerObjects>(data.meshes(), hand);
    physics = std::make_unique<HandPhysics>(make_hand_physics(hand));
  }
  TouchTrainResult result;
  result.samples = data.size();
  result.skipped = data.skipped().size();
  result.total_steps = total;
  Progress progress("train", total - step, 1.0, opt.run.progress);
  std::int64_t done_here = 0;

  for (std::size_t si = 0; si < plan.size(); ++si) {
    const StagePlan& sp = plan[si];
    if (step >= sp.first_step + sp.steps) continue;
    net->train();
    if (sp.name == "refiner") net->diffusion->eval();  // frozen: no dropout in what it makes
    if (sp.name == "refiner" && step == sp.first_step) touch::init_refiner_from_diffusion(*net);
    const double lr = sp.name == "refiner" && opt.refiner_lr > 0 ? opt.refiner_lr : opt.lr;
    const std::vector<torch::Tensor> trained = touch::stage_parameters(*net, sp.name);
    torch::optim::Adam adam(trained, torch::optim::AdamOptions(lr));
    std::unique_ptr<touch::WeightAverage> ema;
    if (opt.ema_decay > 0) ema = std::make_unique<touch::WeightAverage>(trained, opt.ema_decay);
    if (!resume_dir.empty() && ckpt_stage == sp.name && step > sp.first_step) {
      load_checkpoint_file(adam, resume_dir / "optimizer.pt", "checkpoint");
      if (ema) try {
          ema->load((resume_dir / "ema.pt").string());
        } catch (const c10::Error& e) {
          throw std::runtime_error(
              "train: checkpoint " + (resume_dir / "ema.pt").string() +
              " cannot be read (corrupt, or another model's): " + e.what_without_backtrace());
        }
    }

    // The positions of step s's batch: its epoch's draws from (seed, stage, epoch)
    // (epoch_order.hpp), then its slice. A pure function of s, so steps can be read ahead.
    const auto batch_at = [&](std::int64_t s) {
      const std::int64_t local = s - sp.first_step, epoch = local / per_epoch,
                         k = local % per_epoch;
      const std::vector<std::size_t> order =
          epoch_positions(weights, opt.sampling == "weights", epoch_seed(opt.seed, si, epoch));
      return std::vector<std::size_t>(
          order.begin() + k * opt.batch,
          order.begin() + std::min<std::int64_t>(n, (k + 1) * opt.batch));
    };

    // The training graph of this stage (engine/step_pipeline.hpp). "read_batch" reads step k's
    // samples from the store (it writes the reader's state, so it is serial); "collate" makes
    // them tensors and shares no written state, so it runs beside the others; both work on
    // step k + 1 while step k trains. The checkpoint reads what the step writes, so the two
    // run one after the other, in step order.
    struct TrainSlot {
      Registry entities;  // the batch's entities, read from the store
      std::vector<EntityId> ids;
      touch::TouchBatch batch;
    };
    StepPipeline<TrainSlot> graph;
    const RefinerObjects* objs = sp.name == "refiner" ? objects.get() : nullptr;
    graph.add("read_batch", {"store"}, {"store_reader"}, [&](std::int64_t s, TrainSlot& slot) {
      slot.ids = data.read(batch_at(s), slot.entities);
    });
    graph.add("collate", {"refiner_objects"}, {}, [&](std::int64_t, TrainSlot& slot) {
      // OpenMP's thread count (libtorch's, OpenBLAS's) is per calling thread: give this oneTBB
      // worker the run's, once (libtorch does it itself only at its first parallel loop).
      at::internal::lazy_init_num_threads();
      std::vector<TouchSample> samples;
      for (EntityId id : slot.ids)
        samples.push_back(data.sample(RegistryAccess(slot.entities, slot.entities.slot(id))));
      std::vector<const TouchSample*> b;
      for (const TouchSample& t : samples) b.push_back(&t);
      slot.batch = touch::collate(b, hand, opt.config, objs);
      slot.entities.clear();  // the tensors hold the batch now
    });
    graph.add(
        "train_step", {}, {"model", "optimizer", "curve"}, [&](std::int64_t s, TrainSlot& slot) {
          at::internal::lazy_init_num_threads();
          TouchTrainStep rec{s + 1, sp.name, 0, {}};
          const auto loss = [&](const touch::TouchBatch& b) -> touch::MicroBatchLoss {
            if (sp.name == "cvae") {
              auto l = touch::cvae_loss(*net, b);
              return {l.total, {l.focal, l.dice, l.kl}};
            }
            if (sp.name == "refiner") {
              auto l = touch::refiner_loss(*net, b, schedule, hand, *physics);
              return {l.total, {l.simple, l.global, l.physics}};
            }
            auto l = touch::diffusion_loss(*net, b, schedule, hand);
            return {l.total, {l.diff, l.global, l.dmap}};
          };
          const touch::StepLoss l =
              touch::micro_batch_step(slot.batch, opt.micro_batches, trained, loss);
          static_cast<torch::optim::AdamOptions&>(adam.param_groups()[0].options())
              .lr(learning_rate_at(lr_schedule, lr, s - sp.first_step, sp.steps));
          adam.step();
          if (ema) ema->update();
          rec.loss = l.total;
          rec.terms = l.terms;
          if (!std::isfinite(rec.loss))
            throw std::runtime_error("train: the " + sp.name + " loss is not finite at step " +
                                     std::to_string(rec.step) + " (lower --lr?)");
          curve.push_back(rec);
          char note[64];
          std::snprintf(note, sizeof note, "loss %.4g (%s)", rec.loss, sp.name.c_str());
          progress.set_note(note);
          progress.tick();
        });
    graph.add("checkpoint", {"model", "optimizer", "curve"}, {}, [&](std::int64_t s, TrainSlot&) {
      const std::int64_t done = s + 1;
      const bool stage_end = done == sp.first_step + sp.steps;
      if (done % opt.checkpoint_every != 0 && !stage_end) return;
      if (ema && stage_end) ema->copy_to_params();  // the stage keeps its average
      write_checkpoint(run, net, adam, ema.get(), done, sp.name, curve);
      if (opt.run.progress)
        std::cerr << "\ntrain: step " << done << "/" << total << " " << sp.name << " loss "
                  << curve.back().loss << " (checkpoint written)\n";
    });
    if (result.graph.empty())
      for (const StepStage& stage : graph.stages()) {
        result.graph.emplace_back();
        for (std::size_t i : stage.systems) result.graph.back().push_back(graph.systems()[i].name);
      }
    const std::int64_t from = step, begun = done_here;
    const std::int64_t ran = graph.run(from, sp.first_step + sp.steps, 2, [&](std::int64_t s) {
      return opt.stop_after >= 0 && begun + (s - from) >= opt.stop_after;
    });
    step += ran;
    done_here += ran;
    if (opt.stop_after >= 0 && done_here >= opt.stop_after) break;
    resume_dir.clear();
  }
  progress.finish();
  result.steps_done = step;
  result.curve = curve;
  result.finished = step >= total;
  return result;
}

}  // namespace freehoi
