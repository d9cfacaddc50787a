// The WildO2 contact-map algorithm (paper §A, "Contact Map Computation"), for both sides.
//
// For an object cloud O and a hand cloud H (metres), per side:
//   1. votes: vote_o(i) = #{j : NN_O(h_j) = i}, vote_h(j) = #{i : NN_H(o_i) = j}
//   2. candidates: points whose vote is >= the (1 - alpha) quantile of the votes. The quantile
//      runs over the points that got at least one vote: with ~3000 object points and far fewer
//      hand points most object votes are 0, and over all points the quantile would be 0 and
//      every point a candidate.
//   3. core: candidates whose squared distance to the other cloud d2 is < min(Q_beta(d2), eps).
//      eps is read as a squared distance (k-NN libraries return squared distances):
//      2e-5 m^2, i.e. about 4.5 mm. Q_beta runs over every point of that side. When no
//      candidate passes, the core is every point with d2 <= Q_fallback(d2) (the paper's source
//      note: "take the 10 % quantile").
//   4. region: every point within gamma * dbar of a core point, where dbar is the cloud's mean
//      distance to its k nearest neighbours (self excluded), in metres.
// Quantiles are numpy's default (linear interpolation). Nearest-neighbour ties (duplicate
// vertices at UV seams) go to the lowest index. Everything is computed in double precision.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "components/contact_maps.hpp"
#include "engine/field.hpp"
#include "engine/system.hpp"

namespace freehoi {

struct ContactMapSettings {
  double alpha = 0.4;              // upper vote quantile kept as candidates
  double beta = 0.2;               // distance quantile
  double epsilon_m2 = 2e-5;        // absolute squared-distance threshold, m^2 (~4.5 mm)
  double gamma = 0.2;              // expansion radius, in units of the mean k-NN distance
  int knn = 8;                     // k of the mean k-NN distance
  double fallback_quantile = 0.1;  // used when no candidate passes the distance test

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("alpha", s.alpha, "upper vote quantile kept as candidates");
    v("beta", s.beta, "distance quantile");
    v("epsilon_m2", s.epsilon_m2, "absolute squared-distance threshold, m^2 (~4.5 mm)");
    v("gamma", s.gamma, "expansion radius, in units of the mean k-NN distance");
    v("knn", s.knn, "k of the mean k-NN distance");
    v("fallback_quantile", s.fallback_quantile, "used when no candidate passes the distance test");
  }
};

struct ContactMapResult {
  std::vector<std::uint8_t> object, hand;  // 0/1 per point
  std::size_t object_core = 0;
  std::size_t hand_core = 0;
  bool object_fallback = false;
  bool hand_fallback = false;
};

// Throws std::invalid_argument for empty clouds or non-finite points.
ContactMapResult compute_contact_maps(const PointsXd& object_m, const PointsXd& hand_m,
                                      const ContactMapSettings& settings = {});

// numpy.quantile(values, q) with the default "linear" method (values are copied and sorted).
double quantile_linear(std::vector<double> values, double q);

// System: ObjectPoints (normalized; scaled back to metres) + HandVertices -> ContactMaps.
System make_contact_map_system(const ContactMapSettings& settings = {});

}  // namespace freehoi
