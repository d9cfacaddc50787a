// ObjectMesh: a triangle mesh of the object, in metres (source units are taken as metres
// unless the importer was given a scale).
#pragma once
#include "engine/field.hpp"

namespace freehoi {

struct ObjectMesh {
  static constexpr const char* kName = "ObjectMesh";
  static constexpr int kVersion = 1;

  PointsXf vertices;  // (V, 3) metres
  FacesXi faces;      // (F, 3) vertex indices, counter-clockwise seen from outside
  ColorsXu8 colors;   // (V, 3) sRGB 0-255, or (0, 3) when the source has none

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("vertices", s.vertices, "m");
    v("faces", s.faces, "");
    v("colors", s.colors, "srgb8");
  }
};

}  // namespace freehoi
