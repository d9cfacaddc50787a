// Writes many datasets of one HDF5 file in one go: creates them, compresses all their chunks in
// parallel (oneTBB, outside HDF5's lock), then hands the chunks to HDF5 one by one with
// H5Dwrite_chunk. Data pointers must stay valid until finish().
#pragma once

#include <hdf5.h>

#include <functional>
#include <string>
#include <vector>

#include "engine/field.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/write_options.hpp"

namespace freehoi {

class DatasetWriter {
 public:
  DatasetWriter(const WriteOptions& options) : options_(options) {}

  // A dataset of shape (rows, inner...) at loc/name with `bytes` = rows * prod(inner) *
  // dtype_size bytes at `data`. `unit`, when not empty, becomes the "units" attribute.
  void add(hid_t loc, const std::string& name, DType dtype, std::uint64_t rows,
           std::vector<std::uint64_t> inner, const void* data, const std::string& unit = "");

  // Creates, compresses and writes everything added; throws h5::StoreError. Before the first
  // byte of data is written, `reserve` (when given) is called with an upper bound of what the
  // data and its metadata will take in the file, so the caller can claim the disk space first.
  void finish(const std::function<void(std::uint64_t bytes)>& reserve = {});

 private:
  struct Pending {
    hid_t loc;
    std::string name;
    DType dtype;
    std::uint64_t rows;
    std::vector<std::uint64_t> inner;
    const std::byte* data;
    std::string unit;
  };
  WriteOptions options_;
  std::vector<Pending> pending_;
};

}  // namespace freehoi
