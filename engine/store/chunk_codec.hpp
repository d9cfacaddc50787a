// The bytes HDF5's own "shuffle, deflate, fletcher32" filter pipeline would produce for one
// chunk.
// freehoi compresses chunks itself, in parallel and outside HDF5's global lock, and hands them
// to H5Dwrite_chunk (HDF5's filters would run one at a time under that lock).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace freehoi {

// Byte-shuffle (all first bytes of each element, then all second bytes, ...) exactly as
// H5Z_filter_shuffle does; elements are `element_size` bytes; a tail that is not a whole
// element is copied unchanged.
void shuffle_bytes(const std::byte* in, std::size_t n, std::size_t element_size, std::byte* out);

// zlib-format (RFC 1950) deflate at `level`, as H5Z_filter_deflate writes. Returns false when
// the output would not be smaller than the input (the caller then stores the chunk with the
// deflate filter marked as skipped).
bool deflate_bytes(const std::byte* in, std::size_t n, int level, std::vector<std::byte>& out);

// HDF5's Fletcher-32 checksum (H5_checksum_fletcher32: big-endian 16-bit words, sums folded
// every 360 words), and the filter's output: the data followed by the checksum, so that a
// flipped byte in any chunk is an error when read. HDF5 has no public function for it.
std::uint32_t fletcher32(const std::byte* data, std::size_t n);
void append_fletcher32(std::vector<std::byte>& chunk);

}  // namespace freehoi
