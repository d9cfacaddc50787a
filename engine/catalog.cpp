#include "engine/catalog.hpp"

#include <set>

namespace freehoi {

ComponentCatalog::ComponentCatalog(std::vector<CatalogEntry> components,
                                   std::vector<IndexColumn> columns)
    : entries_(std::move(components)), columns_(std::move(columns)) {
  if (entries_.size() > 64) throw std::invalid_argument("more than 64 components in the catalog");
  std::set<std::string> names;
  for (const auto& e : entries_) {
    if (!e.info->persistent)
      throw std::invalid_argument("catalog component " + e.info->name + " is not persistable");
    if (!names.insert(e.info->name).second)
      throw std::invalid_argument("catalog lists " + e.info->name + " twice");
  }
  std::set<std::string> words = {"entity_id", "presence", "status", "source_key", "has"};
  for (const auto& c : columns_) {
    const bool ok =
        c.kind == IndexColumn::Kind::kName ? c.name_of != nullptr : c.code_of != nullptr;
    if (!ok) throw std::invalid_argument("index column " + c.name + " has no fill function");
    if (c.kind == IndexColumn::Kind::kBits && (c.bits < 1 || c.bits > 8))
      throw std::invalid_argument("index column " + c.name + ": bits must be 1-8");
    if (!words.insert(c.name).second || (c.key != c.name && !words.insert(c.key).second))
      throw std::invalid_argument("index column " + c.name + " (key " + c.key +
                                  ") clashes with another column or a reserved word");
  }
}

int ComponentCatalog::find(std::string_view name) const {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].info->name == name) return static_cast<int>(i);
  return -1;
}

int ComponentCatalog::find(ComponentTypeId type) const {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].info->type == type) return static_cast<int>(i);
  return -1;
}

int ComponentCatalog::find_column(std::string_view key_or_name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i].key == key_or_name || columns_[i].name == key_or_name)
      return static_cast<int>(i);
  return -1;
}

}  // namespace freehoi
