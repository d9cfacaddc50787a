// Masks: binary masks of a clip's frame pair, PNG-encoded (8-bit, 0 or 255), as SAM2 or the
// built-in GrabCut stand-in produce them.
#pragma once
#include <cstdint>
#include <vector>

namespace freehoi {

struct Masks {
  static constexpr const char* kName = "Masks";
  static constexpr int kVersion = 1;

  std::vector<std::uint8_t> ref_object_png;  // object mask in the reference frame
  std::vector<std::uint8_t> hoi_object_png;  // object mask in the interaction frame
  std::vector<std::uint8_t> hoi_hand_png;    // hand mask in the interaction frame
  std::vector<std::uint8_t> inpaint_png;     // M_inpaint = warpAffine(M_ref, A_hoi)

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("ref_object_png", s.ref_object_png, "png");
    v("hoi_object_png", s.hoi_object_png, "png");
    v("hoi_hand_png", s.hoi_hand_png, "png");
    v("inpaint_png", s.inpaint_png, "png");
  }
};

}  // namespace freehoi
