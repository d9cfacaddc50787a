// TouchConfig as JSON (a run's config.json "model"), through its settings visit
// (engine/settings.hpp), so that nlohmann's conversions (json{{"model", config}},
// j.get<TouchConfig>()) read and write the same keys the settings files do.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/settings.hpp"
#include "systems/touch/touch_config.hpp"

namespace freehoi {

inline void to_json(nlohmann::json& j, const TouchConfig& c) { j = settings_to_json(c); }
inline void from_json(const nlohmann::json& j, TouchConfig& c) {
  settings_from_json(c, j, "model");
}

}  // namespace freehoi
