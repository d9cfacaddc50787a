// HandVertices: the posed hand mesh's vertices in metres (the count comes from the hand model
// that produced them; faces are the model's).
#pragma once
#include <string>

#include "engine/field.hpp"

namespace freehoi {

struct HandVertices {
  static constexpr const char* kName = "HandVertices";
  static constexpr int kVersion = 1;

  PointsXf vertices;   // (N_H, 3) metres
  std::string model;   // hand model name, e.g. "mano-right" or "builtin-webxr-right"

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("vertices", s.vertices, "m");
    v("model", s.model, "");
  }
};

}  // namespace freehoi
