// Index columns a product declares beside its component catalog: one small value per entity,
// derived from its components when the entity is written, stored in the shard's /index group
// and searched by `freehoi query` without reading any component.
//
// The engine itself keeps entity_id, presence (a bit per catalog component), status (ok or
// failed: whether the entity has a Failure) and source_key (SourceFile::key); everything else
// (action group, object category, label, split, ...) is a product column:
//
//   kName  a string per entity (e.g. an object category), stored as int32 codes into the
//          shard's `<name>_names` table (-1 for ""); queried as KEY=VALUE / KEY!=VALUE.
//   kEnum  a uint8 code with fixed names (the `<name>_names` attribute), e.g. a split;
//          queried by name: KEY=train.
//   kBits  a uint8 bit field of `bits` bits, e.g. a 7-bit contact label; queried as KEY:BIT
//          (bit set), KEY=N or KEY=0b0000011 (whole value).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/component_access.hpp"

namespace freehoi {

struct IndexColumn {
  enum class Kind : std::uint8_t { kName, kEnum, kBits };

  std::string name;  // dataset /index/<name>
  std::string key;   // what a query calls it (may differ from name, e.g. "group")
  Kind kind = Kind::kName;
  std::vector<std::string> values;  // kEnum: the name of each code 0..n-1
  int bits = 8;                     // kBits: bits in use (1-8)
  std::string doc;                  // one line for --help and docs
  // How one entity fills the column: kName uses name_of, kEnum and kBits use code_of.
  std::string (*name_of)(const ComponentAccess& entity) = nullptr;
  std::uint8_t (*code_of)(const ComponentAccess& entity) = nullptr;
};

}  // namespace freehoi
