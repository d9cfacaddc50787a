#include "engine/store/dataset_writer.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cstring>

#include "engine/store/chunk_codec.hpp"

namespace freehoi {

void DatasetWriter::add(hid_t loc, const std::string& name, DType dtype, std::uint64_t rows,
                        std::vector<std::uint64_t> inner, const void* data,
                        const std::string& unit) {
  pending_.push_back(
      {loc, name, dtype, rows, std::move(inner), static_cast<const std::byte*>(data), unit});
}

namespace {

struct Chunk {
  std::size_t dataset;
  std::uint64_t first_row;
  std::vector<std::byte> bytes;  // what goes to H5Dwrite_chunk
  std::uint32_t filter_mask = 0;
};

}  // namespace

void DatasetWriter::finish(const std::function<void(std::uint64_t)>& reserve) {
  using h5::check;
  using h5::Handle;
  const bool compress = options_.deflate_level > 0;
  std::vector<Handle> datasets;
  std::vector<std::uint64_t> chunk_rows(pending_.size(), 0);
  std::vector<Chunk> chunks;

  if (reserve) {
    // Data: every chunk whole (edge chunks padded) plus its checksum, or the raw bytes when
    // uncompressed (a chunk that does not deflate smaller is stored shuffled, not larger).
    // Metadata: object headers, attributes and chunk-index nodes, generously.
    std::uint64_t bytes = 1u << 20;
    for (const Pending& p : pending_) {
      std::uint64_t row = dtype_size(p.dtype);
      for (auto d : p.inner) row *= d;
      const std::uint64_t rows_per_chunk =
          compress ? std::min<std::uint64_t>(
                         std::max<std::uint64_t>(
                             1, options_.chunk_bytes / std::max<std::uint64_t>(1, row)),
                         std::max<std::uint64_t>(1, p.rows))
                   : std::max<std::uint64_t>(1, p.rows);
      const std::uint64_t chunks = (p.rows + rows_per_chunk - 1) / rows_per_chunk;
      bytes += chunks * (rows_per_chunk * row + 4 + 96) + 8192;
    }
    reserve(bytes);
  }
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const Pending& p = pending_[i];
    const std::size_t rank = 1 + p.inner.size();
    std::vector<hsize_t> dims(rank), maxdims(rank), chunk(rank);
    dims[0] = p.rows;
    maxdims[0] = H5S_UNLIMITED;
    std::uint64_t row_bytes = dtype_size(p.dtype);
    for (std::size_t k = 0; k < p.inner.size(); ++k) {
      dims[k + 1] = maxdims[k + 1] = chunk[k + 1] = p.inner[k];
      row_bytes *= p.inner[k];
    }
    Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dataset properties"));
    // No modification times in the object headers: the same data gives the same bytes.
    h5::check_status(H5Pset_obj_track_times(dcpl, false), p.name);
    Handle space;
    if (compress) {
      chunk_rows[i] =
          std::max<std::uint64_t>(1, options_.chunk_bytes / std::max<std::uint64_t>(1, row_bytes));
      chunk_rows[i] = std::min<std::uint64_t>(chunk_rows[i], std::max<std::uint64_t>(1, p.rows));
      chunk[0] = chunk_rows[i];
      h5::check_status(H5Pset_chunk(dcpl, static_cast<int>(rank), chunk.data()), p.name);
      h5::check_status(H5Pset_shuffle(dcpl), p.name);
      h5::check_status(H5Pset_deflate(dcpl, static_cast<unsigned>(options_.deflate_level)), p.name);
      h5::check_status(H5Pset_fletcher32(dcpl), p.name);
      space = Handle(
          check(H5Screate_simple(static_cast<int>(rank), dims.data(), maxdims.data()), p.name));
    } else {
      space = Handle(check(H5Screate_simple(static_cast<int>(rank), dims.data(), nullptr), p.name));
    }
    Handle d(check(H5Dcreate2(p.loc, p.name.c_str(), h5::native_type(p.dtype), space, H5P_DEFAULT,
                              dcpl, H5P_DEFAULT),
                   "create dataset " + p.name));
    if (!p.unit.empty()) h5::write_attr_string(d, "units", p.unit);
    if (compress) {
      for (std::uint64_t r = 0; r < p.rows; r += chunk_rows[i]) chunks.push_back({i, r, {}, 0});
    } else if (p.rows) {
      h5::check_status(H5Dwrite(d, h5::native_type(p.dtype), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data),
                       "write " + p.name);
    }
    datasets.push_back(std::move(d));
  }

  if (compress) {
    // Compression is the costly part: spread it over all cores, in batches, and hand each
    // compressed batch to HDF5 (serial, under its lock) while the next batch compresses.
    // isolate() keeps this thread from picking up unrelated flow-graph tasks while it waits.
    auto compress_chunk = [&](Chunk& ch) {
      const Pending& p = pending_[ch.dataset];
      const std::size_t esize = dtype_size(p.dtype);
      std::size_t row_bytes = esize;
      for (auto d : p.inner) row_bytes *= d;
      const std::size_t full = chunk_rows[ch.dataset] * row_bytes;
      const std::size_t have =
          std::min<std::uint64_t>(chunk_rows[ch.dataset], p.rows - ch.first_row) * row_bytes;
      // Edge chunks are written whole, padded with zeros (H5Dwrite_chunk's contract).
      // Scratch buffers are per thread and reused across chunks and shards.
      thread_local std::vector<std::byte> raw, shuffled;
      raw.resize(full);
      shuffled.resize(full);
      std::memcpy(raw.data(), p.data + ch.first_row * row_bytes, have);
      std::memset(raw.data() + have, 0, full - have);
      shuffle_bytes(raw.data(), full, esize, shuffled.data());
      if (deflate_bytes(shuffled.data(), full, options_.deflate_level, ch.bytes)) {
        ch.filter_mask = 0;
      } else {
        ch.bytes.assign(shuffled.begin(), shuffled.end());
        ch.filter_mask = 1u << 1;  // deflate (filter #1) skipped for this chunk
      }
      append_fletcher32(ch.bytes);
    };
    auto write_chunks = [&](std::size_t begin, std::size_t end) {
      for (std::size_t c = begin; c < end; ++c) {
        Chunk& ch = chunks[c];
        const Pending& p = pending_[ch.dataset];
        std::vector<hsize_t> offset(1 + p.inner.size(), 0);
        offset[0] = ch.first_row;
        h5::check_status(H5Dwrite_chunk(datasets[ch.dataset], H5P_DEFAULT, ch.filter_mask,
                                        offset.data(), ch.bytes.size(), ch.bytes.data()),
                         "write chunk of " + p.name);
        std::vector<std::byte>().swap(ch.bytes);
      }
    };
    constexpr std::size_t kBatch = 32;
    tbb::this_task_arena::isolate([&] {
      std::size_t written = 0;
      for (std::size_t begin = 0; begin < chunks.size(); begin += kBatch) {
        const std::size_t end = std::min(chunks.size(), begin + kBatch);
        tbb::task_group tg;
        tg.run([&, begin, end] {
          tbb::parallel_for(begin, end, [&](std::size_t c) { compress_chunk(chunks[c]); });
        });
        write_chunks(written, begin);  // the previous batch, while this one compresses
        tg.wait();
        written = begin;
      }
      write_chunks(written, chunks.size());
    });
  }
  pending_.clear();
}

}  // namespace freehoi
