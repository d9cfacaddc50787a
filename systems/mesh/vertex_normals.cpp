#include "systems/mesh/vertex_normals.hpp"

#include <Eigen/Geometry>

namespace freehoi {

PointsXd area_weighted_vertex_normals(const PointsXd& V, const FacesXi& F) {
  PointsXd N = PointsXd::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  return N;
}

}  // namespace freehoi
