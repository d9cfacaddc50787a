#include "engine/store/hdf5.hpp"

#include <algorithm>

namespace freehoi::h5 {

namespace {
// HDF5's exit handler closes what is still open; after a write failed (a full disk) HDF5 can
// keep a file it could not close, and closing it at exit crashed (seen with 1.10.8). freehoi
// closes every handle it opens itself, so the handler is not needed. Runs before main().
const bool kNoExitHandler = [] {
  H5dont_atexit();
  return true;
}();
}  // namespace

void quiet() {
  // The thread-safe HDF5 keeps one error stack, and one automatic-printing setting, per thread.
  thread_local bool done = false;
  if (done) return;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  done = true;
}

namespace {
herr_t innermost(unsigned n, const H5E_error2_t* err, void* out) {
  if (n == 0 && err->desc) *static_cast<std::string*>(out) = err->desc;
  return 0;
}
}  // namespace

std::string last_error() {
  std::string msg;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &msg);
  return msg;
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) {
    const std::string detail = last_error();
    throw StoreError(what + (detail.empty() ? "" : " (HDF5: " + detail + ")"));
  }
  return id;
}

void check_status(herr_t status, const std::string& what) {
  if (status < 0) check(static_cast<hid_t>(-1), what);
}

void Handle::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
  }
  id_ = H5I_INVALID_HID;
}

hid_t native_type(DType d) {
  switch (d) {
    case DType::kU8:
      return H5T_NATIVE_UINT8;
    case DType::kI32:
      return H5T_NATIVE_INT32;
    case DType::kU32:
      return H5T_NATIVE_UINT32;
    case DType::kI64:
      return H5T_NATIVE_INT64;
    case DType::kU64:
      return H5T_NATIVE_UINT64;
    case DType::kF32:
      return H5T_NATIVE_FLOAT;
    case DType::kF64:
      return H5T_NATIVE_DOUBLE;
  }
  return H5T_NATIVE_UINT8;
}

namespace {
Handle vlen_string_type() {
  Handle t(check(H5Tcopy(H5T_C_S1), "string type"));
  check_status(H5Tset_size(t, H5T_VARIABLE), "string type");
  check_status(H5Tset_cset(t, H5T_CSET_UTF8), "string type");
  return t;
}

// Strings are written fixed-length (UTF-8, NUL-padded to the longest): variable-length ones
// live in HDF5's global heap, which has no checksum, and HDF5 1.10 copies a heap object by the
// length the heap claims, so one flipped byte there crashed a reader (found by
// CorruptStore.FlippedBytesAreErrorsOrChangeNothing). Fixed-length data sits in the
// attribute's object header (checksummed) or the dataset's chunks (Fletcher-32). Files of
// store format 1 hold variable-length strings: readers take both.
Handle fixed_string_type(const std::vector<std::string>& values) {
  std::size_t len = 1;
  for (const auto& v : values) len = std::max(len, v.size());
  Handle t(check(H5Tcopy(H5T_C_S1), "string type"));
  check_status(H5Tset_size(t, len), "string type");
  check_status(H5Tset_strpad(t, H5T_STR_NULLPAD), "string type");
  check_status(H5Tset_cset(t, H5T_CSET_UTF8), "string type");
  return t;
}

std::vector<char> packed(const std::vector<std::string>& values, std::size_t len) {
  std::vector<char> buf(std::max<std::size_t>(1, values.size() * len), 0);
  for (std::size_t i = 0; i < values.size(); ++i)
    std::copy(values[i].begin(), values[i].end(), buf.begin() + static_cast<long>(i * len));
  return buf;
}

std::vector<std::string> unpacked(const std::vector<char>& buf, std::size_t n, std::size_t len) {
  std::vector<std::string> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = std::string(buf.data() + i * len, strnlen(buf.data() + i * len, len));
  return out;
}
}  // namespace

void write_attr_string(hid_t obj, const char* name, const std::string& value) {
  Handle type = fixed_string_type({value});
  Handle space(check(H5Screate(H5S_SCALAR), "attribute space"));
  Handle attr(check(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT),
                    std::string("create attribute ") + name));
  const auto buf = packed({value}, H5Tget_size(type));
  check_status(H5Awrite(attr, type, buf.data()), std::string("write attribute ") + name);
}

