#include "engine/store/shard_buffer.hpp"

#include <stdexcept>

#include "engine/failure.hpp"
#include "engine/source_file.hpp"

namespace freehoi {

std::int32_t NameTable::code(const std::string& name) {
  if (name.empty()) return -1;
  auto [it, inserted] = codes.emplace(name, static_cast<std::int32_t>(names.size()));
  if (inserted) names.push_back(name);
  return it->second;
}

ShardBuffer::ShardBuffer(const ComponentCatalog& c, std::size_t expected_bytes)
    : catalog(&c), expected_bytes_(expected_bytes) {
  clear();
}

// Keeps every vector's capacity: the next shard fills the same memory instead of growing
// (and page-faulting) fresh buffers, so a long run's memory stays flat.
void ShardBuffer::clear() {
  auto reset = [](FieldColumn& c) {
    c.data.clear();
    c.offsets.assign(1, 0);
    c.item_offsets.assign(1, 0);
  };
  entity_id.clear();
  presence.clear();
  status.clear();
  reset(source_key);
  index_columns.resize(catalog->index_columns().size());
  for (auto& col : index_columns) {
    col.codes.clear();
    col.names = {};
    col.values.clear();
  }
  if (components.size() != catalog->size()) {
    components.assign(catalog->size(), {});
    for (std::size_t i = 0; i < catalog->size(); ++i)
      components[i].fields.resize(catalog->at(i).schema.fields.size());
  }
  for (auto& cc : components) {
    cc.entity_id.clear();
    for (auto& f : cc.fields) reset(f);
  }
  bytes_ = 0;
}

void ShardBuffer::add(const ComponentAccess& e) {
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < catalog->size(); ++i) {
    const ComponentInfo& info = catalog->at(i);
    const void* c = e.find(info.type);
    if (!c) continue;
    bits |= std::uint64_t{1} << i;
    ComponentColumns& cc = components[i];
    std::size_t before = 0;
    for (auto& f : cc.fields) before += f.bytes();
    cc.entity_id.push_back(e.id());
    info.pack(c, cc.fields);
    std::size_t after = 0;
    for (auto& f : cc.fields) after += f.bytes();
    bytes_ += after - before + 8;
  }
  // After the first entity of a fresh buffer, reserve every column in proportion to what that
  // entity put there: growing 64 MiB vectors by doubling costs more than the copying itself.
  if (entity_id.empty() && expected_bytes_ > 0 && bytes_ > 0) {
    const double rows = static_cast<double>(expected_bytes_) / static_cast<double>(bytes_);
    for (auto& cc : components)
      for (auto& f : cc.fields)
        if (f.data.capacity() < f.data.size() * rows)
          f.data.reserve(static_cast<std::size_t>(f.data.size() * rows * 1.05) + 64);
  }
  entity_id.push_back(e.id());
  presence.push_back(bits);
  status.push_back(
      static_cast<std::uint8_t>(e.find<Failure>() ? EntityStatus::kFailed : EntityStatus::kOk));
  const auto& defs = catalog->index_columns();
  for (std::size_t i = 0; i < defs.size(); ++i) {
    IndexColumnBuffer& col = index_columns[i];
    if (defs[i].kind == IndexColumn::Kind::kName)
      col.codes.push_back(col.names.code(defs[i].name_of(e)));
    else
      col.values.push_back(defs[i].code_of(e));
  }
  const auto* source = e.find<SourceFile>();
  const std::string key = source ? source->key : "";
  append_bytes(source_key.data, key.data(), key.size());
  source_key.offsets.push_back(source_key.offsets.back() + key.size());
  bytes_ += 24 + 4 * defs.size() + key.size();
}

}  // namespace freehoi
