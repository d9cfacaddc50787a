#include "systems/contact/contact_map.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <nanoflann.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "components/hand_vertices.hpp"
#include "components/object_points.hpp"

namespace freehoi {

namespace {

using Tree = nanoflann::KDTreeEigenMatrixAdaptor<PointsXd, 3, nanoflann::metric_L2_Simple>;

double squared_distance(const PointsXd& a, Eigen::Index i, const PointsXd& b, Eigen::Index j) {
  const double dx = a(i, 0) - b(j, 0), dy = a(i, 1) - b(j, 1), dz = a(i, 2) - b(j, 2);
  return dx * dx + dy * dy + dz * dz;
}

// A cloud with exact duplicates removed (hand meshes repeat vertices along UV seams), so that
// a k = 1 query has no ties; `first_of[u]` is the lowest original index of unique point u.
struct UniqueCloud {
  PointsXd points;
  std::vector<Eigen::Index> first_of;
};

UniqueCloud unique_points(const PointsXd& cloud) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(cloud.rows()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  auto key = [&](Eigen::Index i) { return std::make_tuple(cloud(i, 0), cloud(i, 1), cloud(i, 2)); };
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return key(a) != key(b) ? key(a) < key(b) : a < b;
  });
  UniqueCloud u;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (k == 0 || key(order[k]) != key(order[k - 1])) u.first_of.push_back(order[k]);
  std::sort(u.first_of.begin(), u.first_of.end());
  u.points.resize(static_cast<Eigen::Index>(u.first_of.size()), 3);
  for (std::size_t k = 0; k < u.first_of.size(); ++k)
    u.points.row(static_cast<Eigen::Index>(k)) = cloud.row(u.first_of[k]);
  return u;
}

// Nearest point of `cloud` (its duplicates removed in `unique`, indexed by `tree`) to every
// row of `query`, as an index into `cloud` (ties to the lowest index); `d2` receives the
// squared distances.
std::vector<Eigen::Index> nearest(const Tree& tree, const UniqueCloud& unique,
                                  const PointsXd& query, std::vector<double>& d2) {
  std::vector<Eigen::Index> out(static_cast<std::size_t>(query.rows()));
  d2.resize(out.size());
  for (Eigen::Index q = 0; q < query.rows(); ++q) {
    const double p[3] = {query(q, 0), query(q, 1), query(q, 2)};
    Eigen::Index u = 0;
    double dist = 0;
    tree.index->knnSearch(p, 1, &u, &dist);
    out[static_cast<std::size_t>(q)] = unique.first_of[static_cast<std::size_t>(u)];
    d2[static_cast<std::size_t>(q)] = squared_distance(query, q, unique.points, u);
  }
  return out;
}

