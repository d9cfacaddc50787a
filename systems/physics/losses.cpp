#include "systems/physics/losses.hpp"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <stdexcept>

namespace freehoi {

namespace {

LossTerm zero_term(Eigen::Index nv) {
  LossTerm t;
  t.grad_vertices.setZero(nv, 3);
  return t;
}

std::vector<Eigen::Index> selected(const std::vector<std::uint8_t>& map, Eigen::Index expected,
                                   const char* what) {
  if (static_cast<Eigen::Index>(map.size()) != expected)
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(map.size()) +
                                " values for " + std::to_string(expected) + " points");
  std::vector<Eigen::Index> idx;
  for (std::size_t i = 0; i < map.size(); ++i)
    if (map[i]) idx.push_back(static_cast<Eigen::Index>(i));
  return idx;
}

// Soft nearest neighbour of y among the rows of P: weights softmax(-|y - P_i|^2 / tau), kept
// sparse. Weights below e^-40 of the nearest's (4e-18, under the rounding of a sum that holds
// the nearest's weight 1) are 0, so only the points with |y - P_i|^2 <= d_min + 40 tau count;
// a k-d tree finds them (nanoflann radius search) instead of a pass over all of P. The sums
// run over those points in index order, as a dense pass that adds the zeros would: the result
// is the dense one's, bit for bit.
using PointTree = nanoflann::KDTreeEigenMatrixAdaptor<PointsXd, 3, nanoflann::metric_L2_Simple>;

// The points of the tree within squared distance r2 of q (with slack for nanoflann's own
// rounding: callers decide with exact distances), in ascending index order.
void points_within(const PointTree& tree, const double* q, double r2,
                   std::vector<std::pair<Eigen::Index, double>>& hits) {
  tree.index->radiusSearch(q, r2 * (1 + 1e-9) + 1e-300, hits,
                           nanoflann::SearchParams(32, 0.f, false));
  std::sort(hits.begin(), hits.end());
}
struct SoftNearest {
  Eigen::Vector3d point;
  std::vector<Eigen::Index> index;  // the points with a non-zero weight, ascending
  std::vector<double> w;            // their weights (sum 1)
};
SoftNearest soft_nearest(const Eigen::Vector3d& y, const PointsXd& P, const PointTree& tree,
                         double tau) {
  const double q[3] = {y.x(), y.y(), y.z()};
  Eigen::Index nearest = 0;
  double nearest_d2 = 0;
  tree.index->knnSearch(q, 1, &nearest, &nearest_d2);
  const double d_nearest = (P.row(nearest).transpose() - y).squaredNorm();
  std::vector<std::pair<Eigen::Index, double>> hits;
  points_within(tree, q, d_nearest + 40.0 * tau, hits);
  SoftNearest s;
  std::vector<double> d(hits.size());
  double best = d_nearest;
  for (std::size_t k = 0; k < hits.size(); ++k) {
    d[k] = (P.row(hits[k].first).transpose() - y).squaredNorm();
    best = std::min(best, d[k]);
  }
  double sum = 0;
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const double a = (d[k] - best) / tau;  // shifted by the nearest for stability
    if (a > 40.0) continue;
    s.index.push_back(hits[k].first);
    s.w.push_back(std::exp(-a));
    sum += s.w.back();
  }
  s.point.setZero();
  for (std::size_t k = 0; k < s.index.size(); ++k) {
    s.w[k] /= sum;
    s.point += s.w[k] * P.row(s.index[k]).transpose();
  }
  return s;
}

// (d soft_nearest / d y)^T g = (2 / tau) sum_i w_i (P_i - m)((P_i - m) . g).
Eigen::Vector3d soft_nearest_vjp(const SoftNearest& s, const PointsXd& P, double tau,
                                 const Eigen::Vector3d& g) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < s.index.size(); ++k) {
    const Eigen::Vector3d d = P.row(s.index[k]).transpose() - s.point;
    out += s.w[k] * d * d.dot(g);
  }
  return 2.0 / tau * out;
}

