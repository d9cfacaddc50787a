#include "engine/store/chunk_codec.hpp"

#include <zlib.h>

#include <cstring>

namespace freehoi {

void shuffle_bytes(const std::byte* in, std::size_t n, std::size_t element_size, std::byte* out) {
  if (element_size <= 1) {
    std::memcpy(out, in, n);
    return;
  }
  const std::size_t elements = n / element_size;
  for (std::size_t b = 0; b < element_size; ++b) {
    std::byte* dst = out + b * elements;
    const std::byte* src = in + b;
    for (std::size_t e = 0; e < elements; ++e) dst[e] = src[e * element_size];
  }
  const std::size_t done = elements * element_size;
  std::memcpy(out + done, in + done, n - done);
}

bool deflate_bytes(const std::byte* in, std::size_t n, int level, std::vector<std::byte>& out) {
  uLongf size = compressBound(static_cast<uLong>(n));
  out.resize(size);
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(in),
                static_cast<uLong>(n), level) != Z_OK ||
      size >= n)
    return false;
  out.resize(size);
  return true;
}

}  // namespace freehoi
