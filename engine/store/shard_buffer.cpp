#include "engine/store/shard_buffer.hpp"

#include <stdexcept>

#include "components/catalog.hpp"

namespace freehoi {

std::int32_t NameTable::code(const std::string& name) {
  if (name.empty()) return -1;
  auto [it, inserted] = codes.emplace(name, static_cast<std::int32_t>(names.size()));
  if (inserted) names.push_back(name);
  return it->second;
}

ShardBuffer::ShardBuffer(const ComponentCatalog& c, std::size_t expected_bytes)
    : catalog(&c), expected_bytes_(expected_bytes) {
  if (c.size() > 64) throw std::invalid_argument("more than 64 components in the catalog");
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
  action_group.clear();
  object_category.clear();
  label7.clear();
  split.clear();
  status.clear();
  reset(source_key);
  action_group_names = {};
  object_category_names = {};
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

  const auto* clip = e.find<ClipMeta>();
  const auto* source = e.find<SourceFile>();
  const auto* parts = e.find<PartContacts>();
  const auto* sp = e.find<Split>();
  action_group.push_back(action_group_names.code(clip ? clip->action_group : ""));
  std::string category = clip && !clip->object_noun.empty() ? clip->object_noun : "";
  if (category.empty() && source) category = source->category;
  object_category.push_back(object_category_names.code(category));
  label7.push_back(parts ? parts->label7 : 0);
  split.push_back(sp ? sp->split : 0);
  status.push_back(static_cast<std::uint8_t>(e.find<Failure>() ? EntityStatus::kFailed
                                                               : EntityStatus::kOk));
  const std::string key = source ? source->key : "";
  append_bytes(source_key.data, key.data(), key.size());
  source_key.offsets.push_back(source_key.offsets.back() + key.size());
  bytes_ += 40 + key.size();
}

}  // namespace freehoi
