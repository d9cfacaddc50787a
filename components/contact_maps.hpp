// ContactMaps: binary contact per object point (aligned with ObjectPoints) and per hand vertex
// (aligned with HandVertices), as computed by the WildO2 contact-map algorithm (paper §A).
#pragma once
#include <cstdint>
#include <vector>

namespace freehoi {

struct ContactMaps {
  static constexpr const char* kName = "ContactMaps";
  static constexpr int kVersion = 1;

  std::vector<std::uint8_t> object;  // (N_O,) 0/1
  std::vector<std::uint8_t> hand;    // (N_H,) 0/1

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("object", s.object, "bool");
    v("hand", s.hand, "bool");
  }
};

}  // namespace freehoi
