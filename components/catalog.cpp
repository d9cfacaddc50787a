#include "components/catalog.hpp"

namespace freehoi {

const ComponentCatalog& component_catalog() {
#define FREEHOI_INFO(T) &component_info<T>(),
  static const ComponentCatalog catalog({FREEHOI_COMPONENTS(FREEHOI_INFO)});
#undef FREEHOI_INFO
  return catalog;
}

const char* split_name(std::uint8_t split) {
  switch (split) {
    case 1: return "train";
    case 2: return "val";
    case 3: return "test";
    default: return "none";
  }
}

bool parse_split(const std::string& name, std::uint8_t* out) {
  static const char* kNames[] = {"none", "train", "val", "test"};
  for (std::uint8_t i = 0; i < 4; ++i)
    if (name == kNames[i]) {
      *out = i;
      return true;
    }
  return false;
}

}  // namespace freehoi
