// TOUCH figures (issue 11), in one run beside their baselines:
//   - one training step at batch B (default 32), the paper's sizes, against the same networks
//     in Python PyTorch (bench/python/touch_step.py, Debian's python3-torch 1.13, the same
//     libtorch, BLAS, allocator (tcmalloc, preloaded) and threads): the CVAE stage and the
//     diffusion stage without d_map (the Python model has no hand model), then the C++ diffusion
//     step with d_map;
//   - each C++ step also with its batch cut into 2 micro-batches side by side (micro_batch.hpp,
//     `freehoi train`'s default), and training 1 -> 2 threads both ways;
//   - generation per sample on one thread (the diffusion steps of the config), and its
//     test-time adaptation (500 iterations) on the bunny, 15 cm across, with PD and PV before
//     and after.
// Usage: freehoi_touch_bench [BATCH] [STEPS] [generation|training|training-cpp]  (only that
// part; training-cpp: without the Python rows)
#include <tbb/global_control.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench_bunny.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/touch/micro_batch.hpp"
#include "systems/touch/touch_batch.hpp"
#include "systems/touch/touch_config_json.hpp"
#include "systems/touch/touch_generator.hpp"
#include "systems/touch/tta_system.hpp"

using namespace freehoi;
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

touch::TouchBatch random_batch(int b, const TouchConfig& c) {
  touch::TouchBatch x;
  const int n = c.object_points, v = c.hand_vertices;
  x.object = torch::rand({b, n, 6});
  x.object_contact = (torch::rand({b, n}) > 0.8).to(torch::kFloat32);
  x.scale = torch::rand({b, 1}) * 0.1 + 0.05;
  x.hand_rest = torch::rand({b, v, 3});
  x.hand_part_mask = (torch::rand({b, v}) > 0.5).to(torch::kFloat32);
  x.hand_contact = (torch::rand({b, v}) > 0.8).to(torch::kFloat32);
  x.x0 = torch::randn({b, kHandTokens, 3}) * 0.3;
  x.beta = torch::zeros({b, 10});
  x.ssc_tokens = torch::randint(0, c.hash_buckets, {b * 12}, torch::kInt64);
  x.ssc_offsets = torch::arange(b, torch::kInt64) * 12;
  x.dsc_tokens = x.ssc_tokens;
  x.dsc_offsets = x.ssc_offsets;
  return x;
}

// Seconds per step of one stage, after a warm-up step, its batch cut into `parts`
// micro-batches as `freehoi train --micro-batches` cuts it (1: one forward and backward).
double time_steps(touch::TouchNet& net, const std::string& stage, const touch::TouchBatch& batch,
                  const HandModel& hand, int steps, int parts) {
  const auto params = touch::stage_parameters(*net, stage);
  torch::optim::Adam adam(params, torch::optim::AdamOptions(1e-4));
  touch::NoiseSchedule schedule(net->config.diffusion_steps);
  const auto loss = [&](const touch::TouchBatch& b) -> touch::MicroBatchLoss {
    if (stage == "cvae") return {touch::cvae_loss(*net, b).total, {}};
    return {touch::diffusion_loss(*net, b, schedule, hand).total, {}};
  };
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i <= steps; ++i) {
    if (i == 1) start = std::chrono::steady_clock::now();
    touch::micro_batch_step(batch, parts, params, loss);
    adam.step();
  }
  return seconds_since(start) / steps;
}

nlohmann::json python_steps(int batch, int steps, int threads, int n_hand) {
  const std::string preload = FREEHOI_PRELOAD;  // tcmalloc, as the C++ binary has it linked
  const std::string cmd =
      (preload.empty() ? "" : "LD_PRELOAD=" + preload + " ") + std::string("/usr/bin/python3 ") +
      FREEHOI_BENCH_DIR "/python/touch_step.py " + std::to_string(batch) + " " +
      std::to_string(steps) + " " + std::to_string(threads) + " " + std::to_string(n_hand);
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  if (!p || pclose(p) != 0) throw std::runtime_error("bench: " + cmd + " failed: " + out);
  return nlohmann::json::parse(out.substr(out.find('{')));
}

}  // namespace

