#include "engine/registry.hpp"

namespace freehoi {

EntityId Registry::create() {
  while (valid(next_id_)) ++next_id_;
  const EntityId id = next_id_++;
  create(id);
  return id;
}

void Registry::create(EntityId id) {
  if (id == kNullEntity) throw std::invalid_argument("kNullEntity is not a valid entity id");
  if (valid(id)) throw std::invalid_argument("entity " + std::to_string(id) + " already exists");
  Slot s;
  if (!free_slots_.empty()) {
    s = free_slots_.back();
    free_slots_.pop_back();
    ids_[s] = id;
  } else {
    s = static_cast<Slot>(ids_.size());
    ids_.push_back(id);
  }
  slot_of_.emplace(id, s);
}

void Registry::destroy(EntityId id) {
  const Slot s = checked_slot(id);
  for (auto& p : pools_)
    if (p) p->erase(s);
  ids_[s] = kNullEntity;
  free_slots_.push_back(s);
  slot_of_.erase(id);
}

void Registry::clear() {
  for (auto& p : pools_)
    if (p) p->clear();
  ids_.clear();
  free_slots_.clear();
  slot_of_.clear();
  next_id_ = 0;
}

std::vector<Slot> Registry::slots() const {
  std::vector<Slot> out;
  out.reserve(slot_of_.size());
  for (Slot s = 0; s < ids_.size(); ++s)
    if (ids_[s] != kNullEntity) out.push_back(s);
  return out;
}

PoolBase& Registry::prepare(const ComponentInfo& info) {
  if (info.type >= pools_.size()) pools_.resize(info.type + 1);
  if (!pools_[info.type]) pools_[info.type] = info.make_pool();
  return *pools_[info.type];
}

}  // namespace freehoi

#include "engine/entity_record.hpp"

namespace freehoi {

void Registry::adopt(EntityRecord& record) {
  create(record.id());
  const Slot s = slot(record.id());
  for (const auto& box : record.boxes())
    if (box) prepare(*box->info).emplace_moved(s, box->ptr);
  record.clear();
}

RegistryAccess::RegistryAccess(Registry& r, Slot s) : reg_(&r), slot_(s) {}
EntityId RegistryAccess::id() const { return reg_->id(slot_); }
void* RegistryAccess::find(ComponentTypeId type) const {
  PoolBase* p = reg_->pool(type);
  return p ? p->find_raw(slot_) : nullptr;
}
void* RegistryAccess::emplace(const ComponentInfo& info) {
  PoolBase& p = reg_->prepare(info);
  if (void* c = p.find_raw(slot_)) return c;
  return p.emplace_default(slot_);
}
void RegistryAccess::remove(ComponentTypeId type) {
  if (PoolBase* p = reg_->pool(type)) p->erase(slot_);
}

}  // namespace freehoi