// Adds (d soft_nearest(y) / d P_j)^T g to grad.row(j) for every j:
// w_j g + (2 / tau) w_j (y - P_j)((P_j - m) . g).
void soft_nearest_vjp_points(const SoftNearest& s, const PointsXd& P, double tau,
                             const Eigen::Vector3d& y, const Eigen::Vector3d& g, PointsXd& grad) {
  for (std::size_t k = 0; k < s.index.size(); ++k) {
    const double w = s.w[k];
    const Eigen::Vector3d pj = P.row(s.index[k]).transpose();
    grad.row(s.index[k]) += (w * g + 2.0 / tau * w * (y - pj) * (pj - s.point).dot(g)).transpose();
  }
}

Eigen::Vector3d sign(const Eigen::Vector3d& r) {
  return {r.x() > 0   ? 1.0
          : r.x() < 0 ? -1.0
                      : 0.0,
          r.y() > 0   ? 1.0
          : r.y() < 0 ? -1.0
                      : 0.0,
          r.z() > 0   ? 1.0
          : r.z() < 0 ? -1.0
                      : 0.0};
}

}  // namespace

struct PointIndex::Impl {
  PointsXd points;
  std::unique_ptr<PointTree> tree;
};
PointIndex::PointIndex(const PointsXd& points) : impl_(std::make_unique<Impl>()) {
  impl_->points = points;
  impl_->tree = std::make_unique<PointTree>(3, std::cref(impl_->points), 10);
}
PointIndex::~PointIndex() = default;
const PointsXd& PointIndex::points() const { return impl_->points; }

LossTerm penetration_loss(const PointsXd& V, const HandPhysics& hand, const MeshDistance& object,
                          const PointsXd& O, const InsideTest* object_inside) {
  LossTerm t = zero_term(V.rows());
  // Hand vertices inside the object: d(depth^2)/dv = 2 (v - c), c the closest surface point.
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (object_inside && !object_inside->inside(V.row(v).transpose())) continue;
    const ClosestPoint cp = object.closest(V.row(v).transpose());
    if (!object_inside && cp.signed_distance >= 0) continue;
    t.value += cp.distance * cp.distance / static_cast<double>(V.rows());
    t.grad_vertices.row(v) +=
        2.0 * (V.row(v) - cp.point.transpose()) / static_cast<double>(V.rows());
  }
  if (O.rows() == 0) return t;
  // Object points inside the sealed hand: the closest point c = sum_k b_k s_k moves with the
  // sealed vertices s_k; d(depth^2)/ds_k = 2 b_k (c - o).
  const PointsXd S = sealed_positions(hand.seal, V);
  // Only object points inside the hand's box can be inside the hand.
  const Eigen::RowVector3d lo = S.colwise().minCoeff(), hi = S.colwise().maxCoeff();
  std::vector<Eigen::Index> near;
  for (Eigen::Index i = 0; i < O.rows(); ++i)
    if ((O.row(i).array() >= lo.array()).all() && (O.row(i).array() <= hi.array()).all())
      near.push_back(i);
  if (near.empty()) return t;
  // Ray parity first (cheap: most points in the box are outside), then the closest point on
  // the posed hand's surface, built only when some point is inside.
  const InsideTest in_hand(S.cast<float>(), hand.seal.faces);
  std::vector<Eigen::Index> inside;
  for (Eigen::Index i : near)
    if (in_hand.inside(O.row(i).transpose())) inside.push_back(i);
  if (inside.empty()) return t;
  const MeshDistance surface =
      hand.sealed_surface ? hand.sealed_surface->moved_to(S) : MeshDistance(S, hand.seal.faces);
  PointsXd grad_sealed = PointsXd::Zero(S.rows(), 3);
  for (Eigen::Index i : inside) {
    const Eigen::Vector3d o = O.row(i).transpose();
    const ClosestPoint cp = surface.closest(o);
    if (cp.signed_distance >= 0) continue;
    t.value += cp.distance * cp.distance / static_cast<double>(O.rows());
    for (int k = 0; k < 3; ++k)
      grad_sealed.row(hand.seal.faces(cp.face, k)) +=
          (2.0 * cp.barycentric[static_cast<std::size_t>(k)] * (cp.point - o) /
           static_cast<double>(O.rows()))
              .transpose();
  }
  // Back to the model's vertices: welded vertex -> its representative, a loop centroid ->
  // equally to the loop's vertices.
  for (int i = 0; i < hand.seal.welded_count; ++i)
    t.grad_vertices.row(hand.seal.representative[static_cast<std::size_t>(i)]) +=
        grad_sealed.row(i);
  for (std::size_t k = 0; k < hand.seal.loops.size(); ++k) {
    const auto& loop = hand.seal.loops[k];
    const Eigen::RowVector3d g =
        grad_sealed.row(hand.seal.welded_count + static_cast<Eigen::Index>(k)) /
        static_cast<double>(loop.size());
    for (int i : loop)
      t.grad_vertices.row(hand.seal.representative[static_cast<std::size_t>(i)]) += g;
  }
  return t;
}

