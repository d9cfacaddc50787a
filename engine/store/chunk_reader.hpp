// Reading a whole one-dimensional dataset with its chunks decoded in parallel.
//
// HDF5 runs filters under its global lock, one chunk at a time. For datasets freehoi wrote
// (shuffle, deflate, Fletcher-32), this reads the raw chunks with H5Dread_chunk (cheap, under
// the lock) and verifies, inflates and unshuffles them on all cores (oneTBB). Any other layout
// or filter pipeline falls back to H5Dread. A checksum or inflate error is a StoreError.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>

#include "engine/field.hpp"

namespace freehoi {

// Reads all `rows` elements of the 1-D dataset into dst (rows * dtype_size bytes).
void read_dataset_parallel(hid_t dset, DType dtype, std::uint64_t rows, void* dst,
                           const std::string& what);

}  // namespace freehoi
