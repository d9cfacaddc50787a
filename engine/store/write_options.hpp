// Settings of how a store writes its shards.
#pragma once

#include <cstddef>
#include <cstdint>

namespace freehoi {

struct WriteOptions {
  // Chunks are shuffled, deflated at this zlib level (1 fast .. 9 small) and checksummed
  // (Fletcher-32); 0 writes contiguous, uncompressed datasets without checksums.
  int deflate_level = 1;
  // Target size of one chunk, bytes. Small chunks make random reads of one entity cheap.
  std::size_t chunk_bytes = 64 << 10;
  // A shard is closed when it holds this many entities or this many bytes of column data,
  // whichever comes first. Together with the in-flight limit this bounds a run's memory.
  // Large shards mean fewer files to open for a query; moderate byte sizes keep the buffers
  // small enough to be refilled from cache (bench/run measured 16-32 MiB as the sweet spot).
  std::size_t shard_entities = 65536;
  std::size_t shard_bytes = 32u << 20;
  // fsync each finished shard and the directory (the crash-safety guarantee needs it; only
  // benchmarks of raw HDF5 speed turn it off).
  bool fsync = true;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("deflate_level", s.deflate_level, "zlib level 1-9; 0 = uncompressed");
    v("chunk_bytes", s.chunk_bytes, "bytes of a chunk");
    v("shard_entities", s.shard_entities, "a shard closes at this many entities");
    v("shard_bytes", s.shard_bytes, "... or at this many bytes of column data");
    v("fsync", s.fsync, "fsync finished shards (crash safety)");
  }
};

// The write settings of stores of reconstructed clips (construct, reconstruct, build-dataset
// and its split): shards of 8 MiB instead of 32, about 18 clips of 240p frame pairs each.
// A clip takes seconds to make, so the faster writes of larger shards buy nothing there, while
// smaller shards keep the writer's two buffers (the one filling, the one being written) near
// 20 MiB instead of 80, which a run then reaches after about 40 clips, not 150; and a killed
// run redoes fewer clips on --resume (those after the last finished shard).
inline WriteOptions clip_store_write_options() {
  WriteOptions w;
  w.shard_bytes = 8u << 20;
  return w;
}

}  // namespace freehoi
