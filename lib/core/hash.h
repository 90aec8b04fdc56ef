#pragma once
// FNV-1a, 64 bits: a stable hash of bytes across runs, machines and builds (not
// cryptographic): scene hashes, frame state hashes, the determinism check.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace guidesim {

inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;

inline std::uint64_t Fnv1a64(const void* data, size_t size, std::uint64_t seed = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = seed;
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

// 16 lower-case hex digits.
inline std::string HashHex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace guidesim
