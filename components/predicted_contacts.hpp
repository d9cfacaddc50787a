// PredictedContacts: binary contact maps a model predicted for a sample (TOUCH's contact CVAEs,
// paper §4), aligned like ContactMaps (per object point of ObjectPoints, per hand vertex). Kept
// apart from ContactMaps, which is computed from the hand that was finally placed: test-time
// adaptation pulls the hand towards these maps (L_contact, L_cyc), and the two can be compared.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace freehoi {

struct PredictedContacts {
  static constexpr const char* kName = "PredictedContacts";
  static constexpr int kVersion = 1;

  std::string model;                 // what predicted them, e.g. "touch-cvae"
  std::vector<std::uint8_t> object;  // (N_O,) 0/1
  std::vector<std::uint8_t> hand;    // (N_H,) 0/1

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("model", s.model, "");
    v("object", s.object, "bool");
    v("hand", s.hand, "bool");
  }
};

}  // namespace freehoi
