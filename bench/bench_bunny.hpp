// The benches' object: the bundled Stanford bunny, sealed, centred at the origin and scaled to
// 15 cm across (metres), and `n` of its vertices (every (V / n)-th) as object points, metres.
#pragma once

#include <string>

#include "systems/data/data_dir.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi::bench {

inline ObjectMesh bench_bunny() {
  ObjectMesh bunny = seal_mesh(load_mesh_file(data_path("open/meshes/bunny.obj"), {}));
  const Eigen::RowVector3f lo = bunny.vertices.colwise().minCoeff(),
                           hi = bunny.vertices.colwise().maxCoeff();
  bunny.vertices = (bunny.vertices.rowwise() - 0.5f * (lo + hi)) * (0.15f / (hi - lo).maxCoeff());
  return bunny;
}

inline PointsXf bench_bunny_points(const ObjectMesh& bunny, int n) {
  PointsXf p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) = bunny.vertices.row(i * (bunny.vertices.rows() / n));
  return p;
}

}  // namespace freehoi::bench
