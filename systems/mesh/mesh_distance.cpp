#include "systems/mesh/mesh_distance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>
#include <unsupported/Eigen/BVH>
#include <vector>

namespace freehoi {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                          std::array<double, 3>* bary) {
  auto done = [&](double u, double v, double w) {
    if (bary) *bary = {u, v, w};
    return Eigen::Vector3d(u * a + v * b + w * c);
  };
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return done(1, 0, 0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return done(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return done(1 - v, v, 0);
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return done(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return done(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return done(0, 1 - w, w);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return done(1 - v - w, v, w);
}

using Box = Eigen::AlignedBox<double, 3>;

struct MeshDistance::Impl {
  PointsXd vertices;
  FacesXi faces;
  std::vector<int> welded;  // vertex -> welded id
  std::vector<Eigen::Vector3d> face_normal, vertex_normal;
  std::map<std::pair<int, int>, Eigen::Vector3d> edge_normal;  // welded (min, max) -> sum
  Eigen::KdBVH<double, 3, int> tree;
};

namespace {

// Best-first search state for BVMinimize: squared distances.
struct Minimizer {
  typedef double Scalar;
  const PointsXd& v;
  const FacesXi& f;
  Eigen::Vector3d p;
  double best = std::numeric_limits<double>::max();
  int best_face = -1;
  double minimumOnVolume(const Box& box) const { return box.squaredExteriorDistance(p); }
  double minimumOnObject(int face) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, v.row(f(face, 0)).transpose(), v.row(f(face, 1)).transpose(),
                                  v.row(f(face, 2)).transpose());
    const double d = (q - p).squaredNorm();
    if (d < best) best = d, best_face = face;
    return d;
  }
};

}  // namespace

MeshDistance::MeshDistance(const PointsXd& vertices, const FacesXi& faces)
    : impl_(std::make_unique<Impl>()) {
  if (vertices.rows() == 0 || faces.rows() == 0)
    throw std::invalid_argument("MeshDistance: empty mesh");
  if (faces.minCoeff() < 0 || faces.maxCoeff() >= vertices.rows())
    throw std::invalid_argument("MeshDistance: face index out of range");
  Impl& m = *impl_;
  m.vertices = vertices;
  m.faces = faces;
  std::map<std::tuple<double, double, double>, int> id;
  m.welded.resize(static_cast<std::size_t>(vertices.rows()));
  for (Eigen::Index i = 0; i < vertices.rows(); ++i)
    m.welded[static_cast<std::size_t>(i)] =
        id.emplace(std::make_tuple(vertices(i, 0), vertices(i, 1), vertices(i, 2)),
                   static_cast<int>(id.size()))
            .first->second;
  m.vertex_normal.assign(id.size(), Eigen::Vector3d::Zero());
  m.face_normal.resize(static_cast<std::size_t>(faces.rows()));
  std::vector<int> objects(static_cast<std::size_t>(faces.rows()));
  std::vector<Box> boxes(static_cast<std::size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    std::array<Eigen::Vector3d, 3> x;
    for (int k = 0; k < 3; ++k)
      x[static_cast<std::size_t>(k)] = vertices.row(faces(f, k)).transpose();
    const Eigen::Vector3d n = (x[1] - x[0]).cross(x[2] - x[0]);
    const Eigen::Vector3d u =
        n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    m.face_normal[static_cast<std::size_t>(f)] = u;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 =
          x[static_cast<std::size_t>((k + 1) % 3)] - x[static_cast<std::size_t>(k)];
      const Eigen::Vector3d e2 =
          x[static_cast<std::size_t>((k + 2) % 3)] - x[static_cast<std::size_t>(k)];
      const double angle = std::acos(std::clamp(e1.normalized().dot(e2.normalized()), -1.0, 1.0));
      if (std::isfinite(angle))
        m.vertex_normal[static_cast<std::size_t>(
            m.welded[static_cast<std::size_t>(faces(f, k))])] += angle * u;
      int a = m.welded[static_cast<std::size_t>(faces(f, k))],
          b = m.welded[static_cast<std::size_t>(faces(f, (k + 1) % 3))];
      if (a > b) std::swap(a, b);
      auto [it, fresh] = m.edge_normal.emplace(std::make_pair(a, b), Eigen::Vector3d::Zero());
      it->second += u;
    }
    Box box(x[0]);
    box.extend(x[1]);
    box.extend(x[2]);
    objects[static_cast<std::size_t>(f)] = static_cast<int>(f);
    boxes[static_cast<std::size_t>(f)] = box;
  }
  m.tree.init(objects.begin(), objects.end(), boxes.begin(), boxes.end());
}

MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;
const FacesXi& MeshDistance::faces() const { return impl_->faces; }

ClosestPoint MeshDistance::closest(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  Minimizer search{m.vertices, m.faces, p};
  Eigen::BVMinimize(m.tree, search);
  ClosestPoint r;
  r.face = search.best_face;
  const int f = r.face;
  r.point = closest_point_on_triangle(p, m.vertices.row(m.faces(f, 0)).transpose(),
                                      m.vertices.row(m.faces(f, 1)).transpose(),
                                      m.vertices.row(m.faces(f, 2)).transpose(), &r.barycentric);
  r.distance = (p - r.point).norm();
  // The closest feature: a vertex (one barycentric 1), an edge (one 0) or the face.
  const auto& b = r.barycentric;
  const double tiny = 1e-12;
  Eigen::Vector3d normal;
  int zeros = 0, zero_at = -1;
  for (int k = 0; k < 3; ++k)
    if (b[static_cast<std::size_t>(k)] <= tiny) ++zeros, zero_at = k;
  if (zeros >= 2) {
    int k = 0;
    while (b[static_cast<std::size_t>(k)] <= tiny) ++k;
    normal = m.vertex_normal[static_cast<std::size_t>(
        m.welded[static_cast<std::size_t>(m.faces(f, k))])];
  } else if (zeros == 1) {
    int a = m.welded[static_cast<std::size_t>(m.faces(f, (zero_at + 1) % 3))],
        c = m.welded[static_cast<std::size_t>(m.faces(f, (zero_at + 2) % 3))];
    if (a > c) std::swap(a, c);
    normal = m.edge_normal.at({a, c});
  } else {
    normal = m.face_normal[static_cast<std::size_t>(f)];
  }
  r.signed_distance = (p - r.point).dot(normal) < 0 ? -r.distance : r.distance;
  return r;
}

}  // namespace freehoi
