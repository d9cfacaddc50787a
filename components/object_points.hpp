// ObjectPoints: the object point cloud P_O the models consume (paper §3.2: N_O = 3000 points
// sampled from the mesh, normalized, scale s_O recorded).
//
// Normalization: p_normalized = (p_m - centre_m) / scale_m, so the cloud fits the unit ball;
// scale_m = s_O is the largest distance from the centre in metres.
#pragma once
#include "engine/field.hpp"

namespace freehoi {

struct ObjectPoints {
  static constexpr const char* kName = "ObjectPoints";
  static constexpr int kVersion = 1;

  PointsXf points;                 // (N_O, 3) normalized, unitless
  PointsXf normals;                // (N_O, 3) unit outward normals of the sampled faces
  float scale_m = 0.f;             // s_O, metres
  Vec3f centre_m = Vec3f::Zero();  // metres, in the mesh frame

  // The cloud back in metres, in the mesh frame: p_m = p_normalized * scale_m + centre_m
  // (double, for computation).
  PointsXd points_m() const {
    return (points.cast<double>() * static_cast<double>(scale_m)).rowwise() +
           centre_m.cast<double>().transpose();
  }

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("points", s.points, "normalized");
    v("normals", s.normals, "");
    v("scale", s.scale_m, "m");
    v("centre", s.centre_m, "m");
  }
};

}  // namespace freehoi
