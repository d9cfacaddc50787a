// A deterministic partition of a run's entities into N parts, for scale-out: N array tasks
// (Slurm, or any scheduler) each run the same command with --part I/N and write their own
// store, with no coordination; `freehoi merge` joins the stores.
//
//   entity e belongs to part  mix(e.id) mod N,  parts numbered 0 .. N-1
//
// e.id is the FNV-1a hash of the entity's source key (entity.hpp), so the part is a function
// of the key alone: the same on every machine, whatever the thread count or listing order.
// mix is SplitMix64's finalizer, which spreads FNV's low bits evenly over the parts.
#pragma once

#include <cstdint>
#include <string>

#include "engine/entity.hpp"

namespace freehoi {

struct Part {
  int index = 0;  // I, 0 <= I < count
  int count = 1;  // N >= 1; 1 = the whole run

  bool whole() const { return count == 1; }
  bool contains(EntityId id) const {
    std::uint64_t z = id + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return z % static_cast<std::uint64_t>(count) == static_cast<std::uint64_t>(index);
  }
  std::string to_string() const { return std::to_string(index) + "/" + std::to_string(count); }

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("index", s.index, "I of --part I/N");
    v("count", s.count, "N of --part I/N (1: the whole run)");
  }
};

// "I/N" with 0 <= I < N; throws std::invalid_argument saying what is wrong.
Part parse_part(const std::string& text);

}  // namespace freehoi
