// PartContacts: contact per hand part (paper §3.3): 17 parts = pad, nail and knuckle of each
// finger (thumb, index, middle, ring, pinky), palm, back of palm; and the 7-bit label that
// aggregates them into 7 categories (bit i set = category i in contact):
//   bit 0 thumb pad, 1 index pad, 2 middle pad, 3 ring pad, 4 pinky pad, 5 palm, 6 back of palm.
#pragma once
#include <array>
#include <cstdint>

namespace freehoi {

struct PartContacts {
  static constexpr const char* kName = "PartContacts";
  static constexpr int kVersion = 2;  // 2: parts in the paper's order (was finger-major)

  // In the paper's order: [0-4] pads, [5-9] nails, [10-14] knuckles (thumb..pinky each),
  // [15] palm, [16] back of palm. Nails and knuckles aggregate into bit 6 (dorsal).
  std::array<std::uint8_t, 17> parts{};
  std::uint8_t label7 = 0;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("parts", s.parts, "bool");
    v("label7", s.label7, "bits");
  }
};

}  // namespace freehoi
