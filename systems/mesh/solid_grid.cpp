#include "systems/mesh/solid_grid.hpp"

#include <algorithm>
#include <cmath>

namespace freehoi {

Box3 bounding_box(const PointsXf& v) {
  Box3 b;
  for (Eigen::Index i = 0; i < v.rows(); ++i) b.extend(v.row(i).transpose().cast<double>());
  return b;
}

GridSpec grid_over(const Box3& box, double pitch) {
  GridSpec g;
  g.lo = box.lo;
  g.pitch_m = pitch;
  if (box.empty()) return g;
  // + 1e-4 cell: a 2 cm box of float vertices is 19.9999996 mm wide, and holds 20 cells.
  const Eigen::Vector3d n = (((box.hi - box.lo) / pitch).array() + 1e-4).floor();
  g.nx = static_cast<int>(n.x());
  g.ny = static_cast<int>(n.y());
  g.nz = static_cast<int>(n.z());
  return g;
}

namespace {

// x of the crossing of the ray {(t, y, z)} with triangle (a, b, c), if it crosses. Uses the
// 2D barycentric test in the y-z plane with a half-open rule on edges, so a ray through a
// shared edge is counted once.
bool crossing_x(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                double y, double z, double* x) {
  auto edge = [](double ay, double az, double by, double bz, double py, double pz) {
    return (by - ay) * (pz - az) - (bz - az) * (py - ay);
  };
  double w0 = edge(b.y(), b.z(), c.y(), c.z(), y, z);
  double w1 = edge(c.y(), c.z(), a.y(), a.z(), y, z);
  double w2 = edge(a.y(), a.z(), b.y(), b.z(), y, z);
  const double area = w0 + w1 + w2;
  if (area == 0) return false;  // triangle edge-on to the ray
  if (area < 0) {
    w0 = -w0;
    w1 = -w1;
    w2 = -w2;
  }
  if (w0 < 0 || w1 < 0 || w2 < 0) return false;
  if (w0 == 0 || w1 == 0 || w2 == 0) return false;  // on an edge: the caller nudges the ray
  const double s = std::abs(area);
  *x = (w0 * a.x() + w1 * b.x() + w2 * c.x()) / s;
  return true;
}

// Faces per y-z cell, in face order, as one flat array: cell c's faces are
// tris[start[c] .. start[c + 1]) (two passes, count then fill, instead of a vector per cell).
struct Buckets {
  double y0, z0, cell;
  int ny, nz;
  std::vector<int> start, tris;
};

Buckets bucket_faces(const PointsXf& v, const FacesXi& f, const Box3& yz, double cell) {
  Buckets b;
  b.y0 = yz.lo.y();
  b.z0 = yz.lo.z();
  b.cell = cell;
  b.ny = std::max(1, static_cast<int>(std::ceil((yz.hi.y() - yz.lo.y()) / cell)) + 1);
  b.nz = std::max(1, static_cast<int>(std::ceil((yz.hi.z() - yz.lo.z()) / cell)) + 1);
  const std::size_t cells = static_cast<std::size_t>(b.ny) * b.nz;
  // The cells of face t: [j0, j1] x [k0, k1].
  auto span = [&](Eigen::Index t, int& j0, int& j1, int& k0, int& k1) {
    double ylo = 1e300, yhi = -1e300, zlo = 1e300, zhi = -1e300;
    for (int k = 0; k < 3; ++k) {
      ylo = std::min<double>(ylo, v(f(t, k), 1));
      yhi = std::max<double>(yhi, v(f(t, k), 1));
      zlo = std::min<double>(zlo, v(f(t, k), 2));
      zhi = std::max<double>(zhi, v(f(t, k), 2));
    }
    j0 = std::max(0, static_cast<int>((ylo - b.y0) / cell));
    j1 = std::min(b.ny - 1, static_cast<int>((yhi - b.y0) / cell));
    k0 = std::max(0, static_cast<int>((zlo - b.z0) / cell));
    k1 = std::min(b.nz - 1, static_cast<int>((zhi - b.z0) / cell));
  };
  b.start.assign(cells + 1, 0);
  int j0, j1, k0, k1;
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    span(t, j0, j1, k0, k1);
    for (int j = j0; j <= j1; ++j)
      for (int k = k0; k <= k1; ++k) ++b.start[static_cast<std::size_t>(j) * b.nz + k + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) b.start[c + 1] += b.start[c];
  b.tris.resize(static_cast<std::size_t>(b.start[cells]));
  std::vector<int> fill(b.start.begin(), b.start.end() - 1);
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    span(t, j0, j1, k0, k1);
    for (int j = j0; j <= j1; ++j)
      for (int k = k0; k <= k1; ++k)
        b.tris[static_cast<std::size_t>(fill[static_cast<std::size_t>(j) * b.nz + k]++)] =
            static_cast<int>(t);
  }
  return b;
}

// Sorted crossings of the ray at (y, z) with the mesh.
void crossings(const PointsXf& v, const FacesXi& f, const Buckets& b, double y, double z,
               std::vector<double>& xs) {
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double yy = y + attempt * 1.3e-9 * b.cell, zz = z + attempt * 0.7e-9 * b.cell;
    xs.clear();
    const int j = static_cast<int>((yy - b.y0) / b.cell),
              k = static_cast<int>((zz - b.z0) / b.cell);
    if (j < 0 || k < 0 || j >= b.ny || k >= b.nz) return;
    bool degenerate = false;
    const std::size_t cell = static_cast<std::size_t>(j) * b.nz + k;
    for (int n = b.start[cell]; n < b.start[cell + 1]; ++n) {
      const int t = b.tris[static_cast<std::size_t>(n)];
      const Eigen::Vector3d a = v.row(f(t, 0)).transpose().cast<double>();
      const Eigen::Vector3d bb = v.row(f(t, 1)).transpose().cast<double>();
      const Eigen::Vector3d c = v.row(f(t, 2)).transpose().cast<double>();
      double x;
      if (crossing_x(a, bb, c, yy, zz, &x)) {
        xs.push_back(x);
      } else {
        // A ray exactly through an edge or vertex of a triangle that contains it: retry.
        auto e = [](double ay, double az, double by, double bz, double py, double pz) {
          return (by - ay) * (pz - az) - (bz - az) * (py - ay);
        };
        const double w0 = e(bb.y(), bb.z(), c.y(), c.z(), yy, zz),
                     w1 = e(c.y(), c.z(), a.y(), a.z(), yy, zz),
                     w2 = e(a.y(), a.z(), bb.y(), bb.z(), yy, zz);
        const bool all_nonneg = w0 >= 0 && w1 >= 0 && w2 >= 0,
                   all_nonpos = w0 <= 0 && w1 <= 0 && w2 <= 0;
        if ((all_nonneg || all_nonpos) && (w0 + w1 + w2) != 0) degenerate = true;
      }
    }
    if (!degenerate) break;
  }
  std::sort(xs.begin(), xs.end());
}

}  // namespace

