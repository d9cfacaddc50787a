#include "engine/store/store_writer.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/process_memory.hpp"
#include "engine/source_file.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/shard_file.hpp"
#include "engine/store/store_format.hpp"
#include "engine/store/store_reader.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

// Why a store cannot be opened for writing, from the errno of the call that refused.
[[noreturn]] void refuse(const std::string& dir, const std::string& action, int err) {
  std::string why;
  if (err == EROFS)
    why = "it is on a read-only file system";
  else if (err == EACCES || err == EPERM)
    why = "no permission to write it";
  else if (err == ENOSPC || err == EDQUOT)
    why = "no space left on its device";
  else
    why = std::strerror(err);
  throw h5::StoreError("store " + dir + " cannot be written (" + action + "): " + why +
                           (err == EROFS || err == EACCES || err == EPERM
                                ? "; it is read-only to this process (info, query and show "
                                  "still read it)"
                                : ""),
                       err);
}

}  // namespace

StoreWriter::StoreWriter(std::string dir, const ComponentCatalog& catalog, OpenMode mode,
                         WriteOptions options)
    : dir_(std::move(dir)),
      catalog_(&catalog),
      options_(options),
      buffer_(catalog, options.shard_bytes),
      in_flight_(catalog, options.shard_bytes) {
  std::error_code ec;
  const bool existed = fs::exists(dir_, ec);
  if (existed && !fs::is_directory(dir_, ec))
    throw h5::StoreError(dir_ + " exists and is not a store directory");
  if (mode == OpenMode::kCreate && existed && !fs::is_empty(dir_, ec))
    throw h5::StoreError(dir_ + " already exists and is not empty (use --resume to continue it)");
  if (!fs::create_directories(dir_, ec) && ec) refuse(dir_, "create the directory", ec.value());

  const std::string lock = (fs::path(dir_) / store_format::kLockFile).string();
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) refuse(dir_, "open " + std::string(store_format::kLockFile), errno);
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EWOULDBLOCK) throw h5::StoreError(dir_ + " is being written by another process");
    refuse(dir_, "lock it", err);
  }
  const fs::path marker = fs::path(dir_) / store_format::kMarkerFile;
  if (!fs::exists(marker, ec)) {
    std::ofstream m(marker);
    m << "{\"format\": \"" << store_format::kFormatName
      << "\", \"version\": " << store_format::kFormatVersion << "}\n";
    if (!m.flush()) {
      ::close(lock_fd_);
      lock_fd_ = -1;
      refuse(dir_, "write " + std::string(store_format::kMarkerFile), errno ? errno : EIO);
    }
  }
  // A .tmp shard is one that a killed run never finished: its entities were not committed.
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 4 && name.ends_with(store_format::kTmpSuffix)) fs::remove(entry.path(), ec);
  }
  StoreReader existing(dir_, catalog);
  next_shard_ = existing.next_shard_number();
  shards_before_ = existing.shards();
  existing.for_each_index_row([&](EntityId id, const std::string& key) {
    ids_.insert(id);
    if (!key.empty()) keys_.insert(key);
  });
}

StoreWriter::~StoreWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "freehoi: %s\n", e.what());
  }
}

void StoreWriter::check_usable() const {
  if (!failed_.empty()) throw h5::StoreError(failed_);
  if (closed_) throw std::logic_error("store " + dir_ + " is closed");
}

void StoreWriter::add(const ComponentAccess& entity) {
  check_usable();
  if (!ids_.insert(entity.id()).second)
    throw std::invalid_argument("entity " + std::to_string(entity.id()) + " is already in " + dir_);
  if (const auto* src = entity.find<SourceFile>(); src && !src->key.empty()) keys_.insert(src->key);
  buffer_.add(entity);
  if (buffer_.entities() >= options_.shard_entities || buffer_.bytes() >= options_.shard_bytes)
    flush();
}

void StoreWriter::wait() {
  if (committer_.joinable()) {
    committer_.join();
    settle_commit();
  }
}

// Counts the shard just committed, or records and rethrows why it could not be.
void StoreWriter::settle_commit() {
  if (commit_error_) {
    auto e = commit_error_;
    commit_error_ = nullptr;
    int os_error = 0;
    std::string cause;
    try {
      std::rethrow_exception(e);
    } catch (const h5::StoreError& ex) {
      cause = ex.what();
      os_error = ex.os_error();
    } catch (const std::exception& ex) {
      cause = ex.what();
    }
    const std::size_t intact = shards_before_ + shards_written_;
    failed_ = "store " + dir_ + ": cannot write " + in_flight_name_ + ": " + cause + " (the " +
              std::to_string(intact) + " shard" + (intact == 1 ? "" : "s") +
              " finished before are intact; run again with --resume once this is fixed)";
    throw h5::StoreError(failed_, os_error);
  }
  ++shards_written_;
  written_ += in_flight_.entities();
  release_free_memory();  // the shard's compression and HDF5 buffers (engine/process_memory.hpp)
}

void StoreWriter::flush() {
  check_usable();
  if (buffer_.entities() == 0) return;
  wait();  // at most one shard in flight
  char name[64];
  std::snprintf(name, sizeof name, "%s%06d%s", store_format::kShardPrefix, next_shard_,
                store_format::kShardSuffix);
  std::swap(buffer_, in_flight_);
  buffer_.clear();
  in_flight_name_ = name;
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
  auto release = [this] {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
  };
  if (!failed_.empty()) {  // already reported; the lock is all that is left
    release();
    return;
  }
  try {
    closed_ = false;
    flush();
    wait();
    closed_ = true;
  } catch (...) {
    closed_ = true;
    if (committer_.joinable()) committer_.join();
    release();
    throw;
  }
  release();
}

}  // namespace freehoi
