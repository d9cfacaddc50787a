// Writing one ShardBuffer as one self-contained HDF5 file, crash-safely: the file is written as
// PATH.tmp, closed, fsynced, renamed to PATH and the directory fsynced, so PATH either does not
// exist or is complete.
#pragma once

#include <string>

#include "engine/store/shard_buffer.hpp"
#include "engine/store/write_options.hpp"

namespace freehoi {

void write_shard_file(const ShardBuffer& shard, const std::string& path, int shard_number,
                      const WriteOptions& options);

}  // namespace freehoi
