// Video front-end figures (video issue), each printed as one JSON line for bench/run:
//   freehoi_video_bench make DIR CLIPS             synthetic 240p clips (4 s at 12 fps)
//   freehoi_video_bench split DIR                  one clip on one core: decode, GrabCut masks,
//                                                  period, matching, selection (seconds)
//   freehoi_video_bench throughput DIR THREADS     the construct graph over DIR (GrabCut masks,
//                                                  SIFT), clips per second
//   freehoi_video_bench memory DIR COPIES THREADS  the construct graph over COPIES labels that
//                                                  all point at DIR's clips (symlinks): peak RSS
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graphs/construct.hpp"
#include "systems/synth/synthetic_clip.hpp"
#include "systems/video/masks.hpp"
#include "systems/video/o2hoi_pairing.hpp"
#include "systems/video/video_reader.hpp"

using namespace freehoi;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const std::string cmd = argv[1], dir = argv[2];
  if (cmd == "make") {
    SyntheticDatasetOptions o;
    o.out_dir = dir;
    o.mesh_files = {"data/open/meshes/bunny_viz.ply", "data/open/meshes/cat.3ds"};
    o.background_files = {"data/open/images/building.jpg", "data/open/images/home.jpg", "data/open/images/board.jpg"};
    o.clips = argc > 3 ? std::stoi(argv[3]) : 12;
    write_synthetic_dataset(o);
    std::printf("{\"bench\":\"make\",\"clips\":%d}\n", o.clips);
    return 0;
  }
  if (cmd == "split") {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const auto boxes = read_something_else(dir + "/boxes.json");
    double decode = 0, masks = 0, period = 0, matching = 0, selection = 0;
    int n = 0;
    for (const auto& [id, b] : boxes) {
      auto t = Clock::now();
      const DecodedClip clip = decode_clip(dir + "/videos/" + id + ".webm");
      decode += since(t);
      t = Clock::now();
      const auto m = GrabCutMaskProvider().masks(id, clip.frames, &b);
      masks += since(t);
      const PairingResult r = pair_frames(id, clip.frames, m, SiftMatcher());
      period += r.masks_period_s, matching += r.matching_s, selection += r.selection_s;
      if (++n == 3) break;
    }
    std::printf("{\"bench\":\"split\",\"clips\":%d,\"decode_s\":%f,\"masks_s\":%f,\"period_s\":%f,\"matching_s\":%f,\"selection_s\":%f}\n", n,
                decode / n, masks / n, period / n, matching / n, selection / n);
    return 0;
  }
  if (cmd == "throughput" || cmd == "memory") {
    const int copies = cmd == "memory" ? std::stoi(argv[3]) : 0;
    const int threads = std::stoi(argv[cmd == "memory" ? 4 : 3]);
    std::string input = dir;
    if (cmd == "memory") {
      // COPIES labels over the same few clips: many entities, bounded work per entity.
      input = dir + "-x" + std::to_string(copies);
      fs::remove_all(input);
      fs::create_directories(input + "/videos");
      std::ifstream lin(dir + "/labels.json"), bin(dir + "/boxes.json");
      const auto labels = nlohmann::json::parse(lin), boxes = nlohmann::json::parse(bin);
      nlohmann::json l2 = nlohmann::json::array(), b2 = nlohmann::json::object();
      for (int i = 0; i < copies; ++i) {
        auto e = labels[static_cast<std::size_t>(i) % labels.size()];
        const std::string src = e["id"], id = "copy" + std::to_string(i);
        fs::create_symlink(fs::absolute(dir + "/videos/" + src + ".webm"), input + "/videos/" + id + ".webm");
        b2[id] = boxes[src];
        e["id"] = id;
        l2.push_back(e);
      }
      std::ofstream(input + "/labels.json") << l2.dump();
      std::ofstream(input + "/boxes.json") << b2.dump();
    }
    ConstructOptions o;
    o.input_dir = input;
    o.store_dir = input + "-store-" + std::to_string(threads);
    fs::remove_all(o.store_dir);
    o.threads = threads;
    o.progress = false;
    const auto t = Clock::now();
    const ConstructResult r = construct(o);
    const double s = since(t);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("{\"bench\":\"%s\",\"threads\":%d,\"clips\":%zu,\"paired\":%zu,\"seconds\":%f,\"clips_per_s\":%f,\"peak_rss_mb\":%f}\n", cmd.c_str(),
                threads, r.written, r.paired, s, r.written / s, ru.ru_maxrss / 1024.0);
    return 0;
  }
  return 2;
}
