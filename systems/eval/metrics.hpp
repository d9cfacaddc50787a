// The hand-object metrics of the paper's Table 1 that need geometry only. Inputs in metres;
// each function's name says the unit it reports.
//
//   MPVPE   mean per-vertex L2 distance between predicted and ground-truth hand, mm
//   PD      penetration depth (GraspTTA/ObMan): max over hand vertices inside the object of the
//           distance to the object surface, cm; 0 when none is inside
//   PV      penetration volume (HALO/ContactGen): grid points at `pitch` over the intersection
//           of the two bounding boxes that lie inside both the sealed hand and the object, cm^3
//   contact GraspTTA: some hand vertex inside the object or within 5 mm of its surface
#pragma once

#include "components/object_mesh.hpp"
#include "systems/mesh/seal.hpp"
#include "engine/field.hpp"

namespace freehoi {

double mpvpe_mm(const PointsXf& predicted_m, const PointsXf& ground_truth_m);

// Distance from p to the closest point of triangle (a, b, c) (closest_point_on_triangle), metres.
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Distance from each point to the mesh surface (BVH closest point, MeshDistance), metres.
std::vector<double> surface_distances(const PointsXf& points, const ObjectMesh& mesh);

double penetration_depth_cm(const PointsXf& hand_vertices_m, const ObjectMesh& object);

double penetration_volume_cm3(const ObjectMesh& sealed_hand, const ObjectMesh& object,
                              double pitch_m = 1e-3);

// GraspTTA's convention: the object's surface voxels at `pitch` (default 5 mm; surface only,
// which underestimates) whose centres lie inside the sealed hand, cm^3.
double penetration_volume_surface_voxels_cm3(const ObjectMesh& sealed_hand, const ObjectMesh& object,
                                             double pitch_m = 5e-3);

bool in_contact(const PointsXf& hand_vertices_m, const ObjectMesh& object,
                double threshold_m = 5e-3);

// seal_mesh and enclosed_volume_m3 live in systems/mesh/seal.hpp.

}  // namespace freehoi

namespace freehoi {

// Part-contact agreement of one sample (17 parts, or any equal-length 0/1 vectors):
// IoU = |P and G| / |P or G|, F1 = 2 |P and G| / (|P| + |G|); both are 1 when P and G are empty.
struct PartScores {
  double iou = 0, f1 = 0;
};
PartScores part_scores(const std::vector<std::uint8_t>& predicted,
                       const std::vector<std::uint8_t>& ground_truth);

// Fréchet distance between two feature sets (rows = samples), as Point-E's P-FID computes it:
// |mu1 - mu2|^2 + Tr S1 + Tr S2 - 2 Tr sqrt(S1 S2), covariances with N - 1. Tr sqrt(S1 S2) is
// taken as Tr sqrt(sqrt(S1) S2 sqrt(S1)) from symmetric eigen-decompositions (the same
// eigenvalues, and stable where sqrtm of the non-symmetric product is not); when that is not
// finite, 1e-6 I is added to both covariances, as Point-E does.
double frechet_distance(const Eigen::MatrixXd& features_a, const Eigen::MatrixXd& features_b);

}  // namespace freehoi
