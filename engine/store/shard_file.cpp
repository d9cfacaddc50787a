#include "engine/store/shard_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "engine/store/dataset_writer.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/store_format.hpp"

namespace freehoi {

namespace {

[[noreturn]] void os_fail(const std::string& what, int err) {
  throw h5::StoreError(what + ": " + std::strerror(err), err);
}

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) os_fail("open " + path + " to fsync", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) os_fail("fsync " + path, err);
}

// Writes `bytes` to `path` (created or truncated); on any error removes the file.
void write_file(const std::string& path, const std::vector<std::byte>& bytes, bool sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) os_fail("create " + path, errno);
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size() && !err) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      err = errno;
    else
      done += static_cast<std::size_t>(n);
  }
  if (!err && sync && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (err) {
    ::unlink(path.c_str());
    os_fail("write " + path, err);
  }
}

// The core driver's memory, taken over when HDF5 closes the file: only then is the superblock
// final (H5Fget_file_image on an open file with a version-2 superblock returns a stale
// superblock checksum in HDF5 1.10.8).
struct ImageCapture {
  std::vector<std::byte>* out = nullptr;
  std::size_t size = 0;  // bytes of the image (the file's end of allocation)
};

H5FD_file_image_callbacks_t capture_callbacks(ImageCapture* capture) {
  H5FD_file_image_callbacks_t cb{};
  cb.image_malloc = [](std::size_t size, H5FD_file_image_op_t, void*) { return std::malloc(size); };
  cb.image_memcpy = [](void* dst, const void* src, std::size_t size, H5FD_file_image_op_t, void*) {
    return std::memcpy(dst, src, size);
  };
  cb.image_realloc = [](void* ptr, std::size_t size, H5FD_file_image_op_t, void*) {
    return std::realloc(ptr, size);
  };
  cb.image_free = [](void* ptr, H5FD_file_image_op_t op, void* udata) -> herr_t {
    auto* c = static_cast<ImageCapture*>(udata);
    if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && ptr && c->out) {
      const auto* b = static_cast<const std::byte*>(ptr);
      c->out->assign(b, b + c->size);
    }
    std::free(ptr);
    return 0;
  };
  cb.udata_copy = [](void* udata) { return udata; };
  cb.udata_free = [](void*) -> herr_t { return 0; };
  cb.udata = capture;
  return cb;
}

