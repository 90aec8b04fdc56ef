#pragma once
// Little-endian byte packing for guidesim's binary files (the simulation cache and its
// checkpoints), whatever the host's byte order: every value is written and read one byte at
// a time (no struct dumps), doubles as their IEEE-754 bit patterns (so every value, -0.0,
// infinities and NaN payloads included, reads back bit for bit).
#include <bit>
#include <cstdint>
#include <string>
#include <string_view>

namespace guidesim {

// Appends little-endian values to a string.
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
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void Bool(bool v) { U8(v ? 1 : 0); }
  void Bytes(std::string_view b) { out_->append(b.data(), b.size()); }
  // A u64 length, then the bytes.
  void String(std::string_view s) {
    U64(s.size());
    Bytes(s);
  }

 private:
  std::string* out_;
};

// Reads what ByteWriter wrote, never outside the range. Two styles over one decoder:
//   value = r.U32();  ... if (!r.ok()) — a read past the end returns 0 and makes ok() false
//                                        for good, so one check at the end covers them all;
//   if (!r.U32(&value)) — false (value untouched) when the bytes run out.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  bool ok() const { return ok_; }
  bool AtEnd() const { return pos_ == bytes_.size(); }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }
  void Fail() { ok_ = false; }

  std::uint8_t U8() { return Need(1) ? static_cast<std::uint8_t>(bytes_[pos_++]) : 0; }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Little(4)); }
  std::uint64_t U64() { return Little(8); }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64() { return std::bit_cast<double>(U64()); }
  // A u8 that must be 0 or 1.
  bool Bool() {
    const std::uint8_t v = U8();
    if (v > 1) ok_ = false;
    return v == 1;
  }
  // What ByteWriter::String wrote, of at most max_size bytes.
  std::string String(std::size_t max_size) {
    const std::uint64_t n = U64();
    if (!ok_ || n > max_size || !Need(static_cast<std::size_t>(n))) {
      ok_ = false;
      return {};
    }
    std::string s(bytes_.substr(pos_, static_cast<std::size_t>(n)));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  // A u64 count of items of at least `item_bytes` each: never more than the bytes left could
  // hold, so a corrupted count cannot make the caller allocate gigabytes.
  std::size_t Count(std::size_t item_bytes) {
    const std::uint64_t n = U64();
    if (!ok_ || item_bytes == 0 || n > remaining() / item_bytes) {
      ok_ = false;
      return 0;
    }
    return static_cast<std::size_t>(n);
  }

  bool U8(std::uint8_t* v) { return Into(1, v, [&] { return U8(); }); }
  bool U32(std::uint32_t* v) { return Into(4, v, [&] { return U32(); }); }
  bool U64(std::uint64_t* v) { return Into(8, v, [&] { return U64(); }); }
  bool I32(std::int32_t* v) { return Into(4, v, [&] { return I32(); }); }
  bool I64(std::int64_t* v) { return Into(8, v, [&] { return I64(); }); }
  bool F64(double* v) { return Into(8, v, [&] { return F64(); }); }
  bool Bytes(std::size_t n, std::string_view* v) {
    if (!ok_ || remaining() < n) return false;
    *v = bytes_.substr(pos_, n);
    pos_ += n;
    return true;
  }

 private:
  bool Need(std::size_t n) {
    if (!ok_ || remaining() < n) {
      ok_ = false;
      return false;
    }
    return true;
  }
  std::uint64_t Little(int n) {
    if (!Need(static_cast<std::size_t>(n))) return 0;
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k) {
      v |= std::uint64_t{static_cast<std::uint8_t>(bytes_[pos_++])} << (8 * k);
    }
    return v;
  }
  // The pointer style: reads only when n bytes are there (else leaves *v and ok() alone).
  template <typename T, typename F>
  bool Into(std::size_t n, T* v, F read) {
    if (!ok_ || remaining() < n) return false;
    *v = read();
    return true;
  }

  std::string_view bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace guidesim
