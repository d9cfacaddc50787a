#include "graphs/construct.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "components/catalog.hpp"
#include "components/clip_meta.hpp"
#include "components/failure.hpp"
#include "components/frame_pair.hpp"
#include "components/masks.hpp"
#include "components/quality.hpp"
#include "components/source_file.hpp"
#include "engine/cancellation.hpp"
#include "engine/progress.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_writer.hpp"
#include "systems/video/annotations.hpp"
#include "systems/video/json_entries.hpp"
#include "systems/video/something_else_index.hpp"
#include "systems/video/video_reader.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

std::string find_video(const std::string& dir, const std::string& id) {
  for (const char* ext : {".webm", ".mp4", ".avi", ".mkv", ".mov"}) {
    const fs::path p = fs::path(dir) / (id + ext);
    if (fs::exists(p)) return p.string();
  }
  if (fs::is_directory(fs::path(dir) / id)) return (fs::path(dir) / id).string();
  return (fs::path(dir) / (id + ".webm")).string();  // missing: decoding reports it
}

// The clips of labels.json in file order, one entry parsed per clip pulled: the source holds
// byte ranges, not labels, so its memory does not grow with the dataset.
class ClipSource final : public EntitySource {
 public:
  ClipSource(const ConstructOptions& o, const ActionGroups& groups, const std::unordered_set<std::string>& done, ConstructResult& r)
      : labels_path_(o.input_dir + "/labels.json"),
        videos_dir_(o.input_dir + "/videos"),
        entries_(scan_json_entries(labels_path_, JsonTop::kList, "SSv2 labels")),
        groups_(groups),
        done_(done),
        r_(r) {}
  bool next(EntityRecord& out) override {
    while (next_ < entries_.size()) {
      const std::size_t i = next_++;
      std::string why;
      std::optional<Ssv2Label> l;
      try {
        l = parse_ssv2_label(read_json_entry(labels_path_, entries_[i]), &why);
      } catch (const std::runtime_error& e) {
        why = e.what();
      }
      if (!l) {
        r_.label_errors.push_back("entry " + std::to_string(i) + ": " + why);
        continue;
      }
      ++r_.labelled;
      SourceFile src{"ssv2/" + l->id, find_video(videos_dir_, l->id), l->placeholders.empty() ? "" : l->placeholders[0]};
      if (done_.count(src.key)) {
        ++r_.skipped;
        continue;
      }
      ClipMeta meta;
      meta.video_id = l->id;
      meta.template_label = l->template_label;
      meta.object_noun = src.category;
      try {
        meta.label = short_caption(l->template_label, l->placeholders);
      } catch (const std::invalid_argument&) {
        meta.label = l->label;  // the file's own label when slots and placeholders disagree
      }
      if (const auto g = groups_.group_of(l->template_label)) meta.action_group = *g;
      else unknown_.insert(l->template_label);
      out.set_id(entity_id_from_key(src.key));
      out.emplace(std::move(src));
      out.emplace(std::move(meta));
      return true;
    }
    return false;
  }
  // Entries not yet finished (a resumed run skips at most done.size() of them).
  std::int64_t size_hint() const override {
    return static_cast<std::int64_t>(entries_.size() - std::min(entries_.size(), done_.size()));
  }
  std::vector<std::string> unknown_templates() const { return {unknown_.begin(), unknown_.end()}; }

 private:
  std::string labels_path_, videos_dir_;
  std::vector<JsonEntry> entries_;
  const ActionGroups& groups_;
  const std::unordered_set<std::string>& done_;
  ConstructResult& r_;
  std::size_t next_ = 0;
  std::set<std::string> unknown_;
};

std::vector<std::uint8_t> png(const cv::Mat& m) {
  std::vector<std::uint8_t> out;
  cv::imencode(".png", m, out);
  return out;
}

cv::Mat overlay(const cv::Mat& frame, const cv::Mat& mask, const cv::Scalar& colour) {
  cv::Mat out = frame.clone(), tint(frame.size(), frame.type(), colour);
  cv::Mat blended;
  cv::addWeighted(frame, 0.45, tint, 0.55, 0, blended);
  blended.copyTo(out, mask);
  return out;
}

