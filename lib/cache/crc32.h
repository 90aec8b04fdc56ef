#pragma once
// The cache file's checksum, CRC-32 of zlib, and the little-endian byte packing of
// core/bytes.h (doubles as their bit patterns: -0.0, infinities and NaN payloads round-trip).
#include <cstdint>
#include <string_view>

#include "core/bytes.h"

namespace guidesim::cache_detail {

// CRC-32 (ISO-HDLC, zlib's crc32) of `bytes`, continuing `crc` (0 to start).
std::uint32_t Crc32(std::uint32_t crc, std::string_view bytes);
inline std::uint32_t Crc32(std::uint32_t crc, const void* data, std::size_t n) {
  return Crc32(crc, std::string_view(static_cast<const char*>(data), n));
}

// The byte packing is core's (one for every binary file of guidesim).
using guidesim::ByteReader;
using guidesim::ByteWriter;

}  // namespace guidesim::cache_detail
