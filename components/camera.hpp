// Camera: pinhole intrinsics and world-to-camera extrinsics, x_cam = R x_world + t.
#pragma once
#include <array>
#include <cstdint>

#include "engine/field.hpp"

namespace freehoi {

struct Camera {
  static constexpr const char* kName = "Camera";
  static constexpr int kVersion = 1;

  Mat3f K = Mat3f::Identity();  // pixels
  Mat3f R = Mat3f::Identity();  // world -> camera rotation
  Vec3f t = Vec3f::Zero();      // metres
  std::array<std::int32_t, 2> image_size{0, 0};  // width, height in pixels

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("K", s.K, "px");
    v("R", s.R, "");
    v("t", s.t, "m");
    v("image_size", s.image_size, "px");
  }
};

}  // namespace freehoi
