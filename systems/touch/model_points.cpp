#include "systems/touch/model_points.hpp"

#include <string>

#include "systems/mesh/sample_points.hpp"

namespace freehoi {

ObjectPoints points_for_model(const ObjectPoints* points, const ObjectMesh* mesh, int num_points,
                              std::uint64_t seed) {
  if (points && points->points.rows() == num_points && points->normals.rows() == num_points)
    return *points;
  if (!mesh || mesh->faces.rows() == 0)
    throw ComponentError(
        "ObjectPoints",
        (points ? "has " + std::to_string(points->points.rows()) + " points"
                : std::string("is absent")) +
            ", the model was trained on " + std::to_string(num_points) +
            ", and the entity has no ObjectMesh to draw them from (import the meshes with "
            "--points " +
            std::to_string(num_points) + ")");
  return sample_surface_points(*mesh, num_points, seed);
}

System make_model_points_system(int num_points, std::uint64_t seed) {
  System s = make_system("model_points", [num_points, seed](EntityId id, const ObjectMesh* mesh,
                                                            ObjectPoints& points) {
    const bool present = points.points.rows() > 0;
    // The same mixing as sample_points: each entity its own stream.
    points = points_for_model(present ? &points : nullptr, mesh, num_points,
                              seed ^ (id * 0x9e3779b97f4a7c15ull));
  });
  s.settings = {{"num_points", num_points}, {"seed", seed}};
  return s;
}

}  // namespace freehoi
