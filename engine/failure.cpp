#include "engine/failure.hpp"

namespace freehoi {

std::string failure_line(EntityId id, const std::string& key, const Failure& f) {
  std::string s = "entity " + std::to_string(id);
  if (!key.empty()) s += " (" + key + ")";
  for (const std::string* part : {&f.system, &f.component, &f.message})
    if (!part->empty()) s += ": " + *part;
  return s;
}

}  // namespace freehoi