LossTerm contact_loss(const PointsXd& V, const std::vector<std::uint8_t>& hand_contact,
                      const MeshDistance& object, const PointsXd& O,
                      const std::vector<std::uint8_t>& object_contact) {
  LossTerm t = zero_term(V.rows());
  const auto ch = selected(hand_contact, V.rows(), "hand contact map");
  const auto co = selected(object_contact, O.rows(), "object contact map");
  for (Eigen::Index v : ch) {
    const ClosestPoint cp = object.closest(V.row(v).transpose());
    t.value += cp.distance * cp.distance / static_cast<double>(ch.size());
    t.grad_vertices.row(v) +=
        2.0 * (V.row(v) - cp.point.transpose()) / static_cast<double>(ch.size());
  }
  // Nearest hand vertex from a k-d tree over this pose's hand; ties go to the lowest index, as
  // an exhaustive pass would choose.
  if (co.empty()) return t;
  const PointTree hand_tree(3, std::cref(V), 10);
  std::vector<std::pair<Eigen::Index, double>> hits;
  for (Eigen::Index i : co) {
    const double q[3] = {O(i, 0), O(i, 1), O(i, 2)};
    Eigen::Index best = 0;
    double d2 = 0;
    hand_tree.index->knnSearch(q, 1, &best, &d2);
    d2 = (V.row(best) - O.row(i)).squaredNorm();
    points_within(hand_tree, q, d2, hits);
    for (const auto& hit : hits) {  // the exact distances decide, not nanoflann's rounding
      const double e = (V.row(hit.first) - O.row(i)).squaredNorm();
      if (e < d2 || (e == d2 && hit.first < best)) d2 = e, best = hit.first;
    }
    t.value += d2 / static_cast<double>(co.size());
    t.grad_vertices.row(best) += 2.0 * (V.row(best) - O.row(i)) / static_cast<double>(co.size());
  }
  return t;
}

LossTerm cycle_loss(const PointsXd& V, const std::vector<std::uint8_t>& hand_contact,
                    const PointsXd& O, const std::vector<std::uint8_t>& object_contact, double tau,
                    const PointIndex* object_index) {
  if (!(tau > 0)) throw std::invalid_argument("cycle loss: tau must be > 0");
  LossTerm t = zero_term(V.rows());
  const auto ch = selected(hand_contact, V.rows(), "hand contact map");
  const auto co = selected(object_contact, O.rows(), "object contact map");
  if (O.rows() == 0) return t;
  if (object_index && object_index->points().rows() != O.rows())
    throw std::invalid_argument("cycle loss: the point index holds " +
                                std::to_string(object_index->points().rows()) + " points for " +
                                std::to_string(O.rows()) + " object points");
  std::unique_ptr<PointTree> own;
  if (!object_index) own = std::make_unique<PointTree>(3, std::cref(O), 10);
  const PointTree& object_tree = object_index ? *object_index->impl().tree : *own;
  const PointTree hand_tree(3, std::cref(V), 10);
  for (Eigen::Index a : ch) {  // h -> Phi(h) = y -> Psi(y), residual Psi(y) - h
    const Eigen::Vector3d h = V.row(a).transpose();
    const SoftNearest phi = soft_nearest(h, O, object_tree, tau);
    const SoftNearest psi = soft_nearest(phi.point, V, hand_tree, tau);
    const Eigen::Vector3d r = psi.point - h, g = sign(r) / static_cast<double>(ch.size());
    t.value += r.cwiseAbs().sum() / static_cast<double>(ch.size());
    t.grad_vertices.row(a) -= g.transpose();
    soft_nearest_vjp_points(psi, V, tau, phi.point, g, t.grad_vertices);
    const Eigen::Vector3d gy = soft_nearest_vjp(psi, V, tau, g);
    t.grad_vertices.row(a) += soft_nearest_vjp(phi, O, tau, gy).transpose();
  }
  for (Eigen::Index b : co) {  // o -> Psi(o) = z -> Phi(z), residual Phi(z) - o
    const Eigen::Vector3d o = O.row(b).transpose();
    const SoftNearest psi = soft_nearest(o, V, hand_tree, tau);
    const SoftNearest phi = soft_nearest(psi.point, O, object_tree, tau);
    const Eigen::Vector3d r = phi.point - o, g = sign(r) / static_cast<double>(co.size());
    t.value += r.cwiseAbs().sum() / static_cast<double>(co.size());
    const Eigen::Vector3d gz = soft_nearest_vjp(phi, O, tau, g);
    soft_nearest_vjp_points(psi, V, tau, o, gz, t.grad_vertices);
  }
  return t;
}

