// Closing a mesh's boundary loops (the hand's wrist opening) so inside tests see a closed
// surface: vertices at identical positions are welded, and each boundary loop is capped with a
// fan around its centroid, oriented to match the loop.
#pragma once

#include <vector>

#include "components/object_mesh.hpp"
#include "engine/field.hpp"

namespace freehoi {

// The sealed mesh's topology, computed once per model and reused for every pose: sealed vertex
// i < welded_count is original vertex representative[i]; vertex welded_count + k is the
// centroid of loops[k] (welded indices).
struct SealTopology {
  std::vector<int> remap;           // original vertex -> welded vertex
  std::vector<int> representative;  // welded vertex -> one original vertex
  std::vector<std::vector<int>> loops;
  FacesXi faces;                    // over welded vertices and loop centroids
  int welded_count = 0;
  int sealed_count() const { return welded_count + static_cast<int>(loops.size()); }
};

SealTopology seal_topology(const PointsXf& vertices, const FacesXi& faces);
// Positions of the sealed mesh's vertices for a (posed) copy of the original vertices.
PointsXd sealed_positions(const SealTopology& topology, const PointsXd& vertices);

ObjectMesh seal_mesh(const ObjectMesh& mesh, std::size_t* loops_closed = nullptr);

// Volume enclosed by a closed, consistently oriented mesh (divergence theorem), m^3.
double enclosed_volume_m3(const ObjectMesh& mesh);

}  // namespace freehoi
