// Writing one ShardBuffer as one self-contained HDF5 file, crash-safely.
//
// The file is written as PATH.tmp, fsynced, renamed to PATH and the directory fsynced: PATH
// either does not exist or is complete. Before HDF5 writes any data the disk space for it is
// claimed (fallocate, an upper bound from the data's size), so a full disk is found before
// HDF5 has half-written the file; the reserve past the file's end is given back when it is
// closed. Any failure removes PATH.tmp and says the file system's reason (no space, read-only,
// directory gone) with its errno when there is one. Files use the
// HDF5 1.8 format (library-version bounds 1.8 .. 1.8: version-2 object headers, whose metadata
// is checksummed, and version-1 B-tree chunk indexes), so HDF5 1.8 tools and the pure readers
// (pyfive, jsfive) read them.
#pragma once

#include <string>

#include "engine/store/shard_buffer.hpp"
#include "engine/store/write_options.hpp"

namespace freehoi {

// fsync of a file or (directory = true) a directory; throws h5::StoreError with the errno.
void fsync_path(const std::string& path, bool directory);

// Claims `bytes` of disk for the file at `path` beyond its end (fallocate with
// FALLOC_FL_KEEP_SIZE: the file's size stays), so that a full disk is found before anything is
// written; a file system without fallocate is not checked. Throws h5::StoreError (ENOSPC...).
void reserve_disk_space(const std::string& path, std::uint64_t bytes);
// Gives back what reserve_disk_space claimed past the file's end (the file keeps its size).
void release_disk_reserve(const std::string& path);

// Throws h5::StoreError; a failed write leaves no PATH and no PATH.tmp.
void write_shard_file(const ShardBuffer& shard, const std::string& path, int shard_number,
                      const WriteOptions& options);

}  // namespace freehoi
