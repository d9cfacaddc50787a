#include "components/catalog.hpp"

namespace freehoi {

const ComponentCatalog& component_catalog() {
  static const ComponentCatalog catalog({
      &component_info<SourceFile>(),   &component_info<ClipMeta>(),
      &component_info<FramePair>(),    &component_info<Masks>(),
      &component_info<ObjectMesh>(),   &component_info<ObjectPoints>(),
      &component_info<Camera>(),       &component_info<ManoParams>(),
      &component_info<HandVertices>(), &component_info<Joints21>(),
      &component_info<ContactMaps>(),  &component_info<PartContacts>(),
      &component_info<Captions>(),     &component_info<TextFeatures>(),
      &component_info<Split>(),        &component_info<Quality>(),
      &component_info<Failure>(),      &component_info<Provenance>(),
  });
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
