// Type-erased description of a persistable component type: its schema and the functions that
// move it between C++ objects, pools and store columns. The catalog (components/catalog.hpp)
// lists every component the product knows, in the order that fixes presence bits.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "engine/columns.hpp"
#include "engine/component_access.hpp"
#include "engine/component_type.hpp"
#include "engine/schema.hpp"
#include "engine/sparse_set.hpp"

namespace freehoi {

struct ComponentInfo {
  ComponentSchema schema;
  ComponentTypeId type = 0;
  std::unique_ptr<PoolBase> (*make_pool)() = nullptr;
  std::unique_ptr<AnyBox> (*make_box)() = nullptr;
  // Appends *component (of this type) as one row of `columns` (one per schema field).
  void (*pack)(const void* component, std::vector<FieldColumn>& columns) = nullptr;
  // Fills *component from one row's field data; throws std::runtime_error on size mismatch.
  void (*unpack)(std::vector<FieldData>& fields, void* component) = nullptr;
};

template <class C>
const ComponentInfo& component_info() {
  static const ComponentInfo info = [] {
    ComponentInfo i;
    i.schema = schema_of<C>();
    i.type = component_type_id<C>();
    i.make_pool = []() -> std::unique_ptr<PoolBase> { return std::make_unique<Pool<C>>(); };
    i.make_box = []() -> std::unique_ptr<AnyBox> { return std::make_unique<Box<C>>(); };
    i.pack = [](const void* c, std::vector<FieldColumn>& cols) {
      ColumnPacker p{&cols};
      C::visit(*static_cast<const C*>(c), p);
    };
    i.unpack = [](std::vector<FieldData>& fields, void* c) {
      ColumnUnpacker u{&fields};
      C::visit(*static_cast<C*>(c), u);
    };
    return i;
  }();
  return info;
}

// Ordered list of the persistable component types. Index in the list = presence bit.
class ComponentCatalog {
 public:
  explicit ComponentCatalog(std::vector<const ComponentInfo*> infos) : infos_(std::move(infos)) {}
  const std::vector<const ComponentInfo*>& all() const { return infos_; }
  std::size_t size() const { return infos_.size(); }
  const ComponentInfo& at(std::size_t i) const { return *infos_[i]; }
  // Position in all(), or -1.
  int find(std::string_view name) const {
    for (std::size_t i = 0; i < infos_.size(); ++i)
      if (infos_[i]->schema.name == name) return static_cast<int>(i);
    return -1;
  }
  int find(ComponentTypeId type) const {
    for (std::size_t i = 0; i < infos_.size(); ++i)
      if (infos_[i]->type == type) return static_cast<int>(i);
    return -1;
  }
  template <class C>
  int index_of() const {
    return find(component_type_id<C>());
  }

 private:
  std::vector<const ComponentInfo*> infos_;
};

}  // namespace freehoi