// Reference frame | chosen frame | reference with its object mask | chosen frame with hand (red)
// and object (green) masks | chosen frame with M_inpaint (blue).
void write_contact_sheet(const std::string& path, const FramePair& fp, const Masks& m) {
  const cv::Mat ref = cv::imdecode(fp.ref_png, cv::IMREAD_COLOR), hoi = cv::imdecode(fp.hoi_png, cv::IMREAD_COLOR);
  const cv::Mat mref = cv::imdecode(m.ref_object_png, cv::IMREAD_GRAYSCALE), mobj = cv::imdecode(m.hoi_object_png, cv::IMREAD_GRAYSCALE);
  const cv::Mat mhand = cv::imdecode(m.hoi_hand_png, cv::IMREAD_GRAYSCALE), minp = cv::imdecode(m.inpaint_png, cv::IMREAD_GRAYSCALE);
  std::vector<cv::Mat> tiles = {ref, hoi, overlay(ref, mref, {0, 200, 0}), overlay(overlay(hoi, mobj, {0, 200, 0}), mhand, {0, 0, 220}),
                                overlay(hoi, minp, {220, 80, 0})};
  const std::vector<std::string> captions = {"ref " + std::to_string(fp.ref_frame), "hoi " + std::to_string(fp.hoi_frame), "M_ref",
                                             "masks at hoi", "M_inpaint"};
  for (std::size_t i = 0; i < tiles.size(); ++i)
    cv::putText(tiles[i], captions[i], {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1);
  cv::Mat sheet;
  cv::hconcat(tiles, sheet);
  cv::imwrite(path, sheet);
}

class ConstructSink final : public EntitySink {
 public:
  ConstructSink(StoreWriter& w, Progress& p, ConstructResult& r, std::string sheets) : w_(w), p_(p), r_(r), sheets_(std::move(sheets)) {}
  void consume(EntityRecord& e) override {
    w_.add(e);
    p_.tick();
    ++r_.written;
    int passed = kClipFilterSteps;
    if (const auto* f = e.find<Failure>()) {
      ++r_.failed;
      if (f->system == "select_clip") passed = std::stoi(f->message.substr(f->message.rfind("passed ") + 7));
    } else if (!e.find<Quality>()) {
      passed = 0;
    }
    for (int k = 0; k < passed; ++k) ++r_.remaining[static_cast<std::size_t>(k)];
    const auto* fp = e.find<FramePair>();
    const auto* m = e.find<Masks>();
    if (fp && m && !e.find<Failure>()) {
      ++r_.paired;
      if (!sheets_.empty()) write_contact_sheet(sheets_ + "/" + e.find<ClipMeta>()->video_id + ".png", *fp, *m);
    }
  }

 private:
  StoreWriter& w_;
  Progress& p_;
  ConstructResult& r_;
  std::string sheets_;
};

}  // namespace

std::string ConstructResult::filter_table() const {
  std::ostringstream o;
  o << "| step | criterion | clips remaining |\n|---|---|---:|\n| 0 | labelled clips (input) | " << labelled - skipped << " |\n";
  for (int k = 0; k < kClipFilterSteps; ++k)
    o << "| " << k + 1 << " | " << kClipFilterStepNames[static_cast<std::size_t>(k)] << " | " << remaining[static_cast<std::size_t>(k)] << " |\n";
  o << "| - | O2HOI pair found | " << paired << " |\n";
  return o.str();
}

