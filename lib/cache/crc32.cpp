#include "cache/crc32.h"

#include <zlib.h>

#include <algorithm>

namespace guidesim::cache_detail {

std::uint32_t Crc32(std::uint32_t crc, std::string_view bytes) {
  uLong c = crc;
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t n = bytes.size();
  while (n > 0) {  // crc32 takes a uInt length: feed it in chunks of at most 1 GiB
    const std::size_t chunk = std::min<std::size_t>(n, std::size_t{1} << 30);
    c = ::crc32(c, p, static_cast<uInt>(chunk));
    p += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(c);
}

}  // namespace guidesim::cache_detail