void write_attr_i64(hid_t obj, const char* name, std::int64_t value) {
  Handle space(check(H5Screate(H5S_SCALAR), "attribute space"));
  Handle attr(check(H5Acreate2(obj, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                    std::string("create attribute ") + name));
  check_status(H5Awrite(attr, H5T_NATIVE_INT64, &value), std::string("write attribute ") + name);
}

void write_attr_strings(hid_t obj, const char* name, const std::vector<std::string>& values) {
  Handle type = fixed_string_type(values);
  const hsize_t n = values.size();
  Handle space(check(H5Screate_simple(1, &n, nullptr), "attribute space"));
  Handle attr(check(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT),
                    std::string("create attribute ") + name));
  const auto buf = packed(values, H5Tget_size(type));
  check_status(H5Awrite(attr, type, buf.data()), std::string("write attribute ") + name);
}

bool has_attr(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

namespace {
// Reads a string attribute of either variable or fixed length.
std::vector<std::string> read_strings_attr(hid_t obj, const char* name) {
  const std::string what = std::string("attribute '") + name + "'";
  Handle attr(check(H5Aopen(obj, name, H5P_DEFAULT), "open " + what));
  Handle ftype(check(H5Aget_type(attr), what));
  if (H5Tget_class(ftype) != H5T_STRING) throw StoreError(what + " is not a string");
  Handle space(check(H5Aget_space(attr), what));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0 || n > (1 << 24)) throw StoreError(what + " has a bad size");
  std::vector<std::string> out(static_cast<std::size_t>(n));
  if (H5Tis_variable_str(ftype) > 0) {
    Handle mtype = vlen_string_type();
    std::vector<char*> ptrs(out.size(), nullptr);
    check_status(H5Aread(attr, mtype, ptrs.data()), "read " + what);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = ptrs[i] ? ptrs[i] : "";
    H5Dvlen_reclaim(mtype, space, H5P_DEFAULT, ptrs.data());
  } else {
    const std::size_t len = H5Tget_size(ftype);
    std::vector<char> buf(len * out.size() + 1, 0);
    Handle mtype(check(H5Tcopy(H5T_C_S1), what));
    H5Tset_size(mtype, len);
    H5Tset_cset(mtype, H5Tget_cset(ftype));  // HDF5 converts neither way between ASCII and UTF-8
    H5Tset_strpad(mtype, H5Tget_strpad(ftype));
    check_status(H5Aread(attr, mtype, buf.data()), "read " + what);
    out = unpacked(buf, out.size(), len);
  }
  return out;
}
}  // namespace

std::string read_attr_string(hid_t obj, const char* name) {
  auto v = read_strings_attr(obj, name);
  if (v.size() != 1) throw StoreError(std::string("attribute '") + name + "' is not a scalar");
  return v[0];
}

std::int64_t read_attr_i64(hid_t obj, const char* name) {
  const std::string what = std::string("attribute '") + name + "'";
  Handle attr(check(H5Aopen(obj, name, H5P_DEFAULT), "open " + what));
  Handle ftype(check(H5Aget_type(attr), what));
  if (H5Tget_class(ftype) != H5T_INTEGER) throw StoreError(what + " is not an integer");
  Handle space(check(H5Aget_space(attr), what));
  if (H5Sget_simple_extent_npoints(space) != 1) throw StoreError(what + " is not a scalar");
  std::int64_t v = 0;
  check_status(H5Aread(attr, H5T_NATIVE_INT64, &v), "read " + what);
  return v;
}

std::vector<std::string> read_attr_strings(hid_t obj, const char* name) {
  return read_strings_attr(obj, name);
}

