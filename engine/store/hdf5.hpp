// A thin RAII layer over the HDF5 C API (H5Cpp is not covered by HDF5's thread-safety lock,
// and HighFive is not packaged here). Every call that can fail is checked; failures become
// StoreError with the file, the object and HDF5's own innermost message.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/field.hpp"

namespace freehoi::h5 {

// What goes wrong with a store. `os_error` is the errno of a failed system call (ENOSPC, EROFS,
// EACCES, ENOENT, ...) or 0 when the problem is the store's content.
class StoreError : public std::runtime_error {
 public:
  explicit StoreError(const std::string& what, int os_error = 0)
      : std::runtime_error(what), os_error_(os_error) {}
  int os_error() const { return os_error_; }

 private:
  int os_error_;
};

// Turns off HDF5's automatic error printing on the calling thread (HDF5 keeps the setting per
// thread; freehoi reports errors itself). Call it on every thread before using HDF5; cheap.
void quiet();

// The innermost message on HDF5's error stack, or "".
std::string last_error();

// Throws StoreError(what + HDF5's message) when status < 0.
hid_t check(hid_t id, const std::string& what);
void check_status(herr_t status, const std::string& what);

// One HDF5 identifier, closed with the right H5*close on destruction.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();
  // Gives up ownership (after the identifier was closed by hand).
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

hid_t native_type(DType d);

// Attributes.
void write_attr_string(hid_t obj, const char* name, const std::string& value);
void write_attr_i64(hid_t obj, const char* name, std::int64_t value);
void write_attr_strings(hid_t obj, const char* name, const std::vector<std::string>& values);
bool has_attr(hid_t obj, const char* name);
std::string read_attr_string(hid_t obj, const char* name);
std::int64_t read_attr_i64(hid_t obj, const char* name);
std::vector<std::string> read_attr_strings(hid_t obj, const char* name);

bool exists(hid_t loc, const std::string& path);

// Dataset description: leading dimension `rows`, then `inner` (row shape).
struct DatasetShape {
  std::uint64_t rows = 0;
  std::vector<std::uint64_t> inner;
  std::uint64_t row_elements() const {
    std::uint64_t n = 1;
    for (auto d : inner) n *= d;
    return n;
  }
};

DatasetShape dataset_shape(hid_t dset);
DType dataset_dtype(hid_t dset, const std::string& what);

// Reads rows [begin, end) of a dataset into out (resized); the dataset's element type must be
// `dtype`.
void read_rows(hid_t dset, DType dtype, std::uint64_t begin, std::uint64_t end,
               std::vector<std::byte>& out);

// A dataset opened once for many small row reads: its file dataspace and shape are kept, so
// each read only changes the selection (H5Dget_space per read is a large part of a small read).
class RowReader {
 public:
  RowReader() = default;
  explicit RowReader(hid_t dset);
  // Reads rows [begin, end) into out (resized); throws StoreError when out of range.
  void read(DType dtype, std::uint64_t begin, std::uint64_t end, std::vector<std::byte>& out);
  std::uint64_t rows() const { return dims_.empty() ? 0 : dims_[0]; }

 private:
  hid_t dset_ = H5I_INVALID_HID;
  Handle space_;
  std::vector<hsize_t> dims_;
  std::uint64_t row_elements_ = 1;
};

// A dataset of variable-length strings (small name tables only).
void write_string_table(hid_t loc, const char* name, const std::vector<std::string>& values);
std::vector<std::string> read_string_table(hid_t loc, const char* name);

}  // namespace freehoi::h5
