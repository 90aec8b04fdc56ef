#pragma once
// Little-endian byte packing for guidesim's binary files (the simulation cache), whatever the
// host's byte order: integers byte by byte, doubles as their IEEE-754 bit patterns (so every
// value, NaN payloads and -0 included, reads back bit for bit).
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace guidesim {

class ByteWriter {
 public:
  explicit ByteWriter(std::string* out) : out_(out) {}
  void U8(std::uint8_t v) { out_->push_back(static_cast<char>(v)); }
  void U32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) U8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void U64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) U8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void Bool(bool v) { U8(v ? 1 : 0); }
  void String(std::string_view s) {
    U64(s.size());
    out_->append(s.data(), s.size());
  }

 private:
  std::string* out_;
};

// Reads what ByteWriter wrote. Every read past the end fails (and so do all later ones):
// check ok() once at the end.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  bool ok() const { return ok_; }
  bool AtEnd() const { return pos_ == bytes_.size(); }
  size_t Remaining() const { return bytes_.size() - pos_; }
  std::uint8_t U8() {
    if (!Need(1)) return 0;
    return static_cast<std::uint8_t>(bytes_[pos_++]);
  }
  std::uint32_t U32() {
    std::uint32_t v = 0;
    if (!Need(4)) return 0;
    for (int k = 0; k < 4; ++k) v |= std::uint32_t{static_cast<std::uint8_t>(bytes_[pos_++])} << (8 * k);
    return v;
  }
  std::uint64_t U64() {
    std::uint64_t v = 0;
    if (!Need(8)) return 0;
    for (int k = 0; k < 8; ++k) v |= std::uint64_t{static_cast<std::uint8_t>(bytes_[pos_++])} << (8 * k);
    return v;
  }
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64() { return std::bit_cast<double>(U64()); }
  bool Bool() {
    const std::uint8_t v = U8();
    if (v > 1) ok_ = false;
    return v == 1;
  }
  // A string of at most max_size bytes.
  std::string String(size_t max_size) {
    const std::uint64_t n = U64();
    if (!ok_ || n > max_size || !Need(static_cast<size_t>(n))) {
      ok_ = false;
      return {};
    }
    std::string s(bytes_.substr(pos_, static_cast<size_t>(n)));
    pos_ += static_cast<size_t>(n);
    return s;
  }
  // A count of items of at least `item_bytes` each: never more than the bytes left could
  // hold, so a corrupted count cannot make the caller allocate gigabytes.
  size_t Count(size_t item_bytes) {
    const std::uint64_t n = U64();
    if (!ok_ || item_bytes == 0 || n > Remaining() / item_bytes) {
      ok_ = false;
      return 0;
    }
    return static_cast<size_t>(n);
  }
  void Fail() { ok_ = false; }

 private:
  bool Need(size_t n) {
    if (!ok_ || bytes_.size() - pos_ < n) {
      ok_ = false;
      return false;
    }
    return true;
  }
  std::string_view bytes_;
  size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace guidesim
