// Writing one ShardBuffer as one self-contained HDF5 file, crash-safely.
//
// The file is built in memory (HDF5's core driver, no backing store), then written by freehoi
// itself to PATH.tmp, fsynced, renamed to PATH and the directory fsynced: PATH either does not
// exist or is complete, and every failure of the disk (full, read-only, vanished directory) is
// a plain system-call error with its errno, never an HDF5 file left half-open. Files use the
// HDF5 1.8 format (library-version bounds 1.8 .. 1.8: version-2 object headers, whose metadata
// is checksummed, and version-1 B-tree chunk indexes), so HDF5 1.8 tools and the pure readers
// (pyfive, jsfive) read them.
#pragma once

#include <string>

#include "engine/store/shard_buffer.hpp"
#include "engine/store/write_options.hpp"

namespace freehoi {

// Throws h5::StoreError; a failed write leaves no PATH and no PATH.tmp.
void write_shard_file(const ShardBuffer& shard, const std::string& path, int shard_number,
                      const WriteOptions& options);

}  // namespace freehoi
