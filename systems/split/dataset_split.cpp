#include "systems/split/dataset_split.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace freehoi {
namespace {

// FNV-1a over the key, then mixed with the seed (SplitMix64's finaliser): a stable order that
// does not depend on std::hash's implementation.
std::uint64_t order_of(const std::string& key, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  h ^= seed + 0x9e3779b97f4a7c15ull;
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

}  // namespace

std::vector<Split> assign_splits(const std::vector<SplitSample>& samples, const SplitSettings& s) {
  constexpr int kPooled = 256;  // not a 7-bit label
  std::map<int, std::size_t> count;
  for (const auto& x : samples) ++count[x.label7];
  std::map<int, std::vector<std::size_t>> categories;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const int label = samples[i].label7;
    categories[count[label] < static_cast<std::size_t>(s.min_category) ? kPooled : label].push_back(
        i);
  }
  std::vector<Split> out(samples.size());
  for (auto& [category, members] : categories) {
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      const auto ha = order_of(samples[a].key, s.seed), hb = order_of(samples[b].key, s.seed);
      return ha != hb ? ha < hb : samples[a].key < samples[b].key;
    });
    const auto n_test = members.size() < 2
                            ? std::size_t{0}
                            : static_cast<std::size_t>(std::lround(
                                  static_cast<double>(members.size()) * s.test_fraction));
    for (std::size_t k = 0; k < members.size(); ++k)
      out[members[k]].split =
          static_cast<std::uint8_t>(k < n_test ? SplitKind::kTest : SplitKind::kTrain);
  }
  std::map<int, std::size_t> train_count;
  std::size_t n_train = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (out[i].split == static_cast<std::uint8_t>(SplitKind::kTrain))
      ++train_count[samples[i].label7], ++n_train;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (out[i].split == static_cast<std::uint8_t>(SplitKind::kTrain))
      out[i].sampling_weight = static_cast<float>(
          static_cast<double>(n_train) / (static_cast<double>(train_count.size()) *
                                          static_cast<double>(train_count[samples[i].label7])));
  return out;
}

}  // namespace freehoi
