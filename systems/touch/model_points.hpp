// The object cloud a TOUCH model was trained on: N_O points (TouchConfig::object_points).
// A store imported with another count (import-meshes' default is the paper's 3000, a small
// model's 1024 or 256) is resampled from its mesh, so any object store generates with any
// model. Torch-free.
#pragma once

#include <cstdint>

#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "engine/entity.hpp"
#include "engine/system.hpp"

namespace freehoi {

// `points` when it has `num_points` rows; otherwise (or when absent: nullptr) `num_points`
// drawn anew from `mesh` by sample_surface_points (systems/mesh/sample_points.hpp: uniform
// over the area, normalized to the unit ball, s_O recorded) with `seed`. Throws
// ComponentError("ObjectPoints") naming both counts when the count differs and there is no
// mesh (nullptr) to draw from.
ObjectPoints points_for_model(const ObjectPoints* points, const ObjectMesh* mesh, int num_points,
                              std::uint64_t seed);

// System: ObjectPoints and ObjectMesh, each when present -> ObjectPoints of `num_points`
// rows (points_for_model, seeded by `seed` and the entity id). Runs on every entity; one with
// neither fails naming ObjectPoints.
System make_model_points_system(int num_points, std::uint64_t seed);

}  // namespace freehoi
