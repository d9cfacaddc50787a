// ComponentAccess: one entity's components seen through either the registry (batch mode) or an
// EntityRecord (streaming mode), so systems and the store writer work on both.
#pragma once

#include "engine/component_info.hpp"
#include "engine/entity.hpp"

namespace freehoi {

class ComponentAccess {
 public:
  virtual ~ComponentAccess() = default;
  virtual EntityId id() const = 0;
  // The component of that type, or nullptr.
  virtual void* find(ComponentTypeId type) const = 0;
  // The component, default-constructed first if absent.
  virtual void* emplace(const ComponentInfo& info) = 0;
  virtual void remove(ComponentTypeId type) = 0;

  template <class T>
  T* find() const {
    return static_cast<T*>(find(component_info<T>().type));
  }
  template <class T>
  T& emplace() {
    return *static_cast<T*>(emplace(component_info<T>()));
  }
};

}  // namespace freehoi
