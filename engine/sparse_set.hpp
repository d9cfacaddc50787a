// Sparse-set storage, after EnTT's sparse_set: a paged sparse array maps a slot (the registry's
// dense internal handle of an entity) to a position in a packed dense array. Lookup, insert and
// swap-and-pop erase are O(1); iteration walks contiguous memory.
//
// Thread rule: many threads may read, or write distinct elements of, a set while nothing is
// inserted or erased. Structural changes happen only at the scheduler's sync points.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace freehoi {

// Dense internal handle of an entity inside one Registry (not stable across runs).
using Slot = std::uint32_t;
inline constexpr Slot kNoSlot = ~Slot{0};

class SparseSet {
 public:
  static constexpr std::size_t kPageSize = 4096;

  bool contains(Slot s) const {
    const std::size_t page = s / kPageSize;
    return page < pages_.size() && pages_[page] && (*pages_[page])[s % kPageSize] != kNoSlot;
  }
  // Position of s in dense(), or kNoSlot.
  Slot index(Slot s) const {
    const std::size_t page = s / kPageSize;
    if (page >= pages_.size() || !pages_[page]) return kNoSlot;
    return (*pages_[page])[s % kPageSize];
  }
  std::size_t size() const { return dense_.size(); }
  bool empty() const { return dense_.empty(); }
  const std::vector<Slot>& dense() const { return dense_; }

 protected:
  // Adds s at the back of dense(); caller guarantees !contains(s).
  void insert_slot(Slot s) {
    ref(s) = static_cast<Slot>(dense_.size());
    dense_.push_back(s);
  }
  // Removes s by moving the last element into its place; returns the freed position so the
  // derived storage can move its payload the same way.
  Slot erase_slot(Slot s) {
    const Slot pos = index(s);
    const Slot last = dense_.back();
    dense_[pos] = last;
    ref(last) = pos;
    ref(s) = kNoSlot;
    dense_.pop_back();
    return pos;
  }
  void clear_slots() {
    pages_.clear();
    dense_.clear();
  }

 private:
  using Page = std::array<Slot, kPageSize>;
  Slot& ref(Slot s) {
    const std::size_t page = s / kPageSize;
    if (page >= pages_.size()) pages_.resize(page + 1);
    if (!pages_[page]) {
      pages_[page] = std::make_unique<Page>();
      pages_[page]->fill(kNoSlot);
    }
    return (*pages_[page])[s % kPageSize];
  }

  std::vector<std::unique_ptr<Page>> pages_;
  std::vector<Slot> dense_;
};

// Type-erased face of a component pool, so the registry and scheduler can handle pools of
// every component type alike.
class PoolBase : public SparseSet {
 public:
  virtual ~PoolBase() = default;
  virtual void* find_raw(Slot s) = 0;
  virtual void* emplace_default(Slot s) = 0;
  // Inserts or replaces with the value at `value` (of this pool's type), moved from.
  virtual void* emplace_moved(Slot s, void* value) = 0;
  virtual void erase(Slot s) = 0;
  virtual void clear() = 0;
};

// Components of type T, packed in the order of dense().
template <class T>
class Pool final : public PoolBase {
 public:
  T* find(Slot s) {
    const Slot i = index(s);
    return i == kNoSlot ? nullptr : &values_[i];
  }
  const T* find(Slot s) const {
    const Slot i = index(s);
    return i == kNoSlot ? nullptr : &values_[i];
  }
  // Inserts or replaces.
  T& emplace(Slot s, T value) {
    if (T* existing = find(s)) return *existing = std::move(value);
    insert_slot(s);
    values_.push_back(std::move(value));
    return values_.back();
  }
  void erase(Slot s) override {
    if (!contains(s)) return;
    const Slot pos = erase_slot(s);
    if (pos != values_.size() - 1) values_[pos] = std::move(values_.back());
    values_.pop_back();
  }
  void clear() override {
    clear_slots();
    values_.clear();
  }
  void* find_raw(Slot s) override { return find(s); }
  void* emplace_default(Slot s) override { return &emplace(s, T{}); }
  void* emplace_moved(Slot s, void* value) override {
    return &emplace(s, std::move(*static_cast<T*>(value)));
  }
  std::vector<T>& values() { return values_; }

 private:
  std::vector<T> values_;
};

}  // namespace freehoi
