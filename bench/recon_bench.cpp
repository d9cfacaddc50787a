// Reconstruction figures (reconstruction issue): N synthetic clips (synth-clips with its
// adapter files) through construct, then reconstruct on 1 and on 2 threads, timed; the
// recovery table (mean and median of each figure of recovery.hpp) of the reconstructed clips;
// the process's peak resident memory; and, in the same run, the recovery of the paper's stage 3
// (2 threads, hand_depth off: L_icp and the contact zone's ICP initialisation place the hand,
// not the depth map) as its baseline. Usage:
//   freehoi_recon_bench DIR N     prints one JSON object (and the table on stderr)
// The timings exclude synth-clips and construct; "per_sample_s" is reconstruct's wall time on
// one thread over the clips that reached it (construct's pairs).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/construct.hpp"
#include "graphs/reconstruct.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/synth/recovery.hpp"
#include "systems/synth/synthetic_clip.hpp"

using namespace freehoi;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: freehoi_recon_bench DIR N\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const std::string dir = argv[1];
  const int n = std::stoi(argv[2]);
  fs::remove_all(dir);
  SyntheticDatasetOptions syn;
  syn.out_dir = dir + "/clips";
  syn.clips = n;
  syn.mesh_files = open_clip_meshes();
  syn.background_files = {data_path("open/images/building.jpg"), data_path("open/images/home.jpg")};
  write_synthetic_dataset(syn);
  ConstructOptions con;
  con.input_dir = syn.out_dir;
  con.store_dir = dir + "/con";
  con.masks = "files";
  con.progress = false;
  const std::size_t paired = construct(con).paired;
  ReconstructOptions o;
  o.construct_store = con.store_dir;
  use_synthetic_clip_adapters(o, syn.out_dir);
  o.progress = false;
  std::map<int, double> seconds;
  std::size_t reconstructed = 0;
  for (int threads : {1, 2}) {
    o.threads = threads;
    o.store_dir = dir + "/rec" + std::to_string(threads);
    const auto t0 = std::chrono::steady_clock::now();
    reconstructed = reconstruct(o).reconstructed;
    seconds[threads] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const nlohmann::json out{
      {"clips", n},
      {"paired", paired},
      {"reconstructed", reconstructed},
      {"seconds_1_thread", seconds[1]},
      {"seconds_2_threads", seconds[2]},
      {"per_sample_s", seconds[1] / static_cast<double>(std::max<std::size_t>(1, paired))},
      {"speedup_1_to_2", seconds[1] / seconds[2]},
      {"peak_rss_mb", static_cast<double>(ru.ru_maxrss) / 1024.0},
      {"recovery", table.json()},
      {"reconstructed_paper_stage3", reconstructed_paper},
      {"recovery_paper_stage3", paper.json()}};
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
