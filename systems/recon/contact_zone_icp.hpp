// ICP initialisation of the contact zone (paper §3.2, stage 3), with PCL.
//
// The image fixes the hand's outline and keypoints but leaves its distance from the camera
// open (monocular depth). The contact zone Z (contact_zone() in hand_refinement.hpp: the
// object's surface behind the hand's pixels, camera frame, metres) says where along the ray the
// hand touches the object. Before the refinement the hand is moved along u, the unit ray from
// the camera centre to its mean vertex, by
//
//   alpha* = argmin_alpha  sum_{z in Z, |z + alpha u - nn_V(z + alpha u)| < d_max}
//                          |z + alpha u - nn_V(z + alpha u)|^2         (metres^2)
//
// and the hand's translation becomes trans - alpha* u (nn_V: the hand vertex nearest to a
// point). One degree of freedom: the hand's projection, and so its fit to the keypoints, barely
// changes. This is PCL's IterativeClosestPoint (zone points the source, hand vertices the
// target: L_icp's nearest-vertex correspondences) with a 1-DOF warp along u solved by
// TransformationEstimationLM.
#pragma once

#include <Eigen/Core>

#include "engine/field.hpp"

namespace freehoi {

struct ContactZoneIcpSettings {
  double max_correspondence_m = 0.03;  // d_max: farther pairs are left out
  int iterations = 30;                 // ICP's outer iterations
  double max_shift_m = 0.06;           // |alpha*| above this: the shift is refused

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("max_correspondence_m", s.max_correspondence_m, "d_max: farther pairs are left out");
    v("iterations", s.iterations, "ICP's outer iterations");
    v("max_shift_m", s.max_shift_m, "|alpha*| above this: the shift is refused");
  }
};

struct ContactZoneIcpResult {
  bool applied = false;  // false: too few points, no convergence, or the shift refused
  double shift_m = 0;    // alpha*: the hand moves by -alpha* u (toward the camera if < 0)
  Eigen::Vector3d ray = Eigen::Vector3d::UnitZ();  // u
  // Truncated RMS zone-to-hand distance, sqrt(mean_z min(d^2, d_max^2)), before and after; the
  // shift is applied only if it lowers it.
  double rms_before_m = 0;
  double rms_after_m = 0;
  int zone_points = 0;
};

// hand_vertices (V, 3) and zone (Z, 3): camera frame, metres. Pure; nothing is kept.
ContactZoneIcpResult icp_contact_zone(const PointsXd& hand_vertices, const PointsXd& zone,
                                      const ContactZoneIcpSettings& settings = {});

}  // namespace freehoi