LossTerm anatomy_loss(const AnatomyLimits& a, const std::array<double, 45>& pose) {
  LossTerm t;
  for (int j = 1; j < 16; ++j) {
    const Eigen::Vector3d aa(pose[static_cast<std::size_t>(3 * (j - 1))],
                             pose[static_cast<std::size_t>(3 * (j - 1) + 1)],
                             pose[static_cast<std::size_t>(3 * (j - 1) + 2)]);
    const Eigen::Matrix3d& F = a.frame[static_cast<std::size_t>(j)];
    const Eigen::Vector3d angle = F.transpose() * aa;
    Eigen::Vector3d d_angle = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) {
      const double lo = a.limits[static_cast<std::size_t>(j)](c, 0),
                   hi = a.limits[static_cast<std::size_t>(j)](c, 1);
      if (angle[c] > hi)
        t.value += (angle[c] - hi) * (angle[c] - hi), d_angle[c] = 2 * (angle[c] - hi);
      if (angle[c] < lo)
        t.value += (lo - angle[c]) * (lo - angle[c]), d_angle[c] = -2 * (lo - angle[c]);
    }
    t.grad_pose.segment<3>(3 * (j - 1)) = F * d_angle;
  }
  return t;
}

LossTerm self_penetration_loss(const SelfCollisionProxy& proxy, const PointsXd& V,
                               const Keypoints21d& K) {
  if (static_cast<Eigen::Index>(proxy.active.size()) != V.rows())
    throw std::invalid_argument("self-penetration: proxy built for " +
                                std::to_string(proxy.active.size()) + " vertices, hand has " +
                                std::to_string(V.rows()));
  LossTerm t = zero_term(V.rows());
  const double n = static_cast<double>(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const std::uint32_t mask = proxy.active[static_cast<std::size_t>(v)];
    if (!mask) continue;
    const Eigen::Vector3d x = V.row(v).transpose();
    for (std::size_t c = 0; c < proxy.capsules.size(); ++c) {
      if (!(mask & (1u << c))) continue;
      const Capsule& cap = proxy.capsules[c];
      const Eigen::Vector3d a = K.row(cap.a).transpose(), b = K.row(cap.b).transpose(), d = b - a;
      const double s = std::clamp((x - a).dot(d) / std::max(d.squaredNorm(), 1e-18), 0.0, 1.0);
      const Eigen::Vector3d q = a + s * d, r = x - q;
      const double dist = r.norm();
      const double depth = cap.radius - dist;
      if (depth <= 0 || dist < 1e-12) continue;
      t.value += depth * depth / n;
      // d(depth^2)/dx = -2 depth r/|r|; the closest point moves with a (1 - s) and b (s) (at the
      // closest point, d dist/d s = 0, so s's own change does not enter).
      const Eigen::Vector3d gx = -2.0 * depth * r / dist / n;
      t.grad_vertices.row(v) += gx.transpose();
      t.grad_keypoints.row(cap.a) -= ((1 - s) * gx).transpose();
      t.grad_keypoints.row(cap.b) -= (s * gx).transpose();
    }
  }
  return t;
}

}  // namespace freehoi
