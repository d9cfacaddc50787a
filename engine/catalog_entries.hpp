// catalog_entries<C...>(): the CatalogEntry list of a product's components, in the given order.
// Include it only where a catalog is defined (it instantiates every component's JSON writer).
#pragma once

#include <vector>

#include "engine/catalog.hpp"
#include "engine/component_json.hpp"

namespace freehoi {

template <class... C>
std::vector<CatalogEntry> catalog_entries() {
  return {CatalogEntry{&component_info<C>(), [](const void* c, nlohmann::json& out) {
                         out = component_to_json(*static_cast<const C*>(c));
                       }}...};
}

}  // namespace freehoi
