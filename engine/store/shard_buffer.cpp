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

ShardBuffer::ShardBuffer(const ComponentCatalog& c) : catalog(&c) {
  if (c.size() > 64) throw std::invalid_argument("more than 64 components in the catalog");
  clear();
}

void ShardBuffer::clear() {
  entity_id.clear();
  presence.clear();
  action_group.clear();
  object_category.clear();
  label7.clear();
  split.clear();
  status.clear();
  source_key = FieldColumn{};
  action_group_names = {};
  object_category_names = {};
  components.assign(catalog->size(), {});
  for (std::size_t i = 0; i < catalog->size(); ++i)
    components[i].fields.resize(catalog->at(i).schema.fields.size());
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
