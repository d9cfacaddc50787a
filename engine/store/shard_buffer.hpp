// ShardBuffer: the entities of one shard, packed column by column in memory until the shard is
// written. Adding an entity also derives its row of the index table from its components.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/columns.hpp"
#include "engine/component_access.hpp"
#include "engine/component_info.hpp"

namespace freehoi {

// Interned strings of one index column (action group, object category): codes in order of
// first appearance, -1 for "".
struct NameTable {
  std::vector<std::string> names;
  std::unordered_map<std::string, std::int32_t> codes;
  std::int32_t code(const std::string& name);
};

enum class EntityStatus : std::uint8_t { kOk = 0, kFailed = 1 };

struct ShardBuffer {
  // `expected_bytes`: about how much the shard will hold (WriteOptions::shard_bytes); used to
  // size the columns once from the first entity instead of growing them by doubling.
  explicit ShardBuffer(const ComponentCatalog& catalog, std::size_t expected_bytes = 0);

  // Packs every catalog component the entity has. Throws std::invalid_argument when the entity
  // has more components than presence bits (64) can hold or its id is already in this shard.
  void add(const ComponentAccess& entity);
  std::size_t entities() const { return entity_id.size(); }
  std::size_t bytes() const { return bytes_; }
  void clear();

  const ComponentCatalog* catalog;

  // Index table, one row per entity.
  std::vector<std::uint64_t> entity_id;
  std::vector<std::uint64_t> presence;  // bit i = catalog component i present
  std::vector<std::int32_t> action_group;
  std::vector<std::int32_t> object_category;
  std::vector<std::uint8_t> label7;
  std::vector<std::uint8_t> split;
  std::vector<std::uint8_t> status;  // EntityStatus
  FieldColumn source_key;            // String column
  NameTable action_group_names, object_category_names;

  // Per catalog component: the ids of the entities that have it, and its field columns.
  struct ComponentColumns {
    std::vector<std::uint64_t> entity_id;
    std::vector<FieldColumn> fields;
  };
  std::vector<ComponentColumns> components;

 private:
  std::size_t bytes_ = 0;
  std::size_t expected_bytes_ = 0;
};

}  // namespace freehoi
