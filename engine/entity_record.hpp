// EntityRecord: one entity and its components travelling alone through a streaming pipeline.
// It owns its components, so in-flight entities share nothing and need no locks.
//
// Thread rule: systems that do not conflict may work on one record at the same time (each on
// its own components) once reserve() has made room for every type they touch; emplacing a type
// beyond that room is a structural change.
#pragma once

#include <memory>
#include <vector>

#include "engine/component_access.hpp"

namespace freehoi {

class EntityRecord final : public ComponentAccess {
 public:
  explicit EntityRecord(EntityId id = kNullEntity) : id_(id) {}
  EntityId id() const override { return id_; }
  void set_id(EntityId id) { id_ = id; }

  void* find(ComponentTypeId type) const override {
    return type < boxes_.size() && boxes_[type] ? boxes_[type]->ptr : nullptr;
  }
  void* emplace(const ComponentInfo& info) override {
    if (info.type >= boxes_.size()) boxes_.resize(info.type + 1);
    if (!boxes_[info.type]) boxes_[info.type] = info.make_box();
    return boxes_[info.type]->ptr;
  }
  void remove(ComponentTypeId type) override {
    if (type < boxes_.size()) boxes_[type].reset();
  }
  // Room for component types below `types` (no reallocation while systems run).
  void reserve(ComponentTypeId types) {
    if (boxes_.size() < types) boxes_.resize(types);
  }
  void clear() {
    for (auto& b : boxes_) b.reset();
  }
  template <class T>
  T& emplace(T value) {
    T& slot = ComponentAccess::emplace<T>();
    slot = std::move(value);
    return slot;
  }
  using ComponentAccess::emplace;
  using ComponentAccess::find;

  // Every component it holds (for moving it into a registry).
  const std::vector<std::unique_ptr<AnyBox>>& boxes() const { return boxes_; }

 private:
  EntityId id_;
  std::vector<std::unique_ptr<AnyBox>> boxes_;  // by ComponentTypeId
};

// One registry entity seen as a ComponentAccess (batch mode). Lives on the stack of a loop and
// keeps a pointer to the registry, which must outlive it.
class Registry;
class RegistryAccess final : public ComponentAccess {
 public:
  RegistryAccess(Registry& r, Slot s);
  EntityId id() const override;
  void* find(ComponentTypeId type) const override;
  void* emplace(const ComponentInfo& info) override;
  void remove(ComponentTypeId type) override;

 private:
  Registry* reg_;
  Slot slot_;
};

}  // namespace freehoi
