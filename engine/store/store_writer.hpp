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
// two shard buffers. An error there is rethrown by the
// next add(), flush() or close() as an h5::StoreError naming the store, the shard and the
// cause (disk full, read-only, directory gone); the shards finished before it stay intact, and
// the writer accepts nothing more.
//
// Only one writer may have a store open (an flock on STORE/.lock enforces it). Not
// thread-safe: one serial writer node calls it (shard compression inside is parallel).
// The catalog must outlive the writer.
#pragma once

#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <unordered_set>

#include "engine/catalog.hpp"
#include "engine/component_access.hpp"
#include "engine/run_settings.hpp"
#include "engine/store/shard_buffer.hpp"
#include "engine/store/write_options.hpp"

namespace freehoi {

enum class OpenMode {
  kCreate,  // the directory must not exist or be empty
  kAppend,  // create if missing, else add new shards after the existing ones
};

class StoreWriter {
 public:
  // Throws h5::StoreError: the directory is not a store, is read-only, cannot be created, or
  // another process writes it.
  StoreWriter(std::string dir, const ComponentCatalog& catalog, OpenMode mode,
              WriteOptions options = {});
  // A graph's output store: appended to when the run resumes, else new; run.write's shards.
  StoreWriter(std::string dir, const ComponentCatalog& catalog, const RunSettings& run)
      : StoreWriter(std::move(dir), catalog, run.resume ? OpenMode::kAppend : OpenMode::kCreate,
                    run.write) {}
  ~StoreWriter();  // closes; an error not yet reported is printed as one line
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  // Source keys and ids already in finished shards (for --resume and duplicate checks).
  const std::unordered_set<std::string>& finished_keys() const { return keys_; }
  // O(1): ids in finished shards and those added since.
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
  void check_usable() const;

  std::string dir_;
  const ComponentCatalog* catalog_;
  WriteOptions options_;
  ShardBuffer buffer_, in_flight_;
  std::thread committer_;
  std::exception_ptr commit_error_;
  std::string failed_;  // set once a shard could not be written: why
  std::string in_flight_name_;
  std::unordered_set<std::string> keys_;
  std::unordered_set<EntityId> ids_;
  int next_shard_ = 0;
  int lock_fd_ = -1;
  std::size_t written_ = 0, shards_written_ = 0, shards_before_ = 0;
  bool closed_ = false;
};

}  // namespace freehoi
