#include "engine/store/shard_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>

#include "engine/store/dataset_writer.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/store_format.hpp"

namespace freehoi {

namespace {

[[noreturn]] void os_fail(const std::string& what, int err) {
  throw h5::StoreError(what + ": " + std::strerror(err), err);
}

}  // namespace

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) os_fail("open " + path + " to fsync", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) os_fail("fsync " + path, err);
}

void reserve_disk_space(const std::string& path, std::uint64_t bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) os_fail("open " + path, errno);
  const int rc = ::fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, static_cast<off_t>(bytes));
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EOPNOTSUPP && err != ENOSYS)
    os_fail("reserve " + std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB for " + path, err);
}

// Truncating to the file's own size frees the blocks beyond it on ext4, xfs and tmpfs alike;
// a hole punched past the end (FALLOC_FL_PUNCH_HOLE) frees nothing on ext4.
void release_disk_reserve(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) os_fail("open " + path, errno);
  struct stat st {};
  int rc = ::fstat(fd, &st);
  if (rc == 0) rc = ::ftruncate(fd, st.st_size);
  const int err = errno;
  ::close(fd);
  if (rc != 0) os_fail("give back the space reserved past the end of " + path, err);
}

namespace {

// Why HDF5 could not write into `dir`, when the reason is the file system's: the directory
// is gone or read-only, or the disk is full. 0 when none of those holds.
int file_system_cause(const std::string& dir) {
  if (::access(dir.c_str(), F_OK) != 0) return ENOENT;
  if (::access(dir.c_str(), W_OK) != 0) return errno;
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) == 0 &&
      static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize < (1u << 20))
    return ENOSPC;
  return 0;
}

// Writes the shard as the HDF5 file `name` (HDF5's default driver); `reserve` claims the
// disk space before any data is written.
void write_hdf5(const ShardBuffer& s, const std::string& name, int shard_number,
                const WriteOptions& options, const std::function<void(std::uint64_t)>& reserve) {
  using h5::check;
  using h5::Handle;
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "file access properties"));
  h5::check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18), name);
  // No modification times in object headers (the root group's is the file's): a shard of the
  // same entities written again is the same bytes (freehoi rerun). The chunk indexes keep
  // HDF5's default node size (k = 32, ~2.3 KB a dataset: 3-8 % of a shard): a smaller k
  // (H5Pset_istore_k) is kept in a superblock extension whose object header always records
  // the time it was made, so two writes of the same data differed.
  Handle fcpl(check(H5Pcreate(H5P_FILE_CREATE), "file creation properties"));
  h5::check_status(H5Pset_obj_track_times(fcpl, false), name);
  Handle gcpl(check(H5Pcreate(H5P_GROUP_CREATE), "group creation properties"));
  h5::check_status(H5Pset_obj_track_times(gcpl, false), name);
  Handle file(check(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl, fapl), "create " + name));
  h5::write_attr_string(file, "freehoi_format", store_format::kFormatName);
  h5::write_attr_i64(file, "format_version", store_format::kFormatVersion);
  h5::write_attr_i64(file, "shard", shard_number);
  h5::write_attr_i64(file, "entities", static_cast<std::int64_t>(s.entities()));

  DatasetWriter w(options);
  std::vector<Handle> groups;  // must outlive w.finish()
  auto group = [&](hid_t loc, const std::string& gname) -> hid_t {
    groups.emplace_back(check(H5Gcreate2(loc, gname.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT),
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
  w.finish(reserve);
  groups.clear();
  h5::check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush " + name);
}

}  // namespace

void write_shard_file(const ShardBuffer& s, const std::string& path, int shard_number,
                      const WriteOptions& options) {
  h5::quiet();
  const std::string tmp = path + store_format::kTmpSuffix;
  const std::string dir = std::filesystem::path(path).parent_path().string();
  std::uint64_t reserved = 0;
  try {
    write_hdf5(s, tmp, shard_number, options, [&](std::uint64_t bytes) {
      reserve_disk_space(tmp, bytes);
      reserved = bytes;
    });
    if (reserved) release_disk_reserve(tmp);
    if (options.fsync) fsync_path(tmp, false);
    if (::rename(tmp.c_str(), path.c_str()) != 0) os_fail("rename " + tmp + " -> " + path, errno);
    if (options.fsync) fsync_path(dir, true);
  } catch (const h5::StoreError& e) {
    ::unlink(tmp.c_str());
    if (e.os_error()) throw;
    // An HDF5 call failed: say so with the file system's reason when there is one.
    const int cause = file_system_cause(dir);
    if (!cause) throw;
    throw h5::StoreError(std::string(std::strerror(cause)) + " (" + e.what() + ")", cause);
  }
}

}  // namespace freehoi
