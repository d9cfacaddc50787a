// Reconstruction figures (reconstruction issue): N synthetic clips (synth-clips with its
// adapter files) through construct, then reconstruct on 1 and on 2 threads, timed in PAIRS
// interleaved pairs (1 then 2 threads, then 2 then 1, ...: drift of a shared machine's speed
// falls on both sides); the recovery table (mean and median of each figure of recovery.hpp)
// of the reconstructed clips;
// the process's peak resident memory; and, in the same run, the recovery of the paper's stage 3
// (2 threads, hand_depth off: L_icp and the contact zone's ICP initialisation place the hand,
// not the depth map) as its baseline; and the recovery of the same clips with realistic inputs
// (synth-clips --inputs realistic, GrabCut masks), without depth and with relative depth, beside
// the oracle's. Usage:
//   freehoi_recon_bench DIR N [PAIRS]   prints one JSON object (the tables on stderr);
//                                        PAIRS defaults to 3
// The timings exclude synth-clips and construct. "speedup_1_to_2" is the median over the pairs
// of (1-thread wall time / 2-thread wall time), each pair's runs back to back; "per_sample_s"
// is the median 1-thread wall time over the clips that reached reconstruct (construct's
// pairs); "cpu_seconds_*_runs" are each run's CPU time (user + system, all threads; on a VM
// it also counts time the host took the core away). A single pair on this 2-core VM gave 1.67x
// and 2.58x on one day: one run disturbed is enough to move it, hence the pairs and the median.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/construct.hpp"
#include "graphs/reconstruct.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/synth/recovery.hpp"
#include "systems/synth/synthetic_clip.hpp"

using namespace freehoi;

namespace {

// The median (the mean of the middle two for an even count); values is not empty.
double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  return values.size() % 2 ? values[m] : (values[m - 1] + values[m]) / 2;
}

