// What the physical losses need to know about a hand model, computed once per model at its
// rest pose: the sealed topology (wrist closed) for inside tests, each joint's anatomical frame
// and angle limits, and capsule proxies for self-collision.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "systems/hand/hand_model.hpp"
#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {

// Per joint j = 1..15: columns (twist, spread, bend) axes in the rest frame.
//   twist  = the bone axis (joint -> child);
//   bend   = twist x palmar: positive bend flexes the finger towards the palm;
//   spread = the bone's palmar direction: rotation in the plane of the palm.
// The joint's angles are the components of its axis-angle vector in this frame (exact for a
// rotation about one axis; a first-order reading otherwise, as manotorch's anatomy loss uses).
struct AnatomyLimits {
  std::array<Eigen::Matrix3d, 16> frame;  // frame[0] unused
  // Limits in radians per joint: rows (twist, spread, bend), columns (lower, upper).
  std::array<Eigen::Matrix<double, 3, 2>, 16> limits;
};

// Limits (degrees) as the peers use them (manotorch): thumb CMC twist +-45, spread -15/+45,
// bend 0/+45; thumb MCP spread +-10, bend 0/+90; thumb IP bend 0/+90; finger MCP spread +-5,
// bend 0/+90; finger PIP and DIP bend 0/+90; every other range is 0.
AnatomyLimits anatomy_limits(const HandModel& model);

// A capsule between two of the 21 keypoints.
struct Capsule {
  int a, b;       // keypoint indices
  double radius;  // metres
};

// Capsule proxies for self-collision: one per finger bone (15) and four across the palm (wrist
// to each finger's MCP). A vertex is tested against the capsules that are not its own, not
// adjacent to its own, and that it does not already touch at rest (so the rest pose costs 0).
struct SelfCollisionProxy {
  std::vector<Capsule> capsules;
  std::vector<std::uint32_t> active;  // per vertex: bit c set = test against capsule c
};
SelfCollisionProxy self_collision_proxy(const HandModel& model);

struct HandPhysics {
  SealTopology seal;
  AnatomyLimits anatomy;
  SelfCollisionProxy self;
  // The sealed hand at rest: a posed hand's distances are sealed_surface->moved_to(its sealed
  // positions), which keeps the rest pose's welding and skips rebuilding the topology.
  std::shared_ptr<const MeshDistance> sealed_surface;
};
HandPhysics make_hand_physics(const HandModel& model);

}  // namespace freehoi
