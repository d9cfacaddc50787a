#include "engine/store/chunk_reader.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <zlib.h>

#include <cstring>
#include <vector>

#include "engine/store/chunk_codec.hpp"
#include "engine/store/hdf5.hpp"

namespace freehoi {

namespace {

bool freehoi_pipeline(hid_t dcpl) {
  if (H5Pget_layout(dcpl) != H5D_CHUNKED || H5Pget_nfilters(dcpl) != 3) return false;
  const H5Z_filter_t want[3] = {H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE, H5Z_FILTER_FLETCHER32};
  for (unsigned i = 0; i < 3; ++i) {
    unsigned flags = 0, filter_config = 0;
    size_t nelmts = 0;
    char name[16];
    if (H5Pget_filter2(dcpl, i, &flags, &nelmts, nullptr, sizeof name, name, &filter_config) !=
        want[i])
      return false;
  }
  return true;
}

std::uint32_t load_le32(const std::byte* p) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(p[k]) << (8 * k);
  return v;
}

std::uint32_t byte_swap(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00) | ((v << 8) & 0xff0000) | (v << 24);
}

}  // namespace

void read_dataset_parallel(hid_t dset, DType dtype, std::uint64_t rows, void* dst,
                           const std::string& what) {
  using h5::check;
  using h5::Handle;
  Handle dcpl(check(H5Dget_create_plist(dset), what));
  Handle space(check(H5Dget_space(dset), what));
  hsize_t chunk_rows = 0;
  if (!freehoi_pipeline(dcpl) || H5Sget_simple_extent_ndims(space) != 1 ||
      H5Pget_chunk(dcpl, 1, &chunk_rows) != 1 || chunk_rows == 0) {
    if (rows)
      h5::check_status(H5Dread(dset, h5::native_type(dtype), H5S_ALL, H5S_ALL, H5P_DEFAULT, dst),
                       "read " + what);
    return;
  }
  const std::size_t esize = dtype_size(dtype);
  const std::size_t chunk_bytes = chunk_rows * esize;
  const std::size_t n_chunks = (rows + chunk_rows - 1) / chunk_rows;
  std::vector<std::vector<std::byte>> raw(n_chunks);
  std::vector<std::uint32_t> masks(n_chunks);
  for (std::size_t c = 0; c < n_chunks; ++c) {  // serial: HDF5 holds its lock anyway
    const hsize_t offset = c * chunk_rows;
    hsize_t size = 0;
    h5::check_status(H5Dget_chunk_storage_size(dset, &offset, &size), what + ": chunk size");
    if (size < 4 || size > chunk_bytes + (chunk_bytes >> 3) + 64)
      throw h5::StoreError(what + ": chunk " + std::to_string(c) + " has a bad stored size");
    raw[c].resize(size);
    h5::check_status(H5Dread_chunk(dset, H5P_DEFAULT, &offset, &masks[c], raw[c].data()),
                     what + ": read chunk");
  }
  auto* out = static_cast<std::byte*>(dst);
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(std::size_t{0}, n_chunks, [&](std::size_t c) {
      std::vector<std::byte>& data = raw[c];
      const std::uint32_t mask = masks[c];
      if (!(mask & (1u << 2))) {  // Fletcher-32 present (HDF5 also accepts it byte-swapped)
        const std::uint32_t stored = load_le32(data.data() + data.size() - 4);
        data.resize(data.size() - 4);
        const std::uint32_t sum = fletcher32(data.data(), data.size());
        if (sum != stored && byte_swap(sum) != stored)
          throw h5::StoreError(what + ": chunk " + std::to_string(c) + " fails its checksum");
      }
      std::vector<std::byte> inflated;
      const std::vector<std::byte>* shuffled = &data;
      if (!(mask & (1u << 1))) {
        inflated.resize(chunk_bytes);
        uLongf size = static_cast<uLongf>(chunk_bytes);
        if (uncompress(reinterpret_cast<Bytef*>(inflated.data()), &size,
                       reinterpret_cast<const Bytef*>(data.data()), data.size()) != Z_OK ||
            size != chunk_bytes)
          throw h5::StoreError(what + ": chunk " + std::to_string(c) + " does not inflate");
        shuffled = &inflated;
      } else if (data.size() != chunk_bytes) {
        throw h5::StoreError(what + ": chunk " + std::to_string(c) + " has a bad size");
      }
      const std::size_t first = c * chunk_rows;
      const std::size_t valid = std::min<std::size_t>(chunk_rows, rows - first);
      std::byte* o = out + first * esize;
      const std::byte* s = shuffled->data();
      if (mask & 1u || esize == 1) {  // not shuffled
        std::memcpy(o, s, valid * esize);
      } else {
        for (std::size_t e = 0; e < valid; ++e)
          for (std::size_t b = 0; b < esize; ++b) o[e * esize + b] = s[b * chunk_rows + e];
      }
    });
  });
}

}  // namespace freehoi
