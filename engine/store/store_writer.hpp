// StoreWriter: appends entities to a sample store (a directory of HDF5 shards).
//
// Entities are buffered into a ShardBuffer; when it is full the shard is written crash-safely
// (see shard_file.hpp) and a new one begins. A run killed at any instant therefore leaves only
// complete shards plus perhaps a leftover NAME.tmp, which the next writer deletes. Every entity
// is in exactly one finished shard or in none, and a resumed run skips the source keys that
// finished shards hold.
//
// Writing a full shard (compression, HDF5 writes, fsync, rename) happens on a background
// thread while the next shard fills, with one shard in flight at most, so memory is bounded by
// two shard buffers. An error there is rethrown by the next add(), flush() or close().
//
// Only one writer may have a store open (an flock on STORE/.lock enforces it). Not
// thread-safe: one serial writer node calls it (shard compression inside is parallel).
#pragma once

#include <exception>
#include <memory>
#include <thread>
#include <string>
#include <unordered_set>

#include "engine/component_access.hpp"
#include "engine/component_info.hpp"
#include "engine/store/shard_buffer.hpp"
#include "engine/store/write_options.hpp"

namespace freehoi {

enum class OpenMode {
  kCreate,  // the directory must not exist or be empty
  kAppend,  // create if missing, else add new shards after the existing ones
};

class StoreWriter {
 public:
  StoreWriter(std::string dir, const ComponentCatalog& catalog, OpenMode mode,
              WriteOptions options = {});
  ~StoreWriter();  // flushes; errors there are logged, call close() to see them
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  // Source keys and ids already in finished shards (for --resume and duplicate checks).
  const std::unordered_set<std::string>& finished_keys() const { return keys_; }
  bool contains(EntityId id) const { return ids_.count(id) != 0; }

  // Buffers one entity; writes a shard when the buffer is full. Throws std::invalid_argument
  // when the id is already in the store.
  void add(const ComponentAccess& entity);
  // Starts writing the buffered entities as a shard (no-op when empty).
  void flush();
  // Waits until every started shard is on disk and renamed; rethrows a failure.
  void wait();
  void close();

  std::size_t entities_written() const { return written_; }
  std::size_t shards_written() const { return shards_written_; }
  const std::string& dir() const { return dir_; }

 private:
  void settle_commit();

  std::string dir_;
  const ComponentCatalog* catalog_;
  WriteOptions options_;
  ShardBuffer buffer_, in_flight_;
  std::thread committer_;
  std::exception_ptr commit_error_;
  std::unordered_set<std::string> keys_;
  std::unordered_set<EntityId> ids_;
  int next_shard_ = 0;
  int lock_fd_ = -1;
  std::size_t written_ = 0, shards_written_ = 0;
  bool closed_ = false;
};

}  // namespace freehoi
