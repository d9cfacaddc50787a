// Per-vertex normals of a triangle mesh: the sum over a vertex's faces of (b - a) x (c - a),
// i.e. area-weighted (twice each face's area), in the faces' winding, not normalised. Units:
// the vertices' length unit squared. A vertex on no face gets a zero row.
#pragma once

#include "engine/field.hpp"

namespace freehoi {

// vertices: (V, 3); faces: (F, 3) indices into them (not checked).
PointsXd area_weighted_vertex_normals(const PointsXd& vertices, const FacesXi& faces);

}  // namespace freehoi
