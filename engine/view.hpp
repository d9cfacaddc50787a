// Views: iterate the entities that have every Include component and none of the Exclude ones.
// Like EnTT, a view owns no storage: it walks the smallest included pool and probes the rest.
#pragma once

#include <algorithm>
#include <tuple>
#include <vector>

#include "engine/registry.hpp"

namespace freehoi {

template <class... I, class... E>
class View<std::tuple<I...>, std::tuple<E...>> {
  static_assert(sizeof...(I) > 0, "a view needs at least one included component");

 public:
  explicit View(const Registry& r)
      : reg_(&r), inc_{r.pool<I>()...}, exc_{static_cast<const PoolBase*>(r.pool<E>())...} {}

  bool contains(Slot s) const {
    for (const PoolBase* p : inc_)
      if (!p || !p->contains(s)) return false;
    for (const PoolBase* p : exc_)
      if (p && p->contains(s)) return false;
    return true;
  }

  // fn(EntityId, I&...) for every matching entity, in the order of the smallest pool.
  template <class Fn>
  void each(Fn&& fn) const {
    for (Slot s : candidates())
      if (contains(s)) call(fn, s, std::index_sequence_for<I...>{});
  }

  // Matching slots, for parallel loops.
  std::vector<Slot> slots() const {
    std::vector<Slot> out;
    for (Slot s : candidates())
      if (contains(s)) out.push_back(s);
    return out;
  }
  std::size_t size_hint() const { return candidates().size(); }

 private:
  const std::vector<Slot>& candidates() const {
    static const std::vector<Slot> kEmpty;
    const PoolBase* smallest = nullptr;
    for (const PoolBase* p : inc_) {
      if (!p) return kEmpty;
      if (!smallest || p->size() < smallest->size()) smallest = p;
    }
    return smallest->dense();
  }
  template <class Fn, std::size_t... K>
  void call(Fn& fn, Slot s, std::index_sequence<K...>) const {
    fn(reg_->id(s), *static_cast<Pool<I>*>(const_cast<PoolBase*>(inc_[K]))->find(s)...);
  }

  const Registry* reg_;
  std::array<const PoolBase*, sizeof...(I)> inc_;
  std::array<const PoolBase*, sizeof...(E)> exc_;
};

template <class... I, class... E>
View<std::tuple<I...>, std::tuple<E...>> Registry::view(Exclude<E...>) {
  return View<std::tuple<I...>, std::tuple<E...>>(*this);
}

}  // namespace freehoi
