#include "systems/mesh/mesh_distance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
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

using FaceBox = Eigen::AlignedBox<double, 3>;
using VertexTree = nanoflann::KDTreeEigenMatrixAdaptor<PointsXd, 3, nanoflann::metric_L2_Simple>;

// What stays when the vertices move (moved_to): faces, welding, edges.
struct MeshTopology {
  FacesXi faces;
  std::vector<int> welded;  // vertex -> welded id
  int welded_count = 0;
  std::vector<int> face_edge;  // 3 per face: edge k runs from corner k to corner k + 1
  int edge_count = 0;
  std::vector<Eigen::Index> surface_vertex;  // the vertices some face uses, ascending
  std::vector<int> surface_vertex_face;      // one face that uses each of them
};

struct MeshDistance::Impl {
  std::shared_ptr<const MeshTopology> topology;
  PointsXd vertices;
  std::vector<Eigen::Vector3d> face_normal, vertex_normal, edge_normal;  // normals: sums
  Eigen::KdBVH<double, 3, int> tree;
  PointsXd surface_points;              // the rows of surface_vertex, for `nearest`
  std::unique_ptr<VertexTree> nearest;  // null after moved_to

  // Normals, the hierarchy and, with `vertex_tree`, `nearest`, for `vertices` on `topology`.
  void build_geometry(bool vertex_tree);
};

namespace {

// Best-first search state for BVMinimize: squared distances. `best` starts at the distance to
// a face of the nearest surface vertex (an upper bound on the answer), and a volume no closer
// than `best` is not opened (BVMinimize keeps only volumes whose value is below its minimum;
// max() keeps none). Without the bound BVMinimize opens every volume it queued before a close
// face was found, which on a 70k-triangle mesh is most of the cost.
struct Minimizer {
  typedef double Scalar;
  const PointsXd& v;
  const FacesXi& f;
  Eigen::Vector3d p;
  double best = std::numeric_limits<double>::max();
  int best_face = -1;
  double minimumOnVolume(const FaceBox& box) const {
    const double d = box.squaredExteriorDistance(p);
    return d < best ? d : std::numeric_limits<double>::max();
  }
  double minimumOnObject(int face) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, v.row(f(face, 0)).transpose(), v.row(f(face, 1)).transpose(),
                                  v.row(f(face, 2)).transpose());
    const double d = (q - p).squaredNorm();
    if (d < best) best = d, best_face = face;
    return d;
  }
};

std::shared_ptr<const MeshTopology> make_topology(const PointsXd& vertices, const FacesXi& faces) {
  auto t = std::make_shared<MeshTopology>();
  t->faces = faces;
  const Eigen::Index nv = vertices.rows();
  // Welding: vertices at identical positions share an id (sorted by position, then index).
  std::vector<Eigen::Index> order(static_cast<std::size_t>(nv));
  for (Eigen::Index i = 0; i < nv; ++i) order[static_cast<std::size_t>(i)] = i;
  auto key = [&](Eigen::Index i) {
    return std::make_tuple(vertices(i, 0), vertices(i, 1), vertices(i, 2));
  };
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return std::make_pair(key(a), a) < std::make_pair(key(b), b);
  });
  t->welded.assign(static_cast<std::size_t>(nv), -1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || key(order[k]) != key(order[k - 1])) ++t->welded_count;
    t->welded[static_cast<std::size_t>(order[k])] = t->welded_count - 1;
  }
  // Edges: welded (min, max) pairs, numbered in sorted order.
  const Eigen::Index nf = faces.rows();
  std::vector<std::pair<std::pair<int, int>, int>> edges;  // (pair, face edge)
  edges.reserve(static_cast<std::size_t>(3 * nf));
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      int a = t->welded[static_cast<std::size_t>(faces(f, k))],
          b = t->welded[static_cast<std::size_t>(faces(f, (k + 1) % 3))];
      if (a > b) std::swap(a, b);
      edges.push_back({{a, b}, static_cast<int>(3 * f + k)});
    }
  std::sort(edges.begin(), edges.end());
  t->face_edge.assign(edges.size(), -1);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (k == 0 || edges[k].first != edges[k - 1].first) ++t->edge_count;
    t->face_edge[static_cast<std::size_t>(edges[k].second)] = t->edge_count - 1;
  }
  std::vector<int> face_of(static_cast<std::size_t>(nv), -1);
  for (Eigen::Index f = nf - 1; f >= 0; --f)
    for (int k = 0; k < 3; ++k)
      face_of[static_cast<std::size_t>(faces(f, k))] = static_cast<int>(f);
  for (Eigen::Index i = 0; i < nv; ++i)
    if (face_of[static_cast<std::size_t>(i)] >= 0) {
      t->surface_vertex.push_back(i);
      t->surface_vertex_face.push_back(face_of[static_cast<std::size_t>(i)]);
    }
  return t;
}

}  // namespace

