// Contact heat of a sample's vertices for the previews and the review page: how close each
// vertex of one mesh is to the other mesh's surface, as a colour ramp input.
//
//   heat(v) = 1                               if v is inside the other mesh (signed distance < 0)
//           = clamp(1 - d(v) / range_m, 0, 1)  otherwise, d = distance to its surface (metres)
//
// so touching vertices are 1, vertices `range_m` away or farther are 0. The sign needs a closed,
// outward-oriented mesh (MeshDistance); on an open one, "inside" follows its pseudonormals.
#pragma once

#include <vector>

#include "engine/field.hpp"

namespace freehoi {

class MeshDistance;

// One heat value in [0, 1] per row of `vertices` (metres, the other mesh's frame).
std::vector<float> contact_heat(const PointsXf& vertices, const MeshDistance& other,
                                double range_m = 0.01);

}  // namespace freehoi
