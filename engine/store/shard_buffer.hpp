// ShardBuffer: the entities of one shard, packed column by column in memory until the shard is
// written. Adding an entity also derives its row of the index table from its components: the
// engine's columns (id, presence, status, source key) and the catalog's index columns.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/catalog.hpp"
#include "engine/columns.hpp"
#include "engine/component_access.hpp"
#include "engine/store/index_table.hpp"

namespace freehoi {

// Interned strings of one kName index column: codes in order of first appearance, -1 for "".
struct NameTable {
  std::vector<std::string> names;
  std::unordered_map<std::string, std::int32_t> codes;
  std::int32_t code(const std::string& name);
};

struct ShardBuffer {
  // `catalog` must outlive the buffer. `expected_bytes`: about how much the shard will hold
  // (WriteOptions::shard_bytes); used to size the columns once from the first entity instead
  // of growing them by doubling.
  explicit ShardBuffer(const ComponentCatalog& catalog, std::size_t expected_bytes = 0);

  // Packs every catalog component the entity has and its index row.
  void add(const ComponentAccess& entity);
  std::size_t entities() const { return entity_id.size(); }
  std::size_t bytes() const { return bytes_; }
  void clear();

  const ComponentCatalog* catalog;

  // Engine index columns, one row per entity.
  std::vector<std::uint64_t> entity_id;
  std::vector<std::uint64_t> presence;  // bit i = catalog component i present
  std::vector<std::uint8_t> status;     // EntityStatus
  FieldColumn source_key;               // String column

  // Product index columns, in catalog order.
  struct IndexColumnBuffer {
    std::vector<std::int32_t> codes;   // kName
    NameTable names;                   // kName
    std::vector<std::uint8_t> values;  // kEnum, kBits
  };
  std::vector<IndexColumnBuffer> index_columns;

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
