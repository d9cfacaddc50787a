#include "components/entity_json.hpp"

#include "components/catalog.hpp"
#include "engine/component_json.hpp"

namespace freehoi {

nlohmann::json entity_to_json(const ComponentAccess& e) {
  nlohmann::json j = nlohmann::json::object();
#define FREEHOI_JSON(T) \
  if (const T* c = e.find<T>()) j[T::kName] = component_to_json(*c);
  FREEHOI_COMPONENTS(FREEHOI_JSON)
#undef FREEHOI_JSON
  return j;
}

}  // namespace freehoi
