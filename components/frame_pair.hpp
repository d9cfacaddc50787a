// FramePair: the O2HOI frame pair of a clip (paper §3.1): an object-only reference frame, the
// chosen interaction frame, and the affine map between them with the per-frame series the
// selection rule looked at.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/field.hpp"

namespace freehoi {

struct FramePair {
  static constexpr const char* kName = "FramePair";
  static constexpr int kVersion = 1;

  std::int32_t ref_frame = -1;            // index of the object-only frame
  std::int32_t hoi_frame = -1;            // index of the chosen interaction frame
  std::vector<std::uint8_t> ref_png;      // encoded PNG of the reference frame
  std::vector<std::uint8_t> hoi_png;      // encoded PNG of the interaction frame
  Mat23f affine_hoi = Mat23f::Zero();     // A_hoi: reference pixels -> interaction pixels
  std::vector<std::int32_t> candidate_frames;  // frames the rule evaluated
  std::vector<float> angle_deg;           // rotation of each candidate vs reference, degrees
  std::vector<float> iou;                 // warped-mask IoU of each candidate

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("ref_frame", s.ref_frame, "frame");
    v("hoi_frame", s.hoi_frame, "frame");
    v("ref_png", s.ref_png, "png");
    v("hoi_png", s.hoi_png, "png");
    v("affine_hoi", s.affine_hoi, "px");
    v("candidate_frames", s.candidate_frames, "frame");
    v("angle_deg", s.angle_deg, "deg");
    v("iou", s.iou, "");
  }
};

}  // namespace freehoi