int main(int argc, char** argv) {
  const int batch = argc > 1 ? std::atoi(argv[1]) : 32;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 3;
  const bool generation_only = argc > 3 && std::string(argv[3]) == "generation";
  const bool cpp_only = argc > 3 && std::string(argv[3]) == "training-cpp";  // no Python rows
  const bool training_only = cpp_only || (argc > 3 && std::string(argv[3]) == "training");
  setvbuf(stdout, nullptr, _IOLBF, 0);  // rows as they come
  auto hand = labelled_hand("builtin-right");
  TouchConfig c;  // the paper's sizes
  c.hand_vertices = static_cast<int>(hand->model.num_vertices());
  std::printf("TOUCH bench: batch %d, %d timed steps, N_O %d, N_H %d, latent %d x %d blocks\n\n",
              batch, steps, c.object_points, c.hand_vertices, c.latent, c.layers);
  std::printf(
      "| threads | stage | C++ s/step | Python s/step | C++ / Python "
      "|\n|---:|---|---:|---:|---:|\n");
  // full[parts][threads]: the diffusion step with d_map.
  std::map<int, std::map<int, double>> full;
  for (int threads : {1, 2}) {
    if (generation_only) break;
    at::set_num_threads(threads);
    // The hand model's forward in d_map runs on oneTBB: the same limit, as `freehoi train
    // --threads` sets it.
    tbb::global_control tbb_threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    torch::manual_seed(0);
    touch::TouchNet net(c);
    net->train();
    const auto b = random_batch(batch, c);
    const nlohmann::json py = cpp_only ? nlohmann::json{{"cvae", NAN}, {"diffusion", NAN}}
                                       : python_steps(batch, steps, threads, c.hand_vertices);
    const double py_cvae = py["cvae"].get<double>(), py_diff = py["diffusion"].get<double>();
    // 1: the whole batch at once, as the Python step; 2: `freehoi train`'s default.
    for (int parts : {1, 2}) {
      const std::string how = parts == 1 ? "" : ", 2 micro-batches";
      net->config = c;
      const double cv = time_steps(net, "cvae", b, hand->model, steps, parts);
      std::printf("| %d | cvae%s | %.3f | %.3f | %.2f |\n", threads, how.c_str(), cv, py_cvae,
                  cv / py_cvae);
      TouchConfig no_dmap = c;
      no_dmap.lambda_dmap = 0;
      net->config = no_dmap;
      const double df = time_steps(net, "diffusion", b, hand->model, steps, parts);
      std::printf("| %d | diffusion (no d_map)%s | %.3f | %.3f | %.2f |\n", threads, how.c_str(),
                  df, py_diff, df / py_diff);
      net->config = c;
      full[parts][threads] = time_steps(net, "diffusion", b, hand->model, steps, parts);
      std::printf("| %d | diffusion with d_map (C++ only)%s | %.3f | | |\n", threads, how.c_str(),
                  full[parts][threads]);
    }
  }
  if (!generation_only) {
    std::printf(
        "\ntraining 1 -> 2 threads (diffusion step with d_map): whole batch %.2fx, "
        "2 micro-batches (freehoi train's default) %.2fx\n",
        full[1][1] / full[1][2], full[2][1] / full[2][2]);
    std::printf(
        "2 micro-batches against the whole batch, diffusion with d_map: 1 thread %.2f, "
        "2 threads %.2f (time ratio)\n",
        full[2][1] / full[1][1], full[2][2] / full[1][2]);
  }

  if (training_only) return 0;

  // Generation on one thread, from an untrained model of the paper's sizes.
  at::set_num_threads(1);
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const fs::path run = fs::temp_directory_path() / "freehoi-touch-bench-run";
  fs::remove_all(run);
  fs::create_directories(run / "checkpoints/step-00000000");
  {
    torch::manual_seed(0);
    touch::TouchNet net(c);
    torch::save(net, (run / "checkpoints/step-00000000/model.pt").string());
    std::ofstream(run / "config.json") << nlohmann::json{{"model", c}}.dump();
    std::ofstream(run / "latest") << "step-00000000\n";
  }
  TouchGenerator gen(run.string());
  // The bunny, 15 cm across, centred at the origin; N_O of its vertices as the object points.
  const ObjectMesh bunny = bench::bench_bunny();
  ObjectPoints pts;
  pts.points = bench::bench_bunny_points(bunny, c.object_points) / 0.075f;
  pts.normals = PointsXf::Zero(c.object_points, 3);
  pts.scale_m = 0.075f;
  std::array<bool, 17> parts{};
  parts[1] = true;
  gen.generate(pts, "lift the bunny", "lift [obj_category]", parts, 0);  // warm-up
  const int samples = 3;
  std::vector<TouchGenerated> made;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < samples; ++i)
    made.push_back(gen.generate(pts, "lift the bunny", "lift [obj_category]", parts,
                                static_cast<std::uint64_t>(i + 1)));
  std::printf("generation on 1 thread: %.2f s per sample, %d diffusion steps\n",
              seconds_since(t0) / samples, c.diffusion_steps);

  // Test-time adaptation of those hands (an untrained model's: far from plausible).
  const HandPhysics physics = make_hand_physics(hand->model);
  const PointsXd object_m = pts.points_m();
  double tta_s = 0, pd[2] = {0, 0}, pv[2] = {0, 0};
  for (auto& g : made) {
    ContactMaps targets;
    targets.object = g.object_contact;
    targets.hand = g.hand_contact;
    for (int k = 0; k < 2; ++k) {
      if (k == 1) {
        const auto t1 = std::chrono::steady_clock::now();
        refine_hand(hand->model, physics, bunny, object_m, g.hand, tta_settings(500), &targets);
        tta_s += seconds_since(t1);
      }
      const PointsXf v = pose_hand(hand->model, g.hand).vertices;
      pd[k] += penetration_depth_cm(v, bunny) / samples;
      pv[k] +=
          penetration_volume_cm3(seal_mesh(ObjectMesh{v, hand->model.faces, {}}), bunny) / samples;
    }
  }
  std::printf(
      "test-time adaptation on 1 thread: %.2f s per sample (500 iterations); PD %.2f -> %.2f cm, "
      "PV %.2f -> %.2f cm3 (means over %d samples)\n",
      tta_s / samples, pd[0], pd[1], pv[0], pv[1], samples);
  // The cost grows with the contact maps (L_cyc and L_contact visit every contact point); an
  // untrained model's maps are broad. The same hands again, towards the contact maps of their
  // own poses (Eq. 1's maps: what a contact CVAE that agrees with the hand would give).
  double own_s = 0, sizes[2][2] = {{0, 0}, {0, 0}};
  for (const auto& g : made) {
    sizes[0][0] +=
        std::count(g.object_contact.begin(), g.object_contact.end(), 1) / double(samples);
    sizes[0][1] += std::count(g.hand_contact.begin(), g.hand_contact.end(), 1) / double(samples);
    const PointsXd v = pose_hand(hand->model, g.hand).vertices.cast<double>();
    const ContactMapResult own = compute_contact_maps(object_m, v);
    ContactMaps targets;
    targets.object = own.object;
    targets.hand = own.hand;
    sizes[1][0] += std::count(own.object.begin(), own.object.end(), 1) / double(samples);
    sizes[1][1] += std::count(own.hand.begin(), own.hand.end(), 1) / double(samples);
    ManoParams p = g.hand;
    const auto t1 = std::chrono::steady_clock::now();
    refine_hand(hand->model, physics, bunny, object_m, p, tta_settings(500), &targets);
    own_s += seconds_since(t1);
  }
  std::printf(
      "test-time adaptation towards the hands' own contact maps: %.2f s per sample; contact "
      "points object/hand: predicted %.0f/%.0f, own %.0f/%.0f (of %d/%d)\n",
      own_s / samples, sizes[0][0], sizes[0][1], sizes[1][0], sizes[1][1], c.object_points,
      static_cast<int>(hand->model.num_vertices()));
  fs::remove_all(run);
  return 0;
}
