// ManoParams: the hand parameters of MANO (and of freehoi's built-in hand, which shares the
// parameterization): shape beta (10), hand pose (15 joints x 3 axis-angle), global rotation
// (axis-angle) and translation, and which hand.
#pragma once
#include <array>
#include <cstdint>

namespace freehoi {

enum class HandSide : std::uint8_t { kRight = 0, kLeft = 1 };

struct ManoParams {
  static constexpr const char* kName = "ManoParams";
  static constexpr int kVersion = 1;

  std::array<float, 10> beta{};         // shape coefficients, unitless
  std::array<float, 45> hand_pose{};    // 15 joints x axis-angle, radians
  std::array<float, 3> global_rot{};    // axis-angle, radians
  std::array<float, 3> transl{};        // metres
  std::uint8_t side = 0;                // HandSide: 0 right, 1 left

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("beta", s.beta, "");
    v("hand_pose", s.hand_pose, "rad");
    v("global_rot", s.global_rot, "rad");
    v("transl", s.transl, "m");
    v("side", s.side, "0=right,1=left");
  }
};

}  // namespace freehoi
