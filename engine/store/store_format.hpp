// Names and versions of the on-disk format (docs/store-format.md describes it for h5py users).
#pragma once

namespace freehoi::store_format {

inline constexpr const char* kFormatName = "freehoi-store-shard";
// 2: strings (attributes, name tables) fixed-length, not in HDF5's unchecksummed global heap;
// version 1 files read as before.
inline constexpr int kFormatVersion = 2;
inline constexpr const char* kShardPrefix = "shard-";
inline constexpr const char* kShardSuffix = ".h5";
inline constexpr const char* kTmpSuffix = ".tmp";
inline constexpr const char* kLockFile = ".lock";
// Written when a store is created, so that a store without shards yet is still recognised
// (and a directory that is neither, such as /etc, is not taken for an empty store).
inline constexpr const char* kMarkerFile = "freehoi-store.json";

}  // namespace freehoi::store_format
