// A dense runtime number per component type, used to index pools (as EnTT's type_seq does).
// Numbers are assigned on first use and are only meaningful inside one process; the store
// names components by their schema name instead.
#pragma once

#include <atomic>
#include <cstdint>

namespace freehoi {

using ComponentTypeId = std::uint32_t;

namespace detail {
inline std::atomic<ComponentTypeId>& component_type_counter() {
  static std::atomic<ComponentTypeId> counter{0};
  return counter;
}
}  // namespace detail

template <class T>
ComponentTypeId component_type_id() {
  static const ComponentTypeId id = detail::component_type_counter()++;
  return id;
}

}  // namespace freehoi
