#include "systems/touch/epoch_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace freehoi {

bool weighted_epochs(const std::vector<double>& weights) {
  if (weights.empty()) return false;
  for (double w : weights)
    if (!(w > 0) || !std::isfinite(w)) return false;
  return std::any_of(weights.begin(), weights.end(), [&](double w) { return w != weights[0]; });
}

std::vector<std::size_t> epoch_positions(const std::vector<double>& weights, bool use_weights,
                                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> order(weights.size());
  if (use_weights && weighted_epochs(weights)) {
    // Inverse-CDF draws on the cumulative weights: the same numbers from the same seed on
    // every standard library (std::discrete_distribution's algorithm is unspecified).
    std::vector<double> cumulative(weights.size());
    std::partial_sum(weights.begin(), weights.end(), cumulative.begin());
    const double total = cumulative.back();
    for (std::size_t& p : order) {
      const double u = std::generate_canonical<double, 53>(rng) * total;
      p = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) -
                                   cumulative.begin());
      p = std::min(p, weights.size() - 1);
    }
    return order;
  }
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

}  // namespace freehoi
