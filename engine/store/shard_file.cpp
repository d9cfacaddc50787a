#include "engine/store/shard_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "engine/store/dataset_writer.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/store_format.hpp"

namespace freehoi {

namespace {

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw h5::StoreError("cannot open " + path + " to fsync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw h5::StoreError("fsync " + path + ": " + std::strerror(errno));
}

}  // namespace

void write_shard_file(const ShardBuffer& s, const std::string& path, int shard_number,
                      const WriteOptions& options) {
  using h5::check;
  using h5::Handle;
  h5::quiet();
  const std::string tmp = path + store_format::kTmpSuffix;
  {
    Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "file access properties"));
    // Latest format: checksummed metadata, so corruption is detected on open.
    h5::check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_LATEST), tmp);
    Handle file(check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "create " + tmp));
    h5::write_attr_string(file, "freehoi_format", store_format::kFormatName);
    h5::write_attr_i64(file, "format_version", store_format::kFormatVersion);
    h5::write_attr_i64(file, "shard", shard_number);
    h5::write_attr_i64(file, "entities", static_cast<std::int64_t>(s.entities()));

    DatasetWriter w(options);
    std::vector<Handle> groups;  // must outlive w.finish()
    auto group = [&](hid_t loc, const std::string& name) -> hid_t {
      groups.emplace_back(
          check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                "create group " + name));
      return groups.back();
    };
    auto ragged = [&](hid_t loc, const std::string& name, const FieldColumn& col, DType dtype,
                      std::vector<std::uint64_t> inner, bool string_list,
                      const std::string& unit) {
      const hid_t g = group(loc, name);
      std::uint64_t row_bytes = dtype_size(dtype);
      for (auto d : inner) row_bytes *= d;
      w.add(g, "values", dtype, col.data.size() / row_bytes, std::move(inner), col.data.data(),
            unit);
      w.add(g, "offsets", DType::kU64, col.offsets.size(), {}, col.offsets.data());
      if (string_list)
        w.add(g, "item_offsets", DType::kU64, col.item_offsets.size(), {},
              col.item_offsets.data());
    };

    const hid_t index = group(file, "index");
    const std::uint64_t n = s.entities();
    w.add(index, "entity_id", DType::kU64, n, {}, s.entity_id.data());
    w.add(index, "presence", DType::kU64, n, {}, s.presence.data());
    w.add(index, "action_group", DType::kI32, n, {}, s.action_group.data());
    w.add(index, "object_category", DType::kI32, n, {}, s.object_category.data());
    w.add(index, "label7", DType::kU8, n, {}, s.label7.data());
    w.add(index, "split", DType::kU8, n, {}, s.split.data());
    w.add(index, "status", DType::kU8, n, {}, s.status.data());
    ragged(index, "source_key", s.source_key, DType::kU8, {}, false, "utf8");
    h5::write_string_table(index, "action_group_names", s.action_group_names.names);
    h5::write_string_table(index, "object_category_names", s.object_category_names.names);
    std::vector<std::string> component_names;
    for (auto* info : s.catalog->all()) component_names.push_back(info->schema.name);
    h5::write_attr_strings(index, "component_names", component_names);
    h5::write_attr_strings(index, "split_names", {"none", "train", "val", "test"});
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
    h5::check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush " + tmp);
  }
  if (options.fsync) fsync_path(tmp, false);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw h5::StoreError("rename " + tmp + " -> " + path + ": " + ec.message());
  if (options.fsync) fsync_path(std::filesystem::path(path).parent_path().string(), true);
}

}  // namespace freehoi
