// The registry: which entities exist and which components each one has.
//
// Public calls take stable EntityIds; internally every entity has a dense Slot so that pools
// are sparse sets indexed by slot (EnTT's layout) rather than hash maps. Views and the
// scheduler iterate slots; id(slot) gives the stable id back.
//
// Thread rule: creating or destroying entities, and adding or removing components, are
// structural changes and must not overlap any iteration. get/find on existing components may
// run concurrently from many threads, and distinct components may be written concurrently.
// Call prepare<T>() (or prepare(type)) for every type a parallel phase touches, so that no pool
// is created during it.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "engine/component_info.hpp"
#include "engine/component_type.hpp"
#include "engine/entity.hpp"
#include "engine/sparse_set.hpp"

namespace freehoi {

class EntityRecord;

template <class... T>
struct Exclude {};
template <class... T>
inline constexpr Exclude<T...> exclude{};

template <class IncludeList, class ExcludeList>
class View;

class Registry {
 public:
  // A new entity with the next unused sequential id.
  EntityId create();
  // A new entity with a given id (from a source key or a store). Throws if it exists.
  void create(EntityId id);
  bool valid(EntityId id) const { return slot_of_.count(id) != 0; }
  void destroy(EntityId id);
  std::size_t size() const { return slot_of_.size(); }
  void clear();

  Slot slot(EntityId id) const {
    auto it = slot_of_.find(id);
    return it == slot_of_.end() ? kNoSlot : it->second;
  }
  EntityId id(Slot s) const { return ids_[s]; }
  // Every live entity's slot, in slot order (creation order unless slots were reused).
  std::vector<Slot> slots() const;

  template <class T>
  Pool<T>& prepare() {
    return static_cast<Pool<T>&>(prepare(component_info<T>()));
  }
  PoolBase& prepare(const ComponentInfo& info);
  PoolBase* pool(ComponentTypeId type) const {
    return type < pools_.size() ? pools_[type].get() : nullptr;
  }
  template <class T>
  Pool<T>* pool() const {
    return static_cast<Pool<T>*>(pool(component_type_id<T>()));
  }

  template <class T>
  T& emplace(EntityId e, T value = T{}) {
    return prepare<T>().emplace(checked_slot(e), std::move(value));
  }
  template <class T>
  T* find(EntityId e) const {
    Pool<T>* p = pool<T>();
    const Slot s = slot(e);
    return p && s != kNoSlot ? p->find(s) : nullptr;
  }
  template <class T>
  T& get(EntityId e) const {
    if (T* c = find<T>(e)) return *c;
    throw std::out_of_range("entity " + std::to_string(e) + " has no component of this type");
  }
  template <class T>
  bool has(EntityId e) const {
    return find<T>(e) != nullptr;
  }
  template <class T>
  void remove(EntityId e) {
    if (Pool<T>* p = pool<T>()) p->erase(checked_slot(e));
  }

  // Creates an entity with the record's id and moves every component of the record into it
  // (a streaming run's results gathered for whole-set work). Throws if the id exists.
  void adopt(EntityRecord& record);

  template <class... I, class... E>
  View<std::tuple<I...>, std::tuple<E...>> view(Exclude<E...> = {});

 private:
  Slot checked_slot(EntityId e) const {
    const Slot s = slot(e);
    if (s == kNoSlot) throw std::out_of_range("entity " + std::to_string(e) + " does not exist");
    return s;
  }

  std::vector<EntityId> ids_;  // slot -> id (kNullEntity when free)
  std::vector<Slot> free_slots_;
  std::unordered_map<EntityId, Slot> slot_of_;
  std::vector<std::unique_ptr<PoolBase>> pools_;  // by ComponentTypeId
  EntityId next_id_ = 0;
};

}  // namespace freehoi

#include "engine/view.hpp"
