// EntityRecord: one entity and its components travelling alone through a streaming pipeline.
// It owns its components, so in-flight entities share nothing and need no locks.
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
  void* emplace(const ComponentRef& ref) override { return emplace(ref.type, ref.make_box); }
  void* emplace(ComponentTypeId type, std::unique_ptr<AnyBox> (*make_box)()) {
    if (type >= boxes_.size()) boxes_.resize(type + 1);
    if (!boxes_[type]) boxes_[type] = make_box();
    return boxes_[type]->ptr;
  }
  void clear() { boxes_.clear(); }
  void remove(ComponentTypeId type) override {
    if (type < boxes_.size()) boxes_[type].reset();
  }
  template <class T>
  T& emplace(T value) {
    static const ComponentRef ref = component_ref<T>();
    T& slot = *static_cast<T*>(emplace(ref));
    slot = std::move(value);
    return slot;
  }
  using ComponentAccess::find;

 private:
  EntityId id_;
  std::vector<std::unique_ptr<AnyBox>> boxes_;  // by ComponentTypeId
};

// One registry entity seen as a ComponentAccess (batch mode). Lives on the stack of a loop.
class Registry;
class RegistryAccess final : public ComponentAccess {
 public:
  RegistryAccess(Registry& r, Slot s);
  EntityId id() const override;
  void* find(ComponentTypeId type) const override;
  void* emplace(const ComponentRef& ref) override;
  void remove(ComponentTypeId type) override;

 private:
  Registry* reg_;
  Slot slot_;
};

}  // namespace freehoi
