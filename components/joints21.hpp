// Joints21: the 21 hand keypoints in the common order (wrist, then thumb, index, middle, ring,
// pinky, each from base to tip), metres.
#pragma once
#include "engine/field.hpp"

namespace freehoi {

struct Joints21 {
  static constexpr const char* kName = "Joints21";
  static constexpr int kVersion = 1;

  Joints21f joints = Joints21f::Zero();  // (21, 3) metres

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("joints", s.joints, "m");
  }
};

}  // namespace freehoi