// Normals (angle-weighted at vertices, summed at edges; Baerentzen & Aanaes), the hierarchy and,
// with `vertex_tree`, the k-d tree over the vertices (Impl::build_geometry).
void MeshDistance::Impl::build_geometry(bool vertex_tree) {
  Impl& m = *this;
  const MeshTopology& t = *m.topology;
  const PointsXd& vertices = m.vertices;
  const FacesXi& faces = t.faces;
  m.vertex_normal.assign(static_cast<std::size_t>(t.welded_count), Eigen::Vector3d::Zero());
  m.edge_normal.assign(static_cast<std::size_t>(t.edge_count), Eigen::Vector3d::Zero());
  m.face_normal.resize(static_cast<std::size_t>(faces.rows()));
  std::vector<int> objects(static_cast<std::size_t>(faces.rows()));
  std::vector<FaceBox> boxes(static_cast<std::size_t>(faces.rows()));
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
            t.welded[static_cast<std::size_t>(faces(f, k))])] += angle * u;
      m.edge_normal[static_cast<std::size_t>(t.face_edge[static_cast<std::size_t>(3 * f + k)])] +=
          u;
    }
    FaceBox box(x[0]);
    box.extend(x[1]);
    box.extend(x[2]);
    objects[static_cast<std::size_t>(f)] = static_cast<int>(f);
    boxes[static_cast<std::size_t>(f)] = box;
  }
  m.tree.init(objects.begin(), objects.end(), boxes.begin(), boxes.end());
  if (!vertex_tree) return;
  m.surface_points.resize(static_cast<Eigen::Index>(t.surface_vertex.size()), 3);
  for (std::size_t i = 0; i < t.surface_vertex.size(); ++i)
    m.surface_points.row(static_cast<Eigen::Index>(i)) = vertices.row(t.surface_vertex[i]);
  m.nearest = std::make_unique<VertexTree>(3, std::cref(m.surface_points), 10);
}

MeshDistance::MeshDistance(const PointsXd& vertices, const FacesXi& faces)
    : impl_(std::make_unique<Impl>()) {
  if (vertices.rows() == 0 || faces.rows() == 0)
    throw std::invalid_argument("MeshDistance: empty mesh");
  if (faces.minCoeff() < 0 || faces.maxCoeff() >= vertices.rows())
    throw std::invalid_argument("MeshDistance: face index out of range");
  impl_->topology = make_topology(vertices, faces);
  impl_->vertices = vertices;
  impl_->build_geometry(true);
}

MeshDistance::MeshDistance(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

MeshDistance MeshDistance::moved_to(const PointsXd& vertices) const {
  if (vertices.rows() != impl_->vertices.rows())
    throw std::invalid_argument("MeshDistance::moved_to: " + std::to_string(vertices.rows()) +
                                " vertices for a mesh of " +
                                std::to_string(impl_->vertices.rows()));
  auto m = std::make_unique<Impl>();
  m->topology = impl_->topology;
  m->vertices = vertices;
  m->build_geometry(false);
  return MeshDistance(std::move(m));
}

MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;
const FacesXi& MeshDistance::faces() const { return impl_->topology->faces; }

ClosestPoint MeshDistance::closest(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  const MeshTopology& t = *m.topology;
  Minimizer search{m.vertices, t.faces, p};
  if (m.nearest) {  // the bound: a face of the nearest surface vertex
    const double q[3] = {p.x(), p.y(), p.z()};
    Eigen::Index nearest = 0;
    double d2 = 0;
    m.nearest->index->knnSearch(q, 1, &nearest, &d2);
    search.minimumOnObject(t.surface_vertex_face[static_cast<std::size_t>(nearest)]);
  }
  Eigen::BVMinimize(m.tree, search);
  ClosestPoint r;
  r.face = search.best_face;
  const int f = r.face;
  const FacesXi& faces = t.faces;
  r.point = closest_point_on_triangle(p, m.vertices.row(faces(f, 0)).transpose(),
                                      m.vertices.row(faces(f, 1)).transpose(),
                                      m.vertices.row(faces(f, 2)).transpose(), &r.barycentric);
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
    normal =
        m.vertex_normal[static_cast<std::size_t>(t.welded[static_cast<std::size_t>(faces(f, k))])];
  } else if (zeros == 1) {  // the edge opposite corner zero_at: from corner zero_at + 1
    normal = m.edge_normal[static_cast<std::size_t>(
        t.face_edge[static_cast<std::size_t>(3 * f + (zero_at + 1) % 3)])];
  } else {
    normal = m.face_normal[static_cast<std::size_t>(f)];
  }
  r.signed_distance = (p - r.point).dot(normal) < 0 ? -r.distance : r.distance;
  return r;
}

}  // namespace freehoi
