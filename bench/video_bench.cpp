// Video front-end figures (video issue), each printed as one JSON line for bench/run:
//   freehoi_video_bench make DIR CLIPS             synthetic 240p clips (4 s at 12 fps)
//   freehoi_video_bench split DIR                  each clip on one core: decode, GrabCut masks,
//                                                  period, matching, selection (seconds per
//                                                  clip), pairs found and their mask IoU; the
//                                                  masks' time with the hand in one pass
//   freehoi_video_bench throughput DIR THREADS     the construct graph over DIR (GrabCut masks,
//                                                  SIFT), clips per second
//   freehoi_video_bench memory DIR COPIES THREADS  the construct graph over COPIES labels that
//                                                  all point at DIR's clips (symlinks): peak RSS
//   freehoi_video_bench masks DIR                  GrabCut's masks against synth-clips' true
//                                                  visible masks: mean IoU per kind, over the
//                                                  frames with a box of that kind and over
//                                                  those where hand and object boxes meet;
//                                                  the hand in two passes and in one
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graphs/construct.hpp"
#include "systems/synth/synthetic_clip.hpp"
#include "systems/video/masks.hpp"
#include "systems/video/o2hoi_pairing.hpp"
#include "systems/video/video_reader.hpp"

using namespace freehoi;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const std::string cmd = argv[1], dir = argv[2];
  if (cmd == "make") {
    SyntheticDatasetOptions o;
    o.inputs = input_profile("oracle");  // the baseline figures: exact inputs
    o.out_dir = dir;
    o.mesh_files = {"data/open/meshes/bunny_viz.ply", "data/open/meshes/cat.3ds"};
    o.background_files = {"data/open/images/building.jpg", "data/open/images/home.jpg",
                          "data/open/images/board.jpg"};
    o.clips = argc > 3 ? std::stoi(argv[3]) : 12;
    if (argc > 4) o.clip.frames = std::stoi(argv[4]);
    write_synthetic_dataset(o);
    std::printf("{\"bench\":\"make\",\"clips\":%d}\n", o.clips);
    return 0;
  }
  if (cmd == "split") {
    // All clips, one core; times are per clip. Quality beside them: clips paired, and the
    // mean IoU of M_inpaint with the ground-truth amodal object mask at the chosen frame.
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const auto boxes = read_something_else(dir + "/boxes.json");
    double decode = 0, masks = 0, period = 0, matching = 0, selection = 0, iou = 0, every_masks = 0,
           one_pass_masks = 0;
    int n = 0, paired = 0, computed = 0, all = 0;
    const GrabCutMaskProvider grabcut, one_pass(1, false);
    const SiftMatcher sift;
    for (const auto& [id, b] : boxes) {
      auto t = Clock::now();
      const DecodedClip clip = decode_clip(dir + "/videos/" + id + ".webm");
      decode += since(t);
      ClipMasks m(grabcut, id, clip.frames, &b);
      const PairingResult r = pair_frames(id, clip.frames, m, sift);
      masks += r.masks_s, period += r.period_s, matching += r.matching_s,
          selection += r.selection_s;
      computed += r.masks_computed, all += 2 * static_cast<int>(clip.frames.size());
      // Baseline in the same run: every frame's masks computed first, as a provider without
      // boxes to bound its masks (SAM2 run on the whole clip) would need.
      t = Clock::now();
      pair_frames(id, clip.frames, grabcut.all_masks(id, clip.frames, &b), sift);
      every_masks += since(t);
      // And the masks' time with the hand cut in one pass (GrabCutMaskProvider's separate_hand
      // off), the pairing on demand as above.
      ClipMasks m1(one_pass, id, clip.frames, &b);
      one_pass_masks += pair_frames(id, clip.frames, m1, sift).masks_s;
      ++n;
      if (!r.ok) continue;
      ++paired;
      char name[32];
      std::snprintf(name, sizeof name, "/%05d_object_amodal.png", r.hoi_frame);
      iou += mask_iou(r.inpaint_mask > 0,
                      cv::imread(dir + "/gt/masks/" + id + name, cv::IMREAD_GRAYSCALE) > 0);
    }
    std::printf(
        "{\"bench\":\"split\",\"clips\":%d,\"decode_s\":%f,\"masks_s\":%f,\"period_s\":%f,"
        "\"matching_s\":%f,"
        "\"selection_s\":%f,\"total_s\":%f,\"masks_computed\":%d,\"masks_all_frames\":%d,\"every_"
        "mask_pairing_s\":%f,\"paired\":%d,\"mean_inpaint_iou\":%f,\"masks_s_hand_one_pass\":%f}\n",
        n, decode / n, masks / n, period / n, matching / n, selection / n,
        (decode + masks + period + matching + selection) / n, computed, all, every_masks / n,
        paired, paired ? iou / paired : 0.0, one_pass_masks / n);
    return 0;
  }
  if (cmd == "masks") {
    // GrabCut's masks against the true visible masks, with the hand cut a second time where
    // its box meets the object's (the default) and, as the baseline in the same run, in one
    // pass. FREEHOI_BENCH_PER_CLIP=1 prints each clip's IoU where the boxes meet to stderr.
    const auto boxes = read_something_else(dir + "/boxes.json");
    std::map<std::string, DecodedClip> clips;
    for (const auto& [id, b] : boxes) clips[id] = decode_clip(dir + "/videos/" + id + ".webm");
    for (const bool separate : {false, true}) {
      const GrabCutMaskProvider grabcut(1, separate);
      // [kind][0: every frame with a box of the kind, 1: frames whose hand and object boxes meet]
      double iou[2][2] = {}, count[2][2] = {}, seconds = 0;
      for (const auto& [id, b] : boxes) {
        const DecodedClip& clip = clips.at(id);
        ClipMasks m(grabcut, id, clip.frames, &b);
        double clip_iou[2] = {}, clip_n[2] = {};
        for (int t = 0; t < m.frames(); ++t) {
          const bool meet = m.may_touch(t, 0);
          for (int k = 0; k < 2; ++k) {
            const MaskKind kind = k == 0 ? MaskKind::kHand : MaskKind::kObject;
            if (!m.has_box(t, kind).value_or(false)) continue;
            char name[32];
            std::snprintf(name, sizeof name, "/%05d_%s.png", t, k == 0 ? "hand" : "object");
            const cv::Mat truth =
                cv::imread(dir + "/gt/masks/" + id + name, cv::IMREAD_GRAYSCALE) > 0;
            const double v = mask_iou(m.get(t, kind) > 0, truth);
            iou[k][0] += v, count[k][0] += 1;
            if (meet) iou[k][1] += v, count[k][1] += 1, clip_iou[k] += v, clip_n[k] += 1;
          }
        }
        seconds += m.seconds_computing();
        if (std::getenv("FREEHOI_BENCH_PER_CLIP"))
          std::fprintf(stderr, "%s (%s) boxes meet in %.0f frames: hand %.3f object %.3f\n",
                       id.c_str(), separate ? "two passes" : "one pass", clip_n[1],
                       clip_n[0] ? clip_iou[0] / clip_n[0] : 0.0,
                       clip_n[1] ? clip_iou[1] / clip_n[1] : 0.0);
      }
      auto mean = [&](int k, int j) { return count[k][j] > 0 ? iou[k][j] / count[k][j] : 0.0; };
      std::printf(
          "{\"bench\":\"masks\",\"hand\":\"%s\",\"clips\":%zu,\"hand_iou\":%f,\"object_iou\":%f,"
          "\"hand_iou_boxes_meet\":%f,\"object_iou_boxes_meet\":%f,\"frames_boxes_meet\":%.0f,"
          "\"grabcut_s_per_clip\":%f}\n",
          separate ? "two passes" : "one pass", boxes.size(), mean(0, 0), mean(1, 0), mean(0, 1),
          mean(1, 1), count[1][1], seconds / static_cast<double>(boxes.size()));
    }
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
      fs::create_directories(input + "/masks");
      std::ifstream lin(dir + "/labels.json"), bin(dir + "/boxes.json");
      const auto labels = nlohmann::json::parse(lin), boxes = nlohmann::json::parse(bin);
      // Written entry by entry (no document of all copies in memory: the peak RSS measured
      // below is the process's, and must be the pipeline's).
      std::ofstream lout(input + "/labels.json"), bout(input + "/boxes.json");
      lout << "[";
      bout << "{";
      std::map<std::string, std::string> source_boxes;
      for (const auto& [src, frames] : boxes.items()) source_boxes[src] = frames.dump();
      for (int i = 0; i < copies; ++i) {
        auto e = labels[static_cast<std::size_t>(i) % labels.size()];
        const std::string src = e["id"], id = "copy" + std::to_string(i);
        fs::create_symlink(fs::absolute(dir + "/videos/" + src + ".webm"),
                           input + "/videos/" + id + ".webm");
        if (fs::exists(dir + "/masks/" + src))
          fs::create_symlink(fs::absolute(dir + "/masks/" + src), input + "/masks/" + id);
        e["id"] = id;
        lout << (i ? "," : "") << e.dump();
        bout << (i ? "," : "") << nlohmann::json(id).dump() << ":" << source_boxes.at(src);
      }
      lout << "]";
      bout << "}";
    }
    ConstructOptions o;
    o.input_dir = input;
    o.store_dir = input + "-store-" + std::to_string(threads);
    fs::remove_all(o.store_dir);
    o.run.threads = threads;
    o.run.progress = false;
    if (const char* m = std::getenv("FREEHOI_BENCH_MASKS")) o.masks = m;
    const auto t = Clock::now();
    const ConstructResult r = construct(o);
    const double s = since(t);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf(
        "{\"bench\":\"%s\",\"threads\":%d,\"clips\":%zu,\"paired\":%zu,\"seconds\":%f,\"clips_per_"
        "s\":%f,\"peak_rss_mb\":%f}\n",
        cmd.c_str(), threads, r.written, r.paired, s, r.written / s, ru.ru_maxrss / 1024.0);
    return 0;
  }
  return 2;
}
