// ContactZone: the 3D contact zone of reconstruction's stage 3 (paper §3.2): where the rays
// from the camera through the pixels that the hand mask and M_inpaint share meet the object.
// In the sample's world frame (ObjectMesh's: object-centric, metres); Camera maps it to the
// interaction frame's camera.
#pragma once
#include "engine/field.hpp"

namespace freehoi {

struct ContactZone {
  static constexpr const char* kName = "ContactZone";
  static constexpr int kVersion = 1;

  PointsXf points_m;  // (Z, 3) metres, world frame; Z may be 0
  PointsXf normals;   // (Z, 3) unit, estimated from the points (PCL), facing the camera
  // The ICP initialisation's move of the hand along its camera ray (contact_zone_icp.hpp),
  // metres: positive away from the camera; 0 when it was not applied.
  float icp_shift_m = 0.f;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("points", s.points_m, "m");
    v("normals", s.normals, "");
    v("icp_shift", s.icp_shift_m, "m");
  }
};

}  // namespace freehoi
