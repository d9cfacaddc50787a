#include "systems/render/contact_heat.hpp"

#include <algorithm>

#include "systems/mesh/mesh_distance.hpp"

namespace freehoi {

std::vector<float> contact_heat(const PointsXf& vertices, const MeshDistance& other,
                                double range_m) {
  std::vector<float> heat(static_cast<std::size_t>(vertices.rows()));
  for (Eigen::Index v = 0; v < vertices.rows(); ++v) {
    const ClosestPoint c = other.closest(vertices.row(v).cast<double>().transpose());
    const double h = c.signed_distance < 0 ? 1.0 : std::clamp(1.0 - c.distance / range_m, 0.0, 1.0);
    heat[static_cast<std::size_t>(v)] = static_cast<float>(h);
  }
  return heat;
}

}  // namespace freehoi
