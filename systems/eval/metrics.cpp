#include "systems/eval/metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/solid_grid.hpp"

namespace freehoi {

namespace {
Eigen::Vector3d vec(const PointsXf& v, Eigen::Index i) {
  return v.row(i).transpose().cast<double>();
}
}  // namespace

double mpvpe_mm(const PointsXf& pred, const PointsXf& gt) {
  if (pred.rows() != gt.rows() || pred.rows() == 0)
    throw std::invalid_argument("MPVPE needs two hands with the same, non-zero vertex count");
  double sum = 0;
  for (Eigen::Index i = 0; i < pred.rows(); ++i) sum += (vec(pred, i) - vec(gt, i)).norm();
  return 1e3 * sum / static_cast<double>(pred.rows());
}

double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (closest_point_on_triangle(p, a, b, c) - p).norm();
}

std::vector<double> surface_distances(const PointsXf& points, const ObjectMesh& m) {
  const MeshDistance surface(m.vertices.cast<double>(), m.faces);
  std::vector<double> out(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    out[static_cast<std::size_t>(i)] = surface.closest(vec(points, i)).distance;
  return out;
}

double penetration_depth_cm(const PointsXf& hand, const ObjectMesh& object) {
  const auto inside = inside_points(object.vertices, object.faces, hand);
  PointsXf in(static_cast<Eigen::Index>(std::count(inside.begin(), inside.end(), 1)), 3);
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < hand.rows(); ++i)
    if (inside[static_cast<std::size_t>(i)]) in.row(n++) = hand.row(i);
  double depth = 0;
  for (double d : surface_distances(in, object)) depth = std::max(depth, d);
  return depth * 100.0;
}

double penetration_volume_cm3(const ObjectMesh& hand, const ObjectMesh& object, double pitch) {
  const Box3 box = bounding_box(hand.vertices).intersect(bounding_box(object.vertices));
  if (box.empty()) return 0.0;
  const GridSpec g = grid_over(box, pitch);
  const auto in_hand = inside_grid(hand.vertices, hand.faces, g);
  const auto in_object = inside_grid(object.vertices, object.faces, g);
  std::size_t both = 0;
  for (std::size_t i = 0; i < in_hand.size(); ++i) both += in_hand[i] & in_object[i];
  return static_cast<double>(both) * pitch * pitch * pitch * 1e6;
}

bool in_contact(const PointsXf& hand, const ObjectMesh& object, double threshold) {
  const auto inside = inside_points(object.vertices, object.faces, hand);
  if (std::find(inside.begin(), inside.end(), 1) != inside.end()) return true;
  for (double d : surface_distances(hand, object))
    if (d <= threshold) return true;
  return false;
}

}  // namespace freehoi

#include <Eigen/Eigenvalues>

namespace freehoi {

PartScores part_scores(const std::vector<std::uint8_t>& p, const std::vector<std::uint8_t>& g) {
  if (p.size() != g.size()) throw std::invalid_argument("part vectors differ in length");
  std::size_t both = 0, either = 0, np = 0, ng = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool a = p[i] != 0, b = g[i] != 0;
    both += a && b;
    either += a || b;
    np += a;
    ng += b;
  }
  if (either == 0) return {1.0, 1.0};
  return {static_cast<double>(both) / static_cast<double>(either),
          2.0 * static_cast<double>(both) / static_cast<double>(np + ng)};
}

namespace {

Eigen::MatrixXd covariance(const Eigen::MatrixXd& x, Eigen::VectorXd* mean) {
  *mean = x.colwise().mean().transpose();
  const Eigen::MatrixXd c = x.rowwise() - mean->transpose();
  return (c.transpose() * c) / static_cast<double>(x.rows() - 1);
}

double trace_sqrt_product(const Eigen::MatrixXd& s1, const Eigen::MatrixXd& s2) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e1(s1);
  const Eigen::VectorXd l1 = e1.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd root1 = e1.eigenvectors() * l1.asDiagonal() * e1.eigenvectors().transpose();
  const Eigen::MatrixXd m = root1 * s2 * root1;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> em(0.5 * (m + m.transpose()),
                                                    Eigen::EigenvaluesOnly);
  return em.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
}

}  // namespace

double frechet_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.cols() != b.cols() || a.rows() < 2 || b.rows() < 2)
    throw std::invalid_argument("FID needs two feature sets of the same width, 2+ rows each");
  Eigen::VectorXd mu1, mu2;
  Eigen::MatrixXd s1 = covariance(a, &mu1), s2 = covariance(b, &mu2);
  double tr = trace_sqrt_product(s1, s2);
  if (!std::isfinite(tr)) {
    const Eigen::MatrixXd eps = 1e-6 * Eigen::MatrixXd::Identity(a.cols(), a.cols());
    s1 += eps;
    s2 += eps;
    tr = trace_sqrt_product(s1, s2);
  }
  return (mu1 - mu2).squaredNorm() + s1.trace() + s2.trace() - 2.0 * tr;
}

}  // namespace freehoi

namespace freehoi {

double penetration_volume_surface_voxels_cm3(const ObjectMesh& sealed_hand,
                                             const ObjectMesh& object, double pitch_m) {
  if (!(pitch_m > 0)) throw std::invalid_argument("penetration volume: pitch must be > 0");
  if (object.faces.rows() == 0 || sealed_hand.faces.rows() == 0) return 0.0;
  const Box3 box = bounding_box(object.vertices);
  // The voxel grid covers the object's box; points on its upper faces belong to the last voxel.
  Eigen::Vector3i cells;
  for (int c = 0; c < 3; ++c)
    cells[c] = std::max(1, static_cast<int>(std::ceil((box.hi[c] - box.lo[c]) / pitch_m - 1e-9)));
  // Surface voxels: every voxel a triangle passes through, found by sampling each triangle
  // at a spacing of a quarter voxel.
  std::set<std::array<int, 3>> voxels;
  for (Eigen::Index f = 0; f < object.faces.rows(); ++f) {
    const Eigen::Vector3d a = vec(object.vertices, object.faces(f, 0)),
                          b = vec(object.vertices, object.faces(f, 1)),
                          c = vec(object.vertices, object.faces(f, 2));
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(4 * longest / pitch_m)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3d p = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        const Eigen::Vector3d q = ((p - box.lo) / pitch_m).array().floor();
        std::array<int, 3> cell;
        for (int d = 0; d < 3; ++d)
          cell[static_cast<std::size_t>(d)] = std::clamp(static_cast<int>(q[d]), 0, cells[d] - 1);
        voxels.insert(cell);
      }
  }
  PointsXf centres(static_cast<Eigen::Index>(voxels.size()), 3);
  Eigen::Index k = 0;
  for (const auto& v : voxels)
    centres.row(k++) =
        (box.lo + pitch_m * (Eigen::Vector3d(v[0], v[1], v[2]) + Eigen::Vector3d::Constant(0.5)))
            .cast<float>()
            .transpose();
  const auto inside = inside_points(sealed_hand.vertices, sealed_hand.faces, centres);
  const double count = static_cast<double>(std::count(inside.begin(), inside.end(), 1));
  return count * pitch_m * pitch_m * pitch_m * 1e6;
}

}  // namespace freehoi
