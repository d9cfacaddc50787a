// An entity's catalog components as one JSON object {component name: {field: value}}
// (`freehoi show`; tests compare stores with it).
#pragma once

#include <nlohmann/json.hpp>

#include "engine/catalog.hpp"
#include "engine/component_access.hpp"

namespace freehoi {

nlohmann::json entity_to_json(const ComponentAccess& entity, const ComponentCatalog& catalog);

}  // namespace freehoi
