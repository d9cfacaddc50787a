// StoreReader: read-only access to a sample store (a directory of finished HDF5 shards).
//
// Opening validates every shard's format name and version, index and component schema
// versions, and throws h5::StoreError with the file and what is wrong for truncated, corrupt
// or foreign files. Field datasets are checked (dtype, shape, offsets) when first read, and
// every ragged offset is bounds-checked, so a corrupt file gives an error, never a crash.
//
// A directory is a store when it holds shards or the marker a writer leaves on creation; any
// other directory (for instance /etc) is refused as "not a freehoi store".
//
// Open it only while nothing writes to the store. Not thread-safe (it caches open datasets).
// The catalog must outlive the reader.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/catalog.hpp"
#include "engine/entity_record.hpp"
#include "engine/store/index_table.hpp"

namespace freehoi {

struct ComponentStats {
  std::string name;
  int schema_version = 0;
  std::size_t entities = 0;
  std::uint64_t stored_bytes = 0;  // on disk, after compression
  std::uint64_t raw_bytes = 0;     // uncompressed
  const ComponentSchema* schema = nullptr;
};

struct StoreInfo {
  std::size_t entities = 0, failed = 0, shards = 0;
  std::uint64_t file_bytes = 0;
  std::vector<ComponentStats> components;  // catalog order, only those present
};

class StoreReader {
 public:
  StoreReader(std::string dir, const ComponentCatalog& catalog);
  ~StoreReader();

  std::size_t entities() const;
  std::size_t shards() const;
  std::vector<std::string> shard_paths() const;  // the finished shards' files, in name order
  int next_shard_number() const;
  // O(1) after the first call (which loads every shard's ids).
  bool contains(EntityId id) const;
  // The position of the shard that holds `id` (0 .. shards() - 1, in name order); -1 when
  // the store has no such entity. O(1) after the first call, as contains().
  int shard_of(EntityId id) const;
  // Every entity's id, in store order.
  std::vector<EntityId> ids() const;
  // fn(id, source key) for every entity.
  void for_each_index_row(const std::function<void(EntityId, const std::string&)>& fn) const;

  // Reads an entity's components (all, or those named in `only`) into `out`, replacing its id.
  // Throws h5::StoreError naming the entity, component and problem.
  void read(EntityId id, EntityRecord& out, const std::vector<std::string>* only = nullptr);

  // Closes every component dataset read() opened, and with them their chunk caches (up to
  // 4 MiB of decompressed chunks each, per shard), and the shards' files, and with them their
  // metadata caches (about 1 MiB each once read from): the next read() opens what it needs
  // again.
  // A reader left open keeps the caches of every shard it has read from, so a long run that
  // reads a large store piecemeal (training's mini-batches) calls this between pieces to keep
  // its memory to a piece's, not the store's.
  void close_datasets();

  // Loads the parts of the index in `selection` from every shard. A catalog index column that
  // a shard lacks is a StoreError naming both.
  IndexTable load_index(IndexSelection selection = kIndexAll) const;
  StoreInfo info() const;
  // Reads and checks every row of every component; throws on the first problem.
  void verify();

  const ComponentCatalog& catalog() const { return *catalog_; }

 private:
  struct Shard;
  struct Location {
    std::uint32_t shard;
    std::uint32_t row;
  };
  std::string dir_;
  const ComponentCatalog* catalog_;
  const std::unordered_map<EntityId, Location>& where() const;
  std::vector<std::unique_ptr<Shard>> shards_;
  mutable std::unique_ptr<std::unordered_map<EntityId, Location>> where_;
  int next_shard_ = 0;
};

}  // namespace freehoi