bool exists(hid_t loc, const std::string& path) {
  // H5Lexists on "a/b" needs "a" to exist; walk the path.
  std::size_t pos = 0;
  while (true) {
    const std::size_t next = path.find('/', pos);
    const std::string prefix = path.substr(0, next);
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

DatasetShape dataset_shape(hid_t dset) {
  Handle space(check(H5Dget_space(dset), "dataset space"));
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 1 || rank > 8) throw StoreError("dataset has rank " + std::to_string(rank));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  DatasetShape s;
  s.rows = dims[0];
  for (int i = 1; i < rank; ++i) s.inner.push_back(dims[static_cast<std::size_t>(i)]);
  return s;
}

DType dataset_dtype(hid_t dset, const std::string& what) {
  Handle t(check(H5Dget_type(dset), what));
  const H5T_class_t cls = H5Tget_class(t);
  const std::size_t size = H5Tget_size(t);
  if (cls == H5T_FLOAT) {
    if (size == 4) return DType::kF32;
    if (size == 8) return DType::kF64;
  } else if (cls == H5T_INTEGER) {
    const bool is_signed = H5Tget_sign(t) == H5T_SGN_2;
    if (size == 1 && !is_signed) return DType::kU8;
    if (size == 4) return is_signed ? DType::kI32 : DType::kU32;
    if (size == 8) return is_signed ? DType::kI64 : DType::kU64;
  }
  throw StoreError(what + " has an element type freehoi does not write");
}

RowReader::RowReader(hid_t dset) : dset_(dset), space_(check(H5Dget_space(dset), "dataset space")) {
  const int rank = H5Sget_simple_extent_ndims(space_);
  if (rank < 1 || rank > 8) throw StoreError("dataset has rank " + std::to_string(rank));
  dims_.resize(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space_, dims_.data(), nullptr);
  for (std::size_t i = 1; i < dims_.size(); ++i) row_elements_ *= dims_[i];
}

void RowReader::read(DType dtype, std::uint64_t begin, std::uint64_t end,
                     std::vector<std::byte>& out) {
  if (begin > end || end > rows())
    throw StoreError("rows [" + std::to_string(begin) + ", " + std::to_string(end) +
                     ") outside dataset of " + std::to_string(rows()) + " rows");
  out.resize((end - begin) * row_elements_ * dtype_size(dtype));
  if (end == begin) return;
  hsize_t start[8] = {0}, count[8];
  for (std::size_t i = 0; i < dims_.size(); ++i) count[i] = dims_[i];
  start[0] = begin;
  count[0] = end - begin;
  check_status(H5Sselect_hyperslab(space_, H5S_SELECT_SET, start, nullptr, count, nullptr),
               "select rows");
  Handle mspace(
      check(H5Screate_simple(static_cast<int>(dims_.size()), count, nullptr), "memory space"));
  check_status(H5Dread(dset_, native_type(dtype), mspace, space_, H5P_DEFAULT, out.data()),
               "read rows");
}

void read_rows(hid_t dset, DType dtype, std::uint64_t begin, std::uint64_t end,
               std::vector<std::byte>& out) {
  RowReader(dset).read(dtype, begin, end, out);
}

void write_string_table(hid_t loc, const char* name, const std::vector<std::string>& values) {
  Handle type = fixed_string_type(values);
  const hsize_t n = values.size();
  Handle space(check(H5Screate_simple(1, &n, nullptr), "string table space"));
  Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dataset properties"));
  check_status(H5Pset_obj_track_times(dcpl, false), name);  // same data, same bytes
  if (n) {  // chunked, for Fletcher-32 (HDF5 filters need chunks)
    const hsize_t chunk = n;
    check_status(H5Pset_chunk(dcpl, 1, &chunk), name);
    check_status(H5Pset_fletcher32(dcpl), name);
  }
  Handle d(check(H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                 std::string("create ") + name));
  const auto buf = packed(values, H5Tget_size(type));
  if (n) check_status(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), name);
}

std::vector<std::string> read_string_table(hid_t loc, const char* name) {
  const std::string what = std::string("string table '") + name + "'";
  Handle d(check(H5Dopen2(loc, name, H5P_DEFAULT), "open " + what));
  Handle ftype(check(H5Dget_type(d), what));
  if (H5Tget_class(ftype) != H5T_STRING) throw StoreError(what + " is not a string dataset");
  Handle space(check(H5Dget_space(d), what));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0 || n > (1 << 26)) throw StoreError(what + " has a bad size");
  if (H5Tis_variable_str(ftype) > 0) {  // store format 1
    std::vector<char*> ptrs(static_cast<std::size_t>(n), nullptr);
    Handle mtype = vlen_string_type();
    if (n) check_status(H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), what);
    std::vector<std::string> out;
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    if (n) H5Dvlen_reclaim(mtype, space, H5P_DEFAULT, ptrs.data());
    return out;
  }
  const std::size_t len = H5Tget_size(ftype);
  if (len == 0 || len > (1u << 24)) throw StoreError(what + " has a bad string length");
  std::vector<char> buf(len * static_cast<std::size_t>(n) + 1, 0);
  Handle mtype(check(H5Tcopy(H5T_C_S1), what));
  H5Tset_size(mtype, len);
  H5Tset_cset(mtype, H5Tget_cset(ftype));
  H5Tset_strpad(mtype, H5Tget_strpad(ftype));
  if (n) check_status(H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), what);
  return unpacked(buf, static_cast<std::size_t>(n), len);
}

}  // namespace freehoi::h5
