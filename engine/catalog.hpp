// ComponentCatalog: what a product stores. The persistable component types, in the order that
// fixes their presence bits (append new ones at the end, never reorder), and the index columns
// derived from them (engine/index_column.hpp). The engine's own components (SourceFile,
// Failure, Provenance) must be listed too, wherever the product puts them.
//
// A catalog is usually a function-local static of the product (components/catalog.hpp); store
// readers and writers keep a pointer to it, so it must outlive them.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "engine/component_info.hpp"
#include "engine/index_column.hpp"

namespace freehoi {

// One catalog component: its descriptor and its JSON form (`freehoi show`, tests).
struct CatalogEntry {
  const ComponentInfo* info = nullptr;
  void (*to_json)(const void* component, nlohmann::json& out) = nullptr;
};

class ComponentCatalog {
 public:
  // Throws std::invalid_argument for more than 64 components, a transient (non-persistable)
  // type, a duplicate name, or index columns with clashing names or keys.
  ComponentCatalog(std::vector<CatalogEntry> components, std::vector<IndexColumn> columns = {});

  std::size_t size() const { return entries_.size(); }
  const ComponentInfo& at(std::size_t i) const { return *entries_[i].info; }
  const CatalogEntry& entry(std::size_t i) const { return entries_[i]; }
  // Position (presence bit), or -1.
  int find(std::string_view name) const;
  int find(ComponentTypeId type) const;
  template <class C>
  int index_of() const {
    return find(component_type_id<C>());
  }

  const std::vector<IndexColumn>& index_columns() const { return columns_; }
  // Position of the index column with this query key or dataset name, or -1.
  int find_column(std::string_view key_or_name) const;

 private:
  std::vector<CatalogEntry> entries_;
  std::vector<IndexColumn> columns_;
};

}  // namespace freehoi