// The shard as an HDF5 file image in memory.
std::vector<std::byte> build_image(const ShardBuffer& s, const std::string& name, int shard_number,
                                   const WriteOptions& options) {
  using h5::check;
  using h5::Handle;
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "file access properties"));
  h5::check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), name);
  // Grow the image in steps of about the shard's size; no backing store: freehoi writes it.
  const std::size_t step =
      std::max<std::size_t>(1u << 20, std::min<std::size_t>(s.bytes(), 64u << 20));
  h5::check_status(H5Pset_fapl_core(fapl, step, 0), name);
  std::vector<std::byte> image;
  ImageCapture capture{&image, 0};
  H5FD_file_image_callbacks_t callbacks = capture_callbacks(&capture);
  h5::check_status(H5Pset_file_image_callbacks(fapl, &callbacks), name);
  // Chunk indexes of the 1.8 format are version-1 B-trees whose nodes have room for 2k
  // chunks (k = 32 by default: ~2.6 KB per dataset, most of a small shard). k = 4 keeps a node
  // to ~350 bytes; a dataset of a full shard (a few hundred chunks) is then 3 levels deep.
  Handle fcpl(check(H5Pcreate(H5P_FILE_CREATE), "file creation properties"));
  h5::check_status(H5Pset_istore_k(fcpl, 4), name);
  Handle file(check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl, fapl), "create " + name));
  h5::write_attr_string(file, "freehoi_format", store_format::kFormatName);
  h5::write_attr_i64(file, "format_version", store_format::kFormatVersion);
  h5::write_attr_i64(file, "shard", shard_number);
  h5::write_attr_i64(file, "entities", static_cast<std::int64_t>(s.entities()));

  DatasetWriter w(options);
  std::vector<Handle> groups;  // must outlive w.finish()
  auto group = [&](hid_t loc, const std::string& gname) -> hid_t {
    groups.emplace_back(check(H5Gcreate2(loc, gname.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                              "create group " + gname));
    return groups.back();
  };
  auto ragged = [&](hid_t loc, const std::string& fname, const FieldColumn& col, DType dtype,
                    std::vector<std::uint64_t> inner, bool string_list, const std::string& unit) {
    const hid_t g = group(loc, fname);
    std::uint64_t row_bytes = dtype_size(dtype);
    for (auto d : inner) row_bytes *= d;
    w.add(g, "values", dtype, col.data.size() / row_bytes, std::move(inner), col.data.data(), unit);
    w.add(g, "offsets", DType::kU64, col.offsets.size(), {}, col.offsets.data());
    if (string_list)
      w.add(g, "item_offsets", DType::kU64, col.item_offsets.size(), {}, col.item_offsets.data());
  };

  const hid_t index = group(file, "index");
  const std::uint64_t n = s.entities();
  w.add(index, "entity_id", DType::kU64, n, {}, s.entity_id.data());
  w.add(index, "presence", DType::kU64, n, {}, s.presence.data());
  w.add(index, "status", DType::kU8, n, {}, s.status.data());
  ragged(index, "source_key", s.source_key, DType::kU8, {}, false, "utf8");
  const auto& defs = s.catalog->index_columns();
  std::vector<std::string> column_names;
  for (std::size_t i = 0; i < defs.size(); ++i) {
    const IndexColumn& d = defs[i];
    const auto& col = s.index_columns[i];
    column_names.push_back(d.name);
    const std::string names = d.name + "_names";
    switch (d.kind) {
      case IndexColumn::Kind::kName:
        w.add(index, d.name, DType::kI32, n, {}, col.codes.data());
        h5::write_string_table(index, names.c_str(), col.names.names);
        break;
      case IndexColumn::Kind::kEnum:
        w.add(index, d.name, DType::kU8, n, {}, col.values.data());
        h5::write_attr_strings(index, names.c_str(), d.values);
        break;
      case IndexColumn::Kind::kBits:
        w.add(index, d.name, DType::kU8, n, {}, col.values.data());
        break;
    }
  }
  std::vector<std::string> component_names;
  for (std::size_t i = 0; i < s.catalog->size(); ++i)
    component_names.push_back(s.catalog->at(i).name);
  h5::write_attr_strings(index, "component_names", component_names);
  h5::write_attr_strings(index, "index_columns", column_names);
  h5::write_attr_strings(index, "status_names", {"ok", "failed"});

  const hid_t comps = group(file, "components");
  for (std::size_t i = 0; i < s.catalog->size(); ++i) {
    const auto& cc = s.components[i];
    if (cc.entity_id.empty()) continue;
    const ComponentSchema& schema = s.catalog->at(i).schema;
    const hid_t g = group(comps, schema.name);
    h5::write_attr_i64(g, "schema_version", schema.version);
    h5::write_attr_string(g, "schema", schema.to_json());
    w.add(g, "entity_id", DType::kU64, cc.entity_id.size(), {}, cc.entity_id.data());
    for (std::size_t f = 0; f < schema.fields.size(); ++f) {
      const FieldSchema& fs = schema.fields[f];
      const FieldColumn& col = cc.fields[f];
      std::vector<std::uint64_t> inner;
      for (std::size_t k = 1; k < fs.shape.size(); ++k)
        if (fs.shape[k] > 0) inner.push_back(static_cast<std::uint64_t>(fs.shape[k]));
      switch (fs.kind) {
        case FieldKind::kFixed: {
          std::vector<std::uint64_t> shape;
          for (auto d : fs.shape) shape.push_back(static_cast<std::uint64_t>(d));
          w.add(g, fs.name, fs.dtype, cc.entity_id.size(), shape, col.data.data(), fs.unit);
          break;
        }
        case FieldKind::kRagged:
          ragged(g, fs.name, col, fs.dtype, inner, false, fs.unit);
          break;
        case FieldKind::kString:
          ragged(g, fs.name, col, DType::kU8, {}, false, "utf8");
          break;
        case FieldKind::kStringList:
          ragged(g, fs.name, col, DType::kU8, {}, true, "utf8");
          break;
      }
    }
  }
  w.finish();
  groups.clear();
  h5::check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush " + name);
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);  // the image's length
  if (size < 0) check(-1, "file image of " + name);
  capture.size = static_cast<std::size_t>(size);
  h5::check_status(H5Fclose(file.get()), "close " + name);
  file.release();
  if (image.size() != capture.size) throw h5::StoreError(name + ": no file image at close");
  // Closing may free space at the end: the file ends at the superblock's end-of-file address
  // (HDF5 file format specification, superblock version 2: signature 8 bytes, version,
  // offset and length sizes, flags, then base, extension and end-of-file addresses of 8
  // bytes; the end-of-file address is at byte 28). Bytes past it would hide a truncation.
  constexpr unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (image.size() >= 48 && std::memcmp(image.data(), kSignature, 8) == 0 &&
      static_cast<int>(image[8]) == 2 && static_cast<int>(image[9]) == 8) {
    std::uint64_t eof = 0;
    std::memcpy(&eof, image.data() + 28, 8);  // little-endian, as on every platform freehoi runs
    if (eof >= 48 && eof < image.size()) image.resize(eof);
  }
  return image;
}

}  // namespace

void write_shard_file(const ShardBuffer& s, const std::string& path, int shard_number,
                      const WriteOptions& options) {
  h5::quiet();
  const std::string tmp = path + store_format::kTmpSuffix;
  const std::vector<std::byte> image = build_image(s, path, shard_number, options);
  write_file(tmp, image, options.fsync);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    os_fail("rename " + tmp + " -> " + path, err);
  }
  if (options.fsync) fsync_path(std::filesystem::path(path).parent_path().string(), true);
}

}  // namespace freehoi
