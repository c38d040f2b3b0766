// A 64-bit checksum of bytes at memory speed, for telling whether data changed (a cache key, not
// for security). Four lanes each take every fourth 8-byte word (a multiply, xor and rotate per
// word, each step a bijection of the lane for a fixed word, so changing one word changes its
// lane), then the lanes, the length and the seed are mixed together. Chaining: the checksum of
// one array as the seed of the next.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace rotkit {

namespace checksum_detail {
constexpr std::uint64_t kOdd1 = 0x9E3779B97F4A7C15ull, kOdd2 = 0xD6E8FEB86659FD93ull;
inline std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
inline std::uint64_t step(std::uint64_t lane, std::uint64_t word) {
  return rotl(lane ^ (word * kOdd2), 29) * kOdd1;
}
inline std::uint64_t fmix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}
}  // namespace checksum_detail

inline std::uint64_t checksum64(const void* data, std::size_t n, std::uint64_t seed = 0) {
  using namespace checksum_detail;
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t lane[4] = {seed ^ kOdd1, seed ^ kOdd2, seed + kOdd1, seed - kOdd2};
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32) {
    std::uint64_t w[4];
    std::memcpy(w, p + i, 32);
    for (int k = 0; k < 4; ++k) lane[k] = step(lane[k], w[k]);
  }
  for (int k = 0; i < n; ++k, i += 8) {  // the tail: whole words, the last one zero-padded
    std::uint64_t w = 0;
    std::memcpy(&w, p + i, n - i < 8 ? n - i : 8);
    lane[k] = step(lane[k], w);
  }
  std::uint64_t h = fmix(seed ^ (static_cast<std::uint64_t>(n) * kOdd1));
  for (int k = 0; k < 4; ++k) h = fmix(h ^ rotl(lane[k], 7 * k + 1)) * kOdd2;
  return fmix(h);
}

}  // namespace rotkit
