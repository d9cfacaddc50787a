#include "engine/store/index_table.hpp"

namespace freehoi {

std::string IndexTable::Column::text(std::size_t row) const {
  if (!def) return "";
  switch (def->kind) {
    case IndexColumn::Kind::kName: {
      const std::int32_t c = codes[row];
      return c < 0 ? "" : names[static_cast<std::size_t>(c)];
    }
    case IndexColumn::Kind::kEnum:
      return names[values[row]];
    case IndexColumn::Kind::kBits:
      return std::to_string(values[row]);
  }
  return "";
}

const IndexTable::Column* IndexTable::column(const std::string& key_or_name) const {
  for (const auto& c : columns)
    if (c.def && (c.def->key == key_or_name || c.def->name == key_or_name)) return &c;
  return nullptr;
}

}  // namespace freehoi