double mean_knn_distance(const Tree& tree, const PointsXd& cloud, int k) {
  const std::size_t kk = std::min<std::size_t>(static_cast<std::size_t>(k) + 1,
                                               static_cast<std::size_t>(cloud.rows()));
  if (kk < 2) return 0.0;
  std::vector<Eigen::Index> idx(kk);
  std::vector<double> dist(kk);
  double sum = 0;
  std::size_t n = 0;
  for (Eigen::Index q = 0; q < cloud.rows(); ++q) {
    const double p[3] = {cloud(q, 0), cloud(q, 1), cloud(q, 2)};
    const std::size_t found = tree.index->knnSearch(p, kk, idx.data(), dist.data());
    // Drop the point itself (distance 0; a duplicate at distance 0 counts as a neighbour).
    bool self_dropped = false;
    for (std::size_t m = 0; m < found; ++m) {
      if (!self_dropped && idx[m] == q) {
        self_dropped = true;
        continue;
      }
      sum += std::sqrt(squared_distance(cloud, q, cloud, idx[m]));
      ++n;
    }
    if (!self_dropped) {  // q was not among its own neighbours (many duplicates): drop the last
      sum -= std::sqrt(squared_distance(cloud, q, cloud, idx[found - 1]));
      --n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

// Stages 2-4 for one side.
std::vector<std::uint8_t> one_side(const PointsXd& cloud, const Tree& tree,
                                   const std::vector<int>& votes, const std::vector<double>& d2,
                                   const ContactMapSettings& s, std::size_t* core_count,
                                   bool* fallback) {
  const std::size_t n = votes.size();
  std::vector<double> voted;
  for (int v : votes)
    if (v > 0) voted.push_back(v);
  const double vote_threshold = voted.empty() ? 1.0 : quantile_linear(voted, 1.0 - s.alpha);
  const double d2_threshold = std::min(quantile_linear(d2, s.beta), s.epsilon_m2);
  std::vector<Eigen::Index> core;
  for (std::size_t i = 0; i < n; ++i)
    if (votes[i] > 0 && votes[i] >= vote_threshold && d2[i] < d2_threshold)
      core.push_back(static_cast<Eigen::Index>(i));
  *fallback = core.empty();
  if (core.empty()) {
    const double q = quantile_linear(d2, s.fallback_quantile);
    for (std::size_t i = 0; i < n; ++i)
      if (d2[i] <= q) core.push_back(static_cast<Eigen::Index>(i));
  }
  *core_count = core.size();
  // Region expansion: every point within r of a core point (radius search around each core
  // point, then the exact test sqrt(d2) <= r so that boundary points are decided as numpy does).
  const double r = s.gamma * mean_knn_distance(tree, cloud, s.knn);
  std::vector<std::uint8_t> mask(n, 0);
  std::vector<std::pair<Eigen::Index, double>> hits;
  const nanoflann::SearchParams params(32, 0.f, false);
  for (Eigen::Index c : core) {
    const double p[3] = {cloud(c, 0), cloud(c, 1), cloud(c, 2)};
    hits.clear();
    tree.index->radiusSearch(p, r * r * (1 + 1e-9) + 1e-300, hits, params);
    for (const auto& [i, d] : hits)
      if (std::sqrt(squared_distance(cloud, i, cloud, c)) <= r)
        mask[static_cast<std::size_t>(i)] = 1;
  }
  for (Eigen::Index c : core) mask[static_cast<std::size_t>(c)] = 1;
  return mask;
}

void check_cloud(const PointsXd& p, const char* what) {
  if (p.rows() == 0) throw std::invalid_argument(std::string(what) + " cloud is empty");
  if (!p.allFinite())
    throw std::invalid_argument(std::string(what) + " cloud has non-finite points");
}

}  // namespace

double quantile_linear(std::vector<double> v, double q) {
  if (v.empty()) throw std::invalid_argument("quantile of an empty set");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double t = pos - static_cast<double>(lo);
  const double a = v[lo], b = v[hi], diff = b - a;
  // numpy's _lerp: from below for t < 0.5, from above otherwise (same rounding as numpy).
  return t >= 0.5 ? b - diff * (1.0 - t) : a + diff * t;
}

ContactMapResult compute_contact_maps(const PointsXd& object_m, const PointsXd& hand_m,
                                      const ContactMapSettings& s) {
  check_cloud(object_m, "object");
  check_cloud(hand_m, "hand");
  const Tree object_tree(3, std::cref(object_m), 10);
  const Tree hand_tree(3, std::cref(hand_m), 10);
  const UniqueCloud object_u = unique_points(object_m), hand_u = unique_points(hand_m);
  // A second tree only for a cloud that has duplicates (sampled object points have none).
  std::unique_ptr<Tree> object_u_tree, hand_u_tree;
  if (object_u.points.rows() != object_m.rows())
    object_u_tree = std::make_unique<Tree>(3, std::cref(object_u.points), 10);
  if (hand_u.points.rows() != hand_m.rows())
    hand_u_tree = std::make_unique<Tree>(3, std::cref(hand_u.points), 10);
  std::vector<double> d2_object, d2_hand;
  const auto nn_of_object =
      nearest(hand_u_tree ? *hand_u_tree : hand_tree, hand_u, object_m, d2_object);  // o -> h
  const auto nn_of_hand =
      nearest(object_u_tree ? *object_u_tree : object_tree, object_u, hand_m, d2_hand);  // h -> o
  std::vector<int> vote_o(static_cast<std::size_t>(object_m.rows()), 0);
  std::vector<int> vote_h(static_cast<std::size_t>(hand_m.rows()), 0);
  for (Eigen::Index j : nn_of_hand) ++vote_o[static_cast<std::size_t>(j)];
  for (Eigen::Index i : nn_of_object) ++vote_h[static_cast<std::size_t>(i)];
  ContactMapResult r;
  r.object =
      one_side(object_m, object_tree, vote_o, d2_object, s, &r.object_core, &r.object_fallback);
  r.hand = one_side(hand_m, hand_tree, vote_h, d2_hand, s, &r.hand_core, &r.hand_fallback);
  return r;
}

System make_contact_map_system(const ContactMapSettings& settings) {
  System s = make_system("contact_map", [settings](const ObjectPoints& obj,
                                                   const HandVertices& hand, ContactMaps& out) {
    if (obj.points.rows() == 0) throw ComponentError("ObjectPoints", "no points");
    if (hand.vertices.rows() == 0) throw ComponentError("HandVertices", "no vertices");
    PointsXd o = obj.points_m();
    PointsXd h = hand.vertices.cast<double>();
    if (!o.allFinite()) throw ComponentError("ObjectPoints", "non-finite points");
    if (!h.allFinite()) throw ComponentError("HandVertices", "non-finite vertices");
    const ContactMapResult r = compute_contact_maps(o, h, settings);
    out.object = r.object;
    out.hand = r.hand;
  });
  s.settings = settings_to_json(settings);
  return s;
}

}  // namespace freehoi
