// An entity's components as one JSON object {component name: {field: value}}.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/component_access.hpp"

namespace freehoi {

nlohmann::json entity_to_json(const ComponentAccess& entity);

}  // namespace freehoi
