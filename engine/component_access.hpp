// ComponentRef names a component type at run time (pool and box factories included), and
// ComponentAccess is one entity's components seen through either the registry (batch mode) or
// an EntityRecord (streaming mode), so systems and the store writer work on both.
#pragma once

#include <memory>
#include <string>
#include <typeinfo>

#include "engine/component_type.hpp"
#include "engine/entity.hpp"
#include "engine/sparse_set.hpp"

namespace freehoi {

// Owns one component of any type (streaming mode keeps an entity's components in these).
struct AnyBox {
  virtual ~AnyBox() = default;
  void* ptr = nullptr;
};
template <class T>
struct Box final : AnyBox {
  Box() { ptr = &value; }
  T value{};
};

struct ComponentRef {
  ComponentTypeId type = 0;
  std::string name;
  std::unique_ptr<PoolBase> (*make_pool)() = nullptr;
  std::unique_ptr<AnyBox> (*make_box)() = nullptr;
};

template <class T>
ComponentRef component_ref() {
  ComponentRef r;
  r.type = component_type_id<T>();
  if constexpr (requires { T::kName; }) r.name = T::kName;
  else r.name = typeid(T).name();
  r.make_pool = []() -> std::unique_ptr<PoolBase> { return std::make_unique<Pool<T>>(); };
  r.make_box = []() -> std::unique_ptr<AnyBox> { return std::make_unique<Box<T>>(); };
  return r;
}

class ComponentAccess {
 public:
  virtual ~ComponentAccess() = default;
  virtual EntityId id() const = 0;
  // The component of that type, or nullptr.
  virtual void* find(ComponentTypeId type) const = 0;
  // The component, default-constructed first if absent.
  virtual void* emplace(const ComponentRef& ref) = 0;
  virtual void remove(ComponentTypeId type) = 0;

  template <class T>
  T* find() const {
    return static_cast<T*>(find(component_type_id<T>()));
  }
};

}  // namespace freehoi
