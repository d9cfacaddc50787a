#include "systems/video/select_clip.hpp"

#include "components/clip_meta.hpp"
#include "components/failure_categories.hpp"
#include "components/quality.hpp"
#include "engine/failure.hpp"
#include "engine/source_file.hpp"
#include "systems/video/video_reader.hpp"

namespace freehoi {

namespace {

nlohmann::json step_detail(int passed) {
  return {{"step", passed + 1},
          {"step_name", kClipFilterStepNames[static_cast<std::size_t>(passed)]},
          {"passed", passed}};
}

}  // namespace

System make_select_clip_system(std::shared_ptr<const SomethingElseIndex> boxes,
                               const ClipFilterSettings& settings) {
  System s = make_system(
      "select_clip", [boxes, settings](const SourceFile& src, const ClipMeta& meta, Quality& q) {
        const std::optional<ClipBoxes> clip_boxes = boxes->find(meta.video_id);
        const ClipBoxes* b = clip_boxes ? &*clip_boxes : nullptr;
        cv::Size size(0, 0);
        if (b && b->error.empty() && !b->frames.empty()) {
          try {
            size = clip_size(src.path);
          } catch (const std::exception& e) {
            throw ComponentError("SourceFile", e.what(), step_detail(0), kClipFiltered);
          }
        }
        const ClipVerdict v = filter_clip(b, size.width, size.height, settings);
        q.set("filter_steps_passed", v.passed);
        if (v.passed < kClipFilterSteps)
          throw ComponentError("ClipMeta",
                               "filtered out at step " + std::to_string(v.passed + 1) + " (" +
                                   kClipFilterStepNames[static_cast<std::size_t>(v.passed)] +
                                   "): " + v.reason,
                               step_detail(v.passed), kClipFiltered);
      });
  s.settings = settings_to_json(settings);
  return s;
}

int filter_steps_passed(const Failure* f) {
  if (!f || f->category != kClipFiltered) return kClipFilterSteps;
  const auto detail = nlohmann::json::parse(f->detail, nullptr, false);
  if (detail.is_object() && detail.contains("passed") && detail["passed"].is_number_integer())
    return detail["passed"].get<int>();
  return 0;
}

}  // namespace freehoi
