#include "engine/entity_json.hpp"

namespace freehoi {

nlohmann::json entity_to_json(const ComponentAccess& e, const ComponentCatalog& catalog) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < catalog.size(); ++i) {
    const CatalogEntry& entry = catalog.entry(i);
    if (const void* c = e.find(entry.info->type)) entry.to_json(c, j[entry.info->name]);
  }
  return j;
}

}  // namespace freehoi
