// ComponentInfo: the one run-time descriptor of a component type. It names the type, makes its
// pool (batch mode) and its box (streaming mode), and, for persistable components, carries
// their schema and the functions that move them in and out of store columns.
//
// A persistable component has `kName`, `kVersion` and one `visit` listing its members
// (engine/field.hpp); the same visit yields the schema, the writer, the reader and the JSON
// form. Any other type (a system's scratch data, a test's struct) is transient: it lives in
// pools and records but is never stored.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <typeinfo>
#include <vector>

#include "engine/columns.hpp"
#include "engine/component_type.hpp"
#include "engine/schema.hpp"
#include "engine/sparse_set.hpp"

namespace freehoi {

struct ComponentInfo;

// Owns one component of any type (streaming mode keeps an entity's components in these).
struct AnyBox {
  virtual ~AnyBox() = default;
  void* ptr = nullptr;
  const ComponentInfo* info = nullptr;
};
template <class T>
struct Box final : AnyBox {
  Box() { ptr = &value; }
  T value{};
};

template <class T>
concept Persistable = requires {
  T::kName;
  T::kVersion;
};

struct ComponentInfo {
  std::string name;  // kName, or the C++ type name of a transient component
  ComponentTypeId type = 0;
  std::unique_ptr<PoolBase> (*make_pool)() = nullptr;
  std::unique_ptr<AnyBox> (*make_box)() = nullptr;

  // Persistable components only (persistent == true).
  bool persistent = false;
  ComponentSchema schema;
  // Appends *component (of this type) as one row of `columns` (one per schema field).
  void (*pack)(const void* component, std::vector<FieldColumn>& columns) = nullptr;
  // Fills *component from one row's field data; throws std::runtime_error on size mismatch.
  void (*unpack)(std::vector<FieldData>& fields, void* component) = nullptr;
};

namespace detail {
// Every descriptor made so far, by type id (for messages that only have the id).
inline std::vector<const ComponentInfo*>& info_table(std::mutex** lock) {
  static std::mutex m;
  static std::vector<const ComponentInfo*> table;
  *lock = &m;
  return table;
}
inline void register_info(const ComponentInfo& info) {
  std::mutex* m = nullptr;
  auto& table = info_table(&m);
  std::lock_guard guard(*m);
  if (table.size() <= info.type) table.resize(info.type + 1, nullptr);
  table[info.type] = &info;
}
}  // namespace detail

// The name of the component type with this id ("component type #N" when none was described).
inline std::string component_name(ComponentTypeId type) {
  std::mutex* m = nullptr;
  auto& table = detail::info_table(&m);
  std::lock_guard guard(*m);
  return type < table.size() && table[type] ? table[type]->name
                                            : "component type #" + std::to_string(type);
}

// The descriptor of T; one static object per type, alive for the whole process.
template <class C>
const ComponentInfo& component_info() {
  static const ComponentInfo info = [] {
    ComponentInfo i;
    i.type = component_type_id<C>();
    i.make_pool = []() -> std::unique_ptr<PoolBase> { return std::make_unique<Pool<C>>(); };
    i.make_box = []() -> std::unique_ptr<AnyBox> {
      auto b = std::make_unique<Box<C>>();
      b->info = &component_info<C>();
      return b;
    };
    if constexpr (Persistable<C>) {
      i.name = C::kName;
      i.persistent = true;
      i.schema = schema_of<C>();
      i.pack = [](const void* c, std::vector<FieldColumn>& cols) {
        ColumnPacker p{&cols};
        C::visit(*static_cast<const C*>(c), p);
      };
      i.unpack = [](std::vector<FieldData>& fields, void* c) {
        ColumnUnpacker u{&fields};
        C::visit(*static_cast<C*>(c), u);
      };
    } else {
      i.name = typeid(C).name();
    }
    return i;
  }();
  static const bool registered = (detail::register_info(info), true);
  (void)registered;
  return info;
}

}  // namespace freehoi
