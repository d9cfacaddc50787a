// StoreSource: the entities of a store as the source of a streaming run, in store order, each
// with all its components (or those named in `only`). For graphs that add components to a
// store's samples and write them to a new store. Keeps a reference to the reader, which must
// outlive it.
//
// Memory: a reader keeps the chunk caches of every shard it has read from (up to 4 MiB a
// dataset); a pass in store order never comes back to a shard, so the source lets go of them
// (close_datasets) each time it moves on to the next shard, and of the allocator's free pages
// (release_free_memory), and a pass over a store of any size holds one shard's caches.
#pragma once

#include <string>
#include <vector>

#include "engine/process_memory.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_reader.hpp"

namespace freehoi {

class StoreSource final : public EntitySource {
 public:
  explicit StoreSource(StoreReader& reader, std::vector<std::string> only = {})
      : reader_(reader), ids_(reader.ids()), only_(std::move(only)) {}
  bool next(EntityRecord& out) override {
    if (next_ == ids_.size()) return false;
    const EntityId id = ids_[next_++];
    const int shard = reader_.shard_of(id);
    if (shard != shard_) {
      if (shard_ >= 0) {
        reader_.close_datasets();
        release_free_memory();
      }
      shard_ = shard;
    }
    reader_.read(id, out, only_.empty() ? nullptr : &only_);
    return true;
  }
  std::int64_t size_hint() const override { return static_cast<std::int64_t>(ids_.size()); }

 private:
  StoreReader& reader_;
  std::vector<EntityId> ids_;
  std::vector<std::string> only_;
  std::size_t next_ = 0;
  int shard_ = -1;  // the shard of the last entity read
};

}  // namespace freehoi
