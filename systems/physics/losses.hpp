// The physical losses of refinement (paper §3.3 and Table of loss weights), each returning its
// value and its gradient with respect to the hand's vertices and keypoints (and, for anatomy,
// the hand pose); refinement_loss.hpp chains them to the hand parameters. Distances in metres,
// so distance terms are in m^2 (means over the points they cover) and anatomy in rad^2.
//
// Inside tests use signed distances (MeshDistance: BVH closest point + angle-weighted
// pseudonormal sign), on the object's closed mesh and on the sealed hand.
#pragma once

#include <memory>
#include <vector>

#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/solid_grid.hpp"
#include "systems/physics/hand_physics.hpp"

namespace freehoi {

using Keypoints21d = Eigen::Matrix<double, 21, 3, Eigen::RowMajor>;

struct LossTerm {
  double value = 0;
  PointsXd grad_vertices;  // dL/d vertex, (V, 3)
  Keypoints21d grad_keypoints = Keypoints21d::Zero();
  Eigen::Matrix<double, 45, 1> grad_pose = Eigen::Matrix<double, 45, 1>::Zero();  // direct, rad
};

// Penetration, both ways: mean over hand vertices inside the object of their squared depth,
// plus mean over object points inside the sealed hand of theirs (inside: by the ray-parity test
// on the hand's vertices rounded to float, and by the pseudonormal sign of the closest point;
// the two differ only within rounding of the surface, where the depth is ~0).
//   hand_vertices (V, 3) m; object: the object's closed surface; object_points (N, 3) m.
// Which hand vertices are inside the object: the sign of `object`'s signed distance, or, when
// `object_inside` is given, its ray-parity test (what the PD and PV metrics use; right also on
// sealed real meshes whose triangles are not consistently oriented).
LossTerm penetration_loss(const PointsXd& hand_vertices, const HandPhysics& hand,
                          const MeshDistance& object, const PointsXd& object_points,
                          const InsideTest* object_inside = nullptr);

// Contact attraction towards given contact maps: mean over the hand's contact vertices of
// their squared distance to the object surface, plus mean over the object's contact points of
// the squared distance to the nearest hand vertex. Empty maps contribute 0.
LossTerm contact_loss(const PointsXd& hand_vertices, const std::vector<std::uint8_t>& hand_contact,
                      const MeshDistance& object, const PointsXd& object_points,
                      const std::vector<std::uint8_t>& object_contact);

// A k-d tree (nanoflann) over fixed points, such as the object points, built once so an
// optimisation does not rebuild it at every iteration. Copies the points (metres).
class PointIndex {
 public:
  explicit PointIndex(const PointsXd& points);
  ~PointIndex();
  const PointsXd& points() const;
  struct Impl;  // defined in the .cpp
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Cycle consistency L_cyc (paper Eq. for L_refiner): for hand contact points h,
// |Psi(Phi(h)) - h|_1, and for object contact points o, |Phi(Psi(o)) - o|_1, each averaged.
// Phi maps a point to the nearest object point, Psi to the nearest hand vertex. The nearest
// neighbour is taken softly (softmin weights exp(-d^2 / tau), tau in m^2) so the loss has a
// gradient: with hard nearest neighbours the second term is piecewise constant in the hand.
// tau -> 0 gives the hard mapping.
// object_index: optional, a PointIndex over object_points (else one is built per call).
LossTerm cycle_loss(const PointsXd& hand_vertices, const std::vector<std::uint8_t>& hand_contact,
                    const PointsXd& object_points, const std::vector<std::uint8_t>& object_contact,
                    double tau_m2 = 1e-6, const PointIndex* object_index = nullptr);

// Anatomy: sum over joints and (twist, spread, bend) of the squared excess beyond the limits.
LossTerm anatomy_loss(const AnatomyLimits& limits, const std::array<double, 45>& hand_pose);

// Self-penetration: mean over vertices of the squared depth inside the capsules they are
// tested against (capsule proxies; see SelfCollisionProxy). Endpoints are the 21 keypoints.
LossTerm self_penetration_loss(const SelfCollisionProxy& proxy, const PointsXd& hand_vertices,
                               const Keypoints21d& keypoints);

}  // namespace freehoi
