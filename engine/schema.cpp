#include "engine/schema.hpp"

#include <nlohmann/json.hpp>

namespace freehoi {

std::string ComponentSchema::to_json() const {
  nlohmann::json j;
  j["name"] = name;
  j["version"] = version;
  j["fields"] = nlohmann::json::array();
  for (const FieldSchema& f : fields)
    j["fields"].push_back({{"name", f.name},
                           {"kind", field_kind_name(f.kind)},
                           {"dtype", dtype_name(f.dtype)},
                           {"shape", f.shape},
                           {"unit", f.unit}});
  return j.dump();
}

}  // namespace freehoi
