// IndexTable: the store's index (one row per entity) gathered from all shards, with string
// codes made global and presence bits mapped to the catalog's order. Queries run on it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/entity.hpp"

namespace freehoi {

enum IndexColumn : std::uint32_t {
  kColPresence = 1u << 0,
  kColActionGroup = 1u << 1,
  kColObjectCategory = 1u << 2,
  kColLabel7 = 1u << 3,
  kColSplit = 1u << 4,
  kColStatus = 1u << 5,
  kColAll = 0x3f,
};

struct IndexTable {
  std::vector<EntityId> entity_id;  // always loaded
  std::vector<std::uint64_t> presence;  // bit i = catalog component i
  std::vector<std::int32_t> action_group;     // code into action_group_names, -1 none
  std::vector<std::int32_t> object_category;  // code into object_category_names, -1 none
  std::vector<std::uint8_t> label7;
  std::vector<std::uint8_t> split;
  std::vector<std::uint8_t> status;
  std::vector<std::string> action_group_names;
  std::vector<std::string> object_category_names;
  std::vector<std::string> component_names;  // catalog order
  std::size_t size() const { return entity_id.size(); }
};

}  // namespace freehoi
