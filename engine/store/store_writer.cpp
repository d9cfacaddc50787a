#include "engine/store/store_writer.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <tbb/global_control.h>

#include "components/source_file.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/shard_file.hpp"
#include "engine/store/store_format.hpp"
#include "engine/store/store_reader.hpp"

namespace freehoi {

namespace fs = std::filesystem;

StoreWriter::StoreWriter(std::string dir, const ComponentCatalog& catalog, OpenMode mode,
                         WriteOptions options)
    : dir_(std::move(dir)),
      catalog_(&catalog),
      options_(options),
      buffer_(catalog, options.shard_bytes),
      in_flight_(catalog, options.shard_bytes) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw h5::StoreError(dir_ + " exists and is not a store directory");
  if (mode == OpenMode::kCreate && fs::exists(dir_, ec) && !fs::is_empty(dir_, ec))
    throw h5::StoreError(dir_ + " already exists and is not empty (use --append or --resume)");
  fs::create_directories(dir_, ec);
  if (ec) throw h5::StoreError("cannot create " + dir_ + ": " + ec.message());

  const std::string lock = (fs::path(dir_) / store_format::kLockFile).string();
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    throw h5::StoreError(dir_ + " is being written by another process");
  }
  // A .tmp shard is one that a killed run never finished: its entities were not committed.
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 4 && name.ends_with(store_format::kTmpSuffix)) fs::remove(entry.path(), ec);
  }
  StoreReader existing(dir_, catalog);
  next_shard_ = existing.next_shard_number();
  existing.for_each_index_row([&](EntityId id, const std::string& key) {
    ids_.insert(id);
    if (!key.empty()) keys_.insert(key);
  });
}

StoreWriter::~StoreWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "freehoi: closing store %s failed: %s\n", dir_.c_str(), e.what());
  }
}

void StoreWriter::add(const ComponentAccess& entity) {
  if (closed_) throw std::logic_error("store " + dir_ + " is closed");
  if (!ids_.insert(entity.id()).second)
    throw std::invalid_argument("entity " + std::to_string(entity.id()) + " is already in " +
                                dir_);
  if (const auto* src = entity.find<SourceFile>(); src && !src->key.empty())
    keys_.insert(src->key);
  buffer_.add(entity);
  if (buffer_.entities() >= options_.shard_entities || buffer_.bytes() >= options_.shard_bytes)
    flush();
}

void StoreWriter::wait() {
  if (!committer_.joinable()) return;
  committer_.join();
  settle_commit();
}

// Counts the shard just committed, or rethrows why it could not be.
void StoreWriter::settle_commit() {
  if (commit_error_) {
    auto e = commit_error_;
    commit_error_ = nullptr;
    std::rethrow_exception(e);
  }
  ++shards_written_;
  written_ += in_flight_.entities();
}

void StoreWriter::flush() {
  if (buffer_.entities() == 0) return;
  wait();  // at most one shard in flight
  char name[64];
  std::snprintf(name, sizeof name, "%s%06d%s", store_format::kShardPrefix, next_shard_,
                store_format::kShardSuffix);
  std::swap(buffer_, in_flight_);
  buffer_.clear();
  const std::string path = (fs::path(dir_) / name).string();
  const int number = next_shard_++;
  auto commit = [this, path, number] {
    try {
      write_shard_file(in_flight_, path, number, options_);
    } catch (...) {
      commit_error_ = std::current_exception();
    }
  };
  // With one thread allowed (--threads 1) the shard is written in place: a background thread
  // would be a second core.
  if (tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) > 1) {
    committer_ = std::thread(commit);
  } else {
    commit();
    settle_commit();
  }
}

void StoreWriter::close() {
  if (closed_) return;
  closed_ = true;
  try {
    flush();
    wait();
  } catch (...) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw;
  }
  ::close(lock_fd_);
  lock_fd_ = -1;
}

}  // namespace freehoi
