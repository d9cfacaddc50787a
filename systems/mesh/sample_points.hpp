// The sample_points system: ObjectMesh -> ObjectPoints (paper §3.2: N_O = 3000 surface points).
//
// Points are drawn uniformly over the surface area (a face with probability proportional to its
// area, then a uniform point in it), each with its face's unit normal. The cloud is then
// centred on its centroid and divided by its largest radius; that radius in metres is s_O.
// Randomness comes from (seed, entity id) alone, so results do not depend on thread count or
// processing order.
#pragma once

#include <cstdint>

#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "engine/entity.hpp"
#include "engine/system.hpp"

namespace freehoi {

struct SamplePointsSettings {
  int num_points = 3000;   // N_O
  std::uint64_t seed = 0;  // run seed; mixed with the entity id

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("num_points", s.num_points, "N_O surface points per object");
    v("seed", s.seed, "sampling seed, mixed with the entity id");
  }
};

// The sampling itself. Throws ComponentError if the mesh has no area. `surface_area_m2`, when
// given, receives the mesh's total area; `colours_rgb`, when given, each point's colour (RGB
// 0..1) interpolated from the mesh's vertex colours (grey 0.5 when it has none).
ObjectPoints sample_surface_points(
    const ObjectMesh& mesh, int num_points, std::uint64_t seed, double* surface_area_m2 = nullptr,
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>* colours_rgb = nullptr);

// Also writes Quality ("surface_area_m2", "num_vertices", "num_faces").
System make_sample_points_system(const SamplePointsSettings& settings);

}  // namespace freehoi
