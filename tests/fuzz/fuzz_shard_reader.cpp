// libFuzzer target: the shard reader (engine/store/store_reader.hpp) on shards whose content
// is hostile but whose HDF5 container is sound.
//
// Why not raw bytes: HDF5 1.10.8 itself is not safe on corrupt metadata. Fed mutated shard
// bytes, this target crashed within seconds inside libhdf5 (an overlapping 16 MiB memcpy in
// H5HG_read, reading a variable-length string attribute whose heap record was corrupt), before
// any freehoi code could look at the data. That is HDF5's to fix; what freehoi promises is that
// whatever a well-formed HDF5 file holds (a writer's bug, a foreign tool, a crafted file), it
// is an error naming the problem, never a crash. So the input is a list of edits, applied
// through HDF5 to a copy of a real shard (FREEHOI_FUZZ_SHARD_TEMPLATE, which scripts/fuzz and
// the replay CTest write with `freehoi import-meshes`):
//   each edit: kind (1 byte), target (2 bytes, an index into the sorted datasets or
//   attributes), then
//     kind % 4 == 0  XOR into a dataset's bytes: offset (4 bytes), n (1 byte), n bytes
//     kind % 4 == 1  resize a dataset's first dimension: rows (2 bytes)
//     kind % 4 == 2  set an integer attribute: 8 bytes
//     kind % 4 == 3  replace a string attribute (schemas, format name): n (1 byte), n bytes
// Opening the store, its info and index, every entity's read and verify() must then succeed
// or throw std::exception.
#include <hdf5.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "components/catalog.hpp"
#include "engine/entity_record.hpp"
#include "engine/store/store_reader.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

namespace {

namespace fs = std::filesystem;

struct Input {
  const std::uint8_t* p;
  std::size_t n;
  bool take(void* out, std::size_t k) {
    if (n < k) return false;
    if (k == 0) return true;
    std::memcpy(out, p, k);
    p += k, n -= k;
    return true;
  }
};

struct Objects {
  std::vector<std::string> datasets;                            // paths
  std::vector<std::pair<std::string, std::string>> int_attrs;   // object path, attribute
  std::vector<std::pair<std::string, std::string>> text_attrs;  // object path, attribute
};

herr_t visit_attr(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto* out = static_cast<std::pair<Objects*, std::string>*>(data);
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  if (H5Tget_class(t) == H5T_INTEGER) out->first->int_attrs.emplace_back(out->second, name);
  if (H5Tget_class(t) == H5T_STRING) out->first->text_attrs.emplace_back(out->second, name);
  H5Tclose(t);
  H5Aclose(a);
  return 0;
}

herr_t visit_object(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto* objects = static_cast<Objects*>(data);
  if (info->type == H5O_TYPE_DATASET) objects->datasets.emplace_back(name);
  const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
  std::pair<Objects*, std::string> ctx{objects, name};
  hsize_t idx = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, visit_attr, &ctx);
  H5Oclose(obj);
  return 0;
}

void xor_dataset(hid_t file, const std::string& path, Input& in) {
  std::uint32_t offset = 0;
  std::uint8_t n = 0;
  if (!in.take(&offset, 4) || !in.take(&n, 1)) return;
  std::vector<std::uint8_t> patch(n);
  if (!in.take(patch.data(), n)) return;
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  const hid_t t = H5Dget_type(d);
  const hid_t s = H5Dget_space(d);
  const hssize_t count = H5Sget_simple_extent_npoints(s);
  const std::size_t bytes = static_cast<std::size_t>(count) * H5Tget_size(t);
  if (H5Tget_class(t) != H5T_STRING && bytes > 0 && H5Tis_variable_str(t) <= 0) {
    std::vector<std::uint8_t> buf(bytes);
    if (H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0) {
      for (std::size_t i = 0; i < n; ++i) buf[(offset + i) % bytes] ^= patch[i];
      H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    }
  }
  H5Sclose(s);
  H5Tclose(t);
  H5Dclose(d);
}

void resize_dataset(hid_t file, const std::string& path, Input& in) {
  std::uint16_t rows = 0;
  if (!in.take(&rows, 2)) return;
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  hsize_t dims[4] = {0, 0, 0, 0};
  const int rank = H5Sget_simple_extent_dims(s, dims, nullptr);
  if (rank >= 1 && rank <= 4) {
    dims[0] = rows % 4096;
    H5Dset_extent(d, dims);
  }
  H5Sclose(s);
  H5Dclose(d);
}

void set_int_attr(hid_t file, const std::pair<std::string, std::string>& at, Input& in) {
  std::int64_t v = 0;
  if (!in.take(&v, 8)) return;
  const hid_t a =
      H5Aopen_by_name(file, at.first.c_str(), at.second.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &v);
  H5Aclose(a);
}

void set_text_attr(hid_t file, const std::pair<std::string, std::string>& at, Input& in) {
  std::uint8_t n = 0;
  if (!in.take(&n, 1)) return;
  std::string text(n, '\0');
  if (!in.take(text.data(), n)) return;
  const hid_t obj = H5Oopen(file, at.first.c_str(), H5P_DEFAULT);
  H5Adelete(obj, at.second.c_str());
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, at.second.c_str(), t, s, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = text.c_str();
  H5Awrite(a, t, &p);
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
  H5Oclose(obj);
}

const fs::path& template_shard() {
  static const fs::path path = [] {
    const char* p = std::getenv("FREEHOI_FUZZ_SHARD_TEMPLATE");
    if (!p || !fs::is_regular_file(p)) {
      std::fprintf(stderr,
                   "fuzz_shard_reader: set FREEHOI_FUZZ_SHARD_TEMPLATE to a shard file "
                   "(scripts/fuzz writes one with freehoi import-meshes)\n");
      std::abort();
    }
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return fs::path(p);
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = fs::path(freehoi::fuzz::scratch_dir()) / "store";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path shard = dir / "shard-000000.h5";
  fs::copy_file(template_shard(), shard);

  const hid_t file = H5Fopen(shard.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) std::abort();  // the template itself must open
  Objects objects;
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, visit_object, &objects, H5O_INFO_BASIC);
  Input in{data, size};
  for (int edit = 0; edit < 32; ++edit) {
    std::uint8_t kind = 0;
    std::uint16_t target = 0;
    if (!in.take(&kind, 1) || !in.take(&target, 2)) break;
    switch (kind % 4) {
      case 0:
        if (!objects.datasets.empty())
          xor_dataset(file, objects.datasets[target % objects.datasets.size()], in);
        break;
      case 1:
        if (!objects.datasets.empty())
          resize_dataset(file, objects.datasets[target % objects.datasets.size()], in);
        break;
      case 2:
        if (!objects.int_attrs.empty())
          set_int_attr(file, objects.int_attrs[target % objects.int_attrs.size()], in);
        break;
      default:
        if (!objects.text_attrs.empty())
          set_text_attr(file, objects.text_attrs[target % objects.text_attrs.size()], in);
        break;
    }
  }
  H5Fclose(file);

  try {
    freehoi::StoreReader reader(dir.string(), freehoi::component_catalog());
    (void)reader.info();
    (void)reader.load_index();
    freehoi::EntityRecord record;
    for (const auto id : reader.ids()) reader.read(id, record);
    reader.verify();
  } catch (const std::exception&) {
  }
  return 0;
}
