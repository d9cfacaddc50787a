// Clip selection (appendix, table "multi-stage filtering pipeline"): six steps, each keeping the
// clips that pass it; a clip's verdict is how many steps it passed and, if it stopped, why.
//   1 annotated      Something-Else boxes exist for the clip, parse, and lie inside the image
//                    (border_margin_px of slack)
//   2 single hand    at least one frame has a hand, no frame has two
//   3 single object  exactly one object category, at most one object box per frame
//   4 object size    median of the object box's shorter side >= min_object_side_px
//   5 visibility     median object box area <= max_object_area_frac of the image, and the box
//                    touches the image border in at most max_border_frac of its frames
//   6 stability      an interaction period (dilated hand and object boxes overlapping in at
//                    least min_interaction_frames consecutive frames) and an object-only frame
//                    (object box, no overlapping hand) before or after it
// Thresholds are settings (recorded in Provenance); the paper gives no numbers for them.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "systems/video/annotations.hpp"

namespace freehoi {

struct ClipFilterSettings {
  double min_object_side_px = 24;
  double max_object_area_frac = 0.5;
  double border_margin_px = 2;
  double max_border_frac = 0.25;
  double box_dilate_px = 6;
  int min_interaction_frames = 2;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("min_object_side_px", s.min_object_side_px,
      "step 4: the object box's median shorter side, px, at least");
    v("max_object_area_frac", s.max_object_area_frac,
      "step 5: the object box's median area / image area, at most");
    v("border_margin_px", s.border_margin_px,
      "px from the image border that counts as touching it (step 5)");
    v("max_border_frac", s.max_border_frac,
      "step 5: share of the object's frames it may touch the border in");
    v("box_dilate_px", s.box_dilate_px, "step 6: px the boxes grow to test hand-object overlap");
    v("min_interaction_frames", s.min_interaction_frames,
      "step 6: frames of hand-object overlap needed");
  }
};

constexpr int kClipFilterSteps = 6;
extern const std::array<const char*, kClipFilterSteps> kClipFilterStepNames;

struct ClipVerdict {
  int passed = 0;      // steps passed, 0..6 (6 = selected)
  std::string reason;  // why the next step failed; empty when selected
};

ClipVerdict filter_clip(const ClipBoxes* boxes, int image_width, int image_height,
                        const ClipFilterSettings& settings = {});

}  // namespace freehoi
