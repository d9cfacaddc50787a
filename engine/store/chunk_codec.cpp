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

std::uint32_t fletcher32(const std::byte* data, std::size_t n) {
  const auto* d = reinterpret_cast<const std::uint8_t*>(data);
  std::size_t words = n / 2;
  std::uint32_t sum1 = 0, sum2 = 0;
  while (words) {
    std::size_t block = words > 360 ? 360 : words;
    words -= block;
    do {
      sum1 += static_cast<std::uint32_t>((d[0] << 8) | d[1]);
      d += 2;
      sum2 += sum1;
    } while (--block);
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  if (n % 2) {
    sum1 += static_cast<std::uint32_t>(d[0] << 8);
    sum2 += sum1;
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  sum1 = (sum1 & 0xffff) + (sum1 >> 16);
  sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  return (sum2 << 16) | sum1;
}

void append_fletcher32(std::vector<std::byte>& chunk) {
  const std::uint32_t c = fletcher32(chunk.data(), chunk.size());
  // UINT32ENCODE in H5Zfletcher32.c: least significant byte first.
  for (int k = 0; k < 4; ++k) chunk.push_back(static_cast<std::byte>((c >> (8 * k)) & 0xff));
}

}  // namespace freehoi
