#pragma once
// Little-endian byte packing for the cache file, whatever the host: every value is written
// and read one byte at a time (no struct dumps), doubles as their IEEE-754 bit patterns (so
// -0.0, infinities and every NaN payload round-trip exactly), and the CRC-32 of zlib.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace guidesim::cache_detail {

// CRC-32 (ISO-HDLC, zlib's crc32) of `bytes`, continuing `crc` (0 to start).
std::uint32_t Crc32(std::uint32_t crc, std::string_view bytes);
inline std::uint32_t Crc32(std::uint32_t crc, const void* data, std::size_t n) {
  return Crc32(crc, std::string_view(static_cast<const char*>(data), n));
}

// Appends little-endian values to a string.
class ByteWriter {
 public:
  explicit ByteWriter(std::string* out) : out_(out) {}
  void U8(std::uint8_t v) { out_->push_back(static_cast<char>(v)); }
  void U32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) U8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void U64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) U8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void Bytes(std::string_view b) { out_->append(b.data(), b.size()); }

 private:
  std::string* out_;
};

// Reads little-endian values from a byte range. A read past the end fails (returns false)
// and leaves the value untouched; nothing is ever read outside the range.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }
  bool U8(std::uint8_t* v) {
    if (remaining() < 1) return false;
    *v = static_cast<std::uint8_t>(bytes_[pos_++]);
    return true;
  }
  bool U32(std::uint32_t* v) {
    if (remaining() < 4) return false;
    std::uint32_t r = 0;
    for (int i = 0; i < 4; ++i) {
      r |= std::uint32_t{static_cast<std::uint8_t>(bytes_[pos_ + i])} << (8 * i);
    }
    pos_ += 4;
    *v = r;
    return true;
  }
  bool U64(std::uint64_t* v) {
    if (remaining() < 8) return false;
    std::uint64_t r = 0;
    for (int i = 0; i < 8; ++i) {
      r |= std::uint64_t{static_cast<std::uint8_t>(bytes_[pos_ + i])} << (8 * i);
    }
    pos_ += 8;
    *v = r;
    return true;
  }
  bool I32(std::int32_t* v) {
    std::uint32_t u = 0;
    if (!U32(&u)) return false;
    *v = static_cast<std::int32_t>(u);
    return true;
  }
  bool I64(std::int64_t* v) {
    std::uint64_t u = 0;
    if (!U64(&u)) return false;
    *v = static_cast<std::int64_t>(u);
    return true;
  }
  bool F64(double* v) {
    std::uint64_t u = 0;
    if (!U64(&u)) return false;
    *v = std::bit_cast<double>(u);
    return true;
  }
  bool Bytes(std::size_t n, std::string_view* v) {
    if (remaining() < n) return false;
    *v = bytes_.substr(pos_, n);
    pos_ += n;
    return true;
  }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace guidesim::cache_detail
