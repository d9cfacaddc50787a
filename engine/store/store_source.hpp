// StoreSource: the entities of a store as the source of a streaming run, in store order, each
// with all its components (or those named in `only`). For graphs that add components to a
// store's samples and write them to a new store. Keeps a reference to the reader, which must
// outlive it.
//
// Memory: a reader keeps the chunk caches of every shard it has read from; a pass in store
// order never comes back to a shard, so the source lets go of them (close_datasets) every
// kReadsBetweenCloses entities, and a pass over a store of any size holds a few shards' caches.
#pragma once

#include <string>
#include <vector>

#include "engine/scheduler.hpp"
#include "engine/store/store_reader.hpp"

namespace freehoi {

class StoreSource final : public EntitySource {
 public:
  explicit StoreSource(StoreReader& reader, std::vector<std::string> only = {})
      : reader_(reader), ids_(reader.ids()), only_(std::move(only)) {}
  static constexpr std::size_t kReadsBetweenCloses = 256;

  bool next(EntityRecord& out) override {
    if (next_ == ids_.size()) return false;
    if (next_ % kReadsBetweenCloses == 0 && next_ > 0) reader_.close_datasets();
    reader_.read(ids_[next_++], out, only_.empty() ? nullptr : &only_);
    return true;
  }
  std::int64_t size_hint() const override { return static_cast<std::int64_t>(ids_.size()); }

 private:
  StoreReader& reader_;
  std::vector<EntityId> ids_;
  std::vector<std::string> only_;
  std::size_t next_ = 0;
};

}  // namespace freehoi
