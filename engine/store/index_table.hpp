// IndexTable: the store's index (one row per entity) gathered from all shards, with string
// codes made global and presence bits mapped to the catalog's order. Queries run on it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/entity.hpp"
#include "engine/index_column.hpp"

namespace freehoi {

// Which parts of the index to load: a bit mask. entity_id is always loaded.
using IndexSelection = std::uint64_t;
inline constexpr IndexSelection kIndexPresence = 1u << 0;
inline constexpr IndexSelection kIndexStatus = 1u << 1;
// The review verdicts (engine/store/review_shards.hpp), kept apart from the shards.
inline constexpr IndexSelection kIndexReview = IndexSelection{1} << 63;
// Product column i of the catalog.
constexpr IndexSelection index_column_bit(std::size_t i) { return IndexSelection{1} << (2 + i); }
inline constexpr IndexSelection kIndexAll = ~IndexSelection{0};

enum class EntityStatus : std::uint8_t { kOk = 0, kFailed = 1 };

struct IndexTable {
  // One product column over all rows (empty when not loaded).
  struct Column {
    const IndexColumn* def = nullptr;
    bool loaded = false;
    std::vector<std::int32_t> codes;   // kName: into names, -1 for none
    std::vector<std::string> names;    // kName: global name table; kEnum: the value names
    std::vector<std::uint8_t> values;  // kEnum, kBits
    // The row's value as text ("" for none; kBits as a decimal number).
    std::string text(std::size_t row) const;
  };

  std::vector<EntityId> entity_id;           // always loaded
  std::vector<std::uint64_t> presence;       // bit i = catalog component i
  std::vector<std::uint8_t> status;          // EntityStatus
  std::vector<std::uint8_t> review;          // ReviewVerdict (0 none), with kIndexReview
  std::vector<std::string> component_names;  // catalog order
  std::vector<Column> columns;               // catalog's index columns, in order
  std::size_t size() const { return entity_id.size(); }
  // The column with this query key or dataset name, or nullptr.
  const Column* column(const std::string& key_or_name) const;
};

}  // namespace freehoi
