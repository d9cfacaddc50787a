#include "systems/video/clip_filter.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

namespace freehoi {

const std::array<const char*, kClipFilterSteps> kClipFilterStepNames = {
    "annotated",           "single hand",       "single object",
    "minimum object size", "object visibility", "frame stability"};

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

bool overlap(const Box2D& a, const Box2D& b, double d) {
  return a.x1 - d < b.x2 + d && b.x1 - d < a.x2 + d && a.y1 - d < b.y2 + d && b.y1 - d < a.y2 + d;
}

}  // namespace

ClipVerdict filter_clip(const ClipBoxes* boxes, int W, int H, const ClipFilterSettings& s) {
  ClipVerdict v;
  auto stop = [&](const std::string& why) {
    v.reason = std::string(kClipFilterStepNames[static_cast<std::size_t>(v.passed)]) + ": " + why;
    return v;
  };
  if (!boxes) return stop("no Something-Else boxes for this clip");
  if (!boxes->error.empty()) return stop("boxes unusable: " + boxes->error);
  if (boxes->frames.empty()) return stop("no annotated frames");
  // A box beyond the image (more than the border margin) is an annotation that does not
  // belong to this video: the clip is not usable at all.
  for (const auto& f : boxes->frames)
    for (const auto& b : f.boxes)
      if (b.x1 < -s.border_margin_px || b.y1 < -s.border_margin_px ||
          b.x2 > W + s.border_margin_px || b.y2 > H + s.border_margin_px) {
        char why[200];
        std::snprintf(why, sizeof why,
                      "box of %s (%.1f, %.1f)-(%.1f, %.1f) outside the %dx%d image in frame %d",
                      b.category.c_str(), b.x1, b.y1, b.x2, b.y2, W, H, f.index);
        return stop(why);
      }
  v.passed = 1;
  int hand_frames = 0;
  std::set<std::string> objects;
  for (const auto& f : boxes->frames) {
    int hands = 0;
    for (const auto& b : f.boxes) {
      if (b.is_hand())
        ++hands;
      else
        objects.insert(b.category);
    }
    if (hands > 1)
      return stop(std::to_string(hands) + " hands in frame " + std::to_string(f.index));
    hand_frames += hands;
  }
  if (hand_frames == 0) return stop("no hand in any frame");
  v.passed = 2;
  if (objects.size() != 1) return stop(std::to_string(objects.size()) + " object categories");
  for (const auto& f : boxes->frames) {
    int objs = 0;
    for (const auto& b : f.boxes) objs += !b.is_hand();
    if (objs > 1)
      return stop(std::to_string(objs) + " object boxes in frame " + std::to_string(f.index));
  }
  v.passed = 3;
  std::vector<double> sides, areas;
  int border = 0, with_object = 0;
  for (const auto& f : boxes->frames)
    for (const auto& b : f.boxes) {
      if (b.is_hand()) continue;
      ++with_object;
      sides.push_back(std::min(b.width(), b.height()));
      areas.push_back(b.area());
      if (b.x1 <= s.border_margin_px || b.y1 <= s.border_margin_px ||
          b.x2 >= W - s.border_margin_px || b.y2 >= H - s.border_margin_px)
        ++border;
    }
  if (median(sides) < s.min_object_side_px)
    return stop("object's median shorter side " + std::to_string(median(sides)) + " px < " +
                std::to_string(s.min_object_side_px));
  v.passed = 4;
  if (median(areas) > s.max_object_area_frac * W * H)
    return stop("object covers more than " + std::to_string(s.max_object_area_frac) +
                " of the image");
  if (border > s.max_border_frac * with_object)
    return stop("object touches the image border in " + std::to_string(border) + " of " +
                std::to_string(with_object) + " frames");
  v.passed = 5;
  // Interaction: frames whose dilated hand and object boxes overlap; object-only: object, no
  // overlap.
  int best_len = 0, run = 0, best_end = -1, prev = -2;
  std::vector<std::pair<int, bool>> state;  // frame, interacting
  for (const auto& f : boxes->frames) {
    const Box2D* hand = nullptr;
    const Box2D* obj = nullptr;
    for (const auto& b : f.boxes) (b.is_hand() ? hand : obj) = &b;
    if (!obj) continue;
    const bool touching = hand && overlap(*hand, *obj, s.box_dilate_px);
    state.emplace_back(f.index, touching);
    run = touching ? (f.index == prev + 1 ? run + 1 : 1) : 0;
    prev = touching ? f.index : -2;
    if (run > best_len) best_len = run, best_end = f.index;
  }
  if (best_len < s.min_interaction_frames)
    return stop("no interaction period of " + std::to_string(s.min_interaction_frames) +
                " consecutive frames");
  const int first = best_end - best_len + 1;
  const bool object_only = std::any_of(state.begin(), state.end(), [&](const auto& p) {
    return !p.second && (p.first < first || p.first > best_end);
  });
  if (!object_only) return stop("no object-only frame before or after the interaction period");
  v.passed = 6;
  return v;
}

}  // namespace freehoi