// The process's CPU time so far (user + system, seconds, all threads).
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: freehoi_recon_bench DIR N [PAIRS]\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const std::string dir = argv[1];
  const int n = std::stoi(argv[2]);
  const int pairs = argc > 3 ? std::stoi(argv[3]) : 3;
  if (n < 1 || pairs < 1) {
    std::fprintf(stderr, "freehoi_recon_bench: N and PAIRS must be at least 1\n");
    return 2;
  }
  fs::remove_all(dir);
  SyntheticDatasetOptions syn;
  syn.inputs = input_profile("oracle");  // the baseline figures: exact inputs
  syn.out_dir = dir + "/clips";
  syn.clips = n;
  syn.mesh_files = open_clip_meshes();
  syn.background_files = {data_path("open/images/building.jpg"), data_path("open/images/home.jpg")};
  write_synthetic_dataset(syn);
  ConstructOptions con;
  con.input_dir = syn.out_dir;
  con.store_dir = dir + "/con";
  con.masks = "files";
  con.run.progress = false;
  const std::size_t paired = construct(con).paired;
  // The setup's files (3,000 PNGs, videos, the store) on disk before the first timed run. The
  // first 1-thread run after the setup took 101-103 s of CPU against 81 s for the others, in
  // two runs of this bench (the same results to the digit), with synth-clips and
  // construct in this process or in a child; with this sync, 80.9 s.
  sync();
  ReconstructOptions o;
  o.construct_store = con.store_dir;
  use_synthetic_clip_adapters(o, syn.out_dir);
  o.run.progress = false;
  std::map<int, std::vector<double>> seconds;  // threads -> wall time of each pair's run
  std::map<int, std::vector<double>> cpu;      // threads -> CPU time of each pair's run
  std::vector<double> speedups;                // per pair: 1-thread / 2-thread
  std::size_t reconstructed = 0;
  for (int pair = 0; pair < pairs; ++pair) {
    const int first = pair % 2 == 0 ? 1 : 2;
    for (int threads : {first, 3 - first}) {
      o.run.threads = threads;
      o.store_dir = dir + "/rec" + std::to_string(threads);
      fs::remove_all(o.store_dir);
      const auto t0 = std::chrono::steady_clock::now();
      const double cpu0 = cpu_seconds();
      reconstructed = reconstruct(o).reconstructed;
      seconds[threads].push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      cpu[threads].push_back(cpu_seconds() - cpu0);
    }
    speedups.push_back(seconds[1].back() / seconds[2].back());
    std::fprintf(stderr,
                 "pair %d: 1 thread %.1f s (CPU %.1f s), 2 threads %.1f s (CPU %.1f s), %.2fx\n",
                 pair + 1, seconds[1].back(), cpu[1].back(), seconds[2].back(), cpu[2].back(),
                 speedups.back());
  }
  o.hand_object.hand_depth = false;
  o.store_dir = dir + "/rec_paper_stage3";
  const std::size_t reconstructed_paper = reconstruct(o).reconstructed;
  const auto model = load_hand_model("builtin-right");
  const RecoveryTable table = recovery_table(dir + "/rec1", syn.out_dir, model);
  const RecoveryTable paper = recovery_table(o.store_dir, syn.out_dir, model);
  std::fprintf(stderr,
               "%s\nthe paper's stage 3 (no hand depth: L_icp and the contact zone's ICP):\n%s",
               table.markdown().c_str(), paper.markdown().c_str());
  // The same clips as the real tools would give them (synth-clips --inputs realistic) on the
  // default path (GrabCut masks), without depth and with relative depth: the rows the oracle's
  // figures stand beside. 2 threads; each row's wall time is reported, not its thread scaling.
  // With "mediapipe", the hand comes from MediaPipe Hands on the interaction frame alone (the
  // default without --hands and --keypoints), not from the HaMeR and OpenPose files.
  // With several_starts, camera alignment runs from several starts and rejects an ambiguous
  // pose (alignment_starts.hpp; off by default): against the default row on the same clips.
  auto realistic = [&](const std::string& name, const std::string& depth,
                       const std::string& hands = "files", bool several_starts = false) {
    SyntheticDatasetOptions r = syn;
    r.inputs = input_profile("realistic");
    r.inputs.depth = depth;
    r.out_dir = dir + "/clips-" + name;
    write_synthetic_dataset(r);
    ConstructOptions c = con;
    c.input_dir = r.out_dir;
    c.store_dir = dir + "/con-" + name;
    c.masks = "grabcut";
    construct(c);
    ReconstructOptions ro;
    ro.construct_store = c.store_dir;
    use_synthetic_clip_adapters(ro, r.out_dir);
    if (hands == "mediapipe") ro.hands_dir.clear(), ro.keypoints_dir = kMediapipeKeypoints;
    ro.alignment.several_starts = several_starts;
    ro.run.progress = false;
    ro.run.threads = 2;
    ro.store_dir = dir + "/rec-" + name;
    const auto t0 = std::chrono::steady_clock::now();
    reconstruct(ro);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const RecoveryTable t = recovery_table(ro.store_dir, r.out_dir, model);
    std::fprintf(stderr, "\nrealistic inputs, GrabCut masks, %s:\n%s", name.c_str(),
                 t.markdown().c_str());
    nlohmann::json j = t.json();
    j["reconstructed_share"] = static_cast<double>(t.samples.size()) / n;
    j["seconds_2_threads"] = wall;
    return j;
  };
  const nlohmann::json no_depth = realistic("no-depth", "none");
  const nlohmann::json no_depth_several_starts =
      realistic("no-depth-several-starts", "none", "files", true);
  const nlohmann::json relative_depth = realistic("relative-depth", "relative");
  const nlohmann::json mediapipe = realistic("mediapipe-no-depth", "none", "mediapipe");
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const nlohmann::json out{
      {"clips", n},
      {"paired", paired},
      {"reconstructed", reconstructed},
      {"pairs", pairs},
      {"seconds_1_thread", median(seconds[1])},
      {"seconds_2_threads", median(seconds[2])},
      {"seconds_1_thread_runs", seconds[1]},
      {"seconds_2_threads_runs", seconds[2]},
      {"cpu_seconds_1_thread_runs", cpu[1]},
      {"cpu_seconds_2_threads_runs", cpu[2]},
      {"per_sample_s", median(seconds[1]) / static_cast<double>(std::max<std::size_t>(1, paired))},
      {"speedup_1_to_2", median(speedups)},
      {"speedup_pairs", speedups},
      {"peak_rss_mb", static_cast<double>(ru.ru_maxrss) / 1024.0},
      {"recovery", table.json()},
      {"reconstructed_paper_stage3", reconstructed_paper},
      {"recovery_paper_stage3", paper.json()},
      {"realistic_no_depth", no_depth},
      {"realistic_no_depth_several_starts", no_depth_several_starts},
      {"realistic_relative_depth", relative_depth},
      {"realistic_mediapipe_no_depth", mediapipe}};
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