ConstructResult construct(const ConstructOptions& o) {
  ConstructResult result;
  const ActionGroups groups(o.action_groups);
  const auto boxes = std::make_shared<const SomethingElseIndex>(o.input_dir + "/boxes.json");
  std::shared_ptr<const MaskProvider> masks;
  if (o.masks == "grabcut") masks = std::make_shared<GrabCutMaskProvider>();
  else masks = std::make_shared<MaskDirectoryProvider>(o.masks == "files" ? o.input_dir + "/masks" : o.masks);
  std::shared_ptr<const CorrespondenceProvider> matcher;
  if (o.matches == "sift") matcher = std::make_shared<SiftMatcher>();
  else matcher = std::make_shared<CorrespondenceFileProvider>(o.matches);
  if (!o.contact_sheets_dir.empty()) fs::create_directories(o.contact_sheets_dir);

  StoreWriter writer(o.store_dir, component_catalog(), o.resume ? OpenMode::kAppend : OpenMode::kCreate, o.write);
  const std::unordered_set<std::string> done = writer.finished_keys();
  ClipSource source(o, groups, done, result);
  Scheduler scheduler;
  const ClipFilterSettings filter = o.filter;
  System select = make_system("select_clip", [boxes, filter](const SourceFile& src, const ClipMeta& meta, Quality& q) {
    const std::optional<ClipBoxes> clip_boxes = boxes->find(meta.video_id);
    const ClipBoxes* b = clip_boxes ? &*clip_boxes : nullptr;
    cv::Size size(0, 0);
    if (b && b->error.empty() && !b->frames.empty()) {
      try {
        size = clip_size(src.path);
      } catch (const std::exception& e) {
        throw ComponentError("SourceFile", std::string(e.what()) + " (passed 0 steps)");
      }
    }
    const ClipVerdict v = filter_clip(b, size.width, size.height, filter);
    q.set("filter_steps_passed", v.passed);
    if (v.passed < kClipFilterSteps)
      throw ComponentError("ClipMeta", "filtered out at step " + std::to_string(v.passed + 1) + " (" + v.reason + "); passed " + std::to_string(v.passed));
  });
  select.settings_json = filter.to_json();
  scheduler.add(select);
  const PairingSettings pairing = o.pairing;
  System pair = make_system("pair_o2hoi", [boxes, masks, matcher, pairing](const SourceFile& src, const ClipMeta& meta, const Quality&,
                                                                            FramePair& fp, Masks& out) {
    DecodedClip clip;
    try {
      clip = decode_clip(src.path);
    } catch (const std::exception& e) {
      throw ComponentError("SourceFile", e.what());
    }
    const std::optional<ClipBoxes> b = boxes->find(meta.video_id);
    if (b && !b->frames.empty() && b->frames.back().index >= static_cast<int>(clip.frames.size()))
      throw ComponentError("ClipMeta", "boxes annotate frame " + std::to_string(b->frames.back().index + 1) + ", the video has " +
                                           std::to_string(clip.frames.size()) + " frames");
    ClipMasks m(*masks, meta.video_id, clip.frames, b ? &*b : nullptr);
    PairingResult r;
    try {
      r = pair_frames(meta.video_id, clip.frames, m, *matcher, pairing);
    } catch (const std::runtime_error& e) {
      throw ComponentError("Masks", e.what());  // an unreadable mask file
    }
    if (!r.ok) throw ComponentError("FramePair", r.reason);
    fp.ref_frame = r.ref_frame;
    fp.hoi_frame = r.hoi_frame;
    fp.ref_png = png(clip.frames[static_cast<std::size_t>(r.ref_frame)]);
    fp.hoi_png = png(clip.frames[static_cast<std::size_t>(r.hoi_frame)]);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) fp.affine_hoi(i, j) = static_cast<float>(r.affine_hoi.at<double>(i, j));
    fp.candidate_frames.assign(r.candidates.begin(), r.candidates.end());
    fp.angle_deg.assign(r.angle_deg.begin(), r.angle_deg.end());
    fp.iou.assign(r.iou.begin(), r.iou.end());
    out.ref_object_png = png(m.object(r.ref_frame));
    out.hoi_object_png = png(m.object(r.hoi_frame));
    out.hoi_hand_png = png(m.hand(r.hoi_frame));
    out.inpaint_png = png(r.inpaint_mask);
  });
  pair.settings_json = "{\"pairing\":" + pairing.to_json() + ",\"masks\":\"" + masks->name() + "\",\"matches\":\"" + matcher->name() + "\"}";
  scheduler.add(pair);
  Progress progress("construct", source.size_hint(), 1.0, o.progress);
  ConstructSink sink(writer, progress, result, o.contact_sheets_dir);
  RunOptions run;
  run.threads = o.threads;
  run.max_in_flight = o.max_in_flight;
  run.batch = 1;  // clips are heavy: one per message keeps all cores busy
  run.should_stop = [] { return interrupted(); };
  scheduler.run_streaming(source, sink, run);
  writer.close();
  progress.finish();
  result.interrupted = interrupted();
  result.unknown_templates = source.unknown_templates();
  // The run's filter counts beside the shards (the store keeps the per-clip verdicts).
  nlohmann::json report{{"labelled", result.labelled}, {"skipped", result.skipped}, {"written", result.written},
                        {"paired", result.paired}, {"failed", result.failed}, {"unknown_templates", result.unknown_templates},
                        {"filter_settings", nlohmann::json::parse(o.filter.to_json())}, {"pairing_settings", nlohmann::json::parse(o.pairing.to_json())}};
  for (int k = 0; k < kClipFilterSteps; ++k)
    report["remaining_after_step"][kClipFilterStepNames[static_cast<std::size_t>(k)]] = result.remaining[static_cast<std::size_t>(k)];
  std::ofstream(o.store_dir + "/construct_report.json") << report.dump(2);
  std::ofstream(o.store_dir + "/construct_report.md") << result.filter_table();
  return result;
}

}  // namespace freehoi
