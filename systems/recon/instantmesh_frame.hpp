// InstantMesh's canonical object frame, as freehoi reads it (the mesh adapter, `--meshes DIR`,
// reads one <video_id>.obj per clip in this frame; scripts and synth-clips write it):
//
//   - z is up; the mesh is centred at the origin, at an unknown scale (about unit radius);
//   - the reference view, the object-only frame I_ref the mesh was made from, looks at the
//     origin from azimuth 0: the camera lies in the y-z plane on the -y side, at elevation
//     theta above the x-y plane, distance 4.5, vertical field of view 30 degrees, image x along
//     +x, image up towards +z (at theta = 0).
//
// The elevation theta is not known (Zero123's views do not hold it exactly): the elevation
// search (elevation_search.hpp) estimates it. Camera convention as PinholeCamera (OpenCV: x
// right, y down, z forward). The paper does not state InstantMesh's axes; this is the reading
// freehoi documents and its synthetic clips follow.
#pragma once

#include <Eigen/Core>

#include "systems/render/camera.hpp"

namespace freehoi {

inline constexpr double kInstantMeshCameraDistance = 4.5;
inline constexpr double kInstantMeshFovDeg = 30.0;

// The reference camera at elevation `elevation_deg` (degrees) and azimuth `azimuth_deg` (0 =
// the reference view; positive turns the camera towards +x about z), image width x height.
PinholeCamera instantmesh_camera(double elevation_deg, int width, int height,
                                 double azimuth_deg = 0,
                                 double distance = kInstantMeshCameraDistance,
                                 double fov_deg = kInstantMeshFovDeg);

// The rotation from a y-up world whose camera looks along -z (freehoi's synthetic scenes:
// camera on the +z side) to the canonical frame: (x, y, z) -> (x, -z, y).
Eigen::Matrix3d canonical_from_y_up();

}  // namespace freehoi