std::vector<std::uint8_t> inside_grid(const PointsXf& v, const FacesXi& f, const GridSpec& g) {
  std::vector<std::uint8_t> out(g.size(), 0);
  if (g.size() == 0 || f.rows() == 0) return out;
  const Box3 box = bounding_box(v);
  const Buckets b = bucket_faces(v, f, box, std::max(g.pitch_m * 4, 1e-6));
  std::vector<double> xs;
  for (int j = 0; j < g.ny; ++j) {
    const double y = g.lo.y() + (j + 0.5) * g.pitch_m;
    for (int k = 0; k < g.nz; ++k) {
      const double z = g.lo.z() + (k + 0.5) * g.pitch_m;
      crossings(v, f, b, y, z, xs);
      if (xs.size() < 2) continue;
      // Walk the column: a point is inside when an odd number of crossings lie below it.
      std::size_t below = 0;
      for (int i = 0; i < g.nx; ++i) {
        const double x = g.lo.x() + (i + 0.5) * g.pitch_m;
        while (below < xs.size() && xs[below] < x) ++below;
        if (below % 2 == 1) out[(static_cast<std::size_t>(i) * g.ny + j) * g.nz + k] = 1;
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> inside_points(const PointsXf& v, const FacesXi& f, const PointsXf& p) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(p.rows()), 0);
  if (f.rows() == 0) return out;
  const InsideTest test(v, f);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    out[static_cast<std::size_t>(i)] = test.inside(p.row(i).transpose().cast<double>()) ? 1 : 0;
  return out;
}

// One ray direction per axis: the mesh with its coordinates rotated so that the axis comes
// first, and that copy's faces bucketed on the other two.
struct InsideTest::Impl {
  struct Axis {
    PointsXf v;
    Buckets b;
  };
  FacesXi f;
  Box3 box;
  Axis axes[3];
  bool parity(int a, const Eigen::Vector3d& p, std::vector<double>& xs) const {
    const Eigen::Vector3d q(p[a], p[(a + 1) % 3], p[(a + 2) % 3]);
    crossings(axes[a].v, f, axes[a].b, q.y(), q.z(), xs);
    return (std::lower_bound(xs.begin(), xs.end(), q.x()) - xs.begin()) % 2 == 1;
  }
};

InsideTest::InsideTest(const PointsXf& v, const FacesXi& f) : impl_(std::make_unique<Impl>()) {
  impl_->f = f;
  impl_->box = bounding_box(v);
  for (int a = 0; a < 3; ++a) {
    Impl::Axis& ax = impl_->axes[a];
    ax.v.resize(v.rows(), 3);
    for (int c = 0; c < 3; ++c) ax.v.col(c) = v.col((a + c) % 3);
    const Box3 box = bounding_box(ax.v);
    ax.b = bucket_faces(ax.v, f, box, std::max((box.hi - box.lo).maxCoeff() / 64, 1e-6));
  }
}
InsideTest::~InsideTest() = default;
InsideTest::InsideTest(InsideTest&&) noexcept = default;

bool InsideTest::inside(const Eigen::Vector3d& p) const {
  if (impl_->f.rows() == 0 || (p.array() < impl_->box.lo.array()).any() ||
      (p.array() > impl_->box.hi.array()).any())
    return false;
  thread_local std::vector<double> xs;
  // Two of three rays: the third is cast only when the first two disagree.
  const bool x = impl_->parity(0, p, xs), y = impl_->parity(1, p, xs);
  return x == y ? x : impl_->parity(2, p, xs);
}

}  // namespace freehoi
