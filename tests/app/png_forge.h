#pragma once
// Forged PNG files for the reader's limits: a valid signature and IHDR (with a correct CRC)
// claiming any size, then a tiny IDAT and IEND, so only the header is believable.
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace guidesim::test {

inline std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (const char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

inline void PutU32(std::string* s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s->push_back(static_cast<char>((v >> shift) & 0xff));
}

inline void PutChunk(std::string* s, const std::string& type, const std::string& data,
                     bool good_crc = true) {
  PutU32(s, static_cast<std::uint32_t>(data.size()));
  const std::string body = type + data;
  *s += body;
  PutU32(s, Crc32(body) ^ (good_crc ? 0u : 1u));
}

// An 8-bit RGB PNG whose IHDR says width x height.
inline std::string ForgedPng(std::uint32_t width, std::uint32_t height, bool good_crc = true) {
  std::string s = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  PutU32(&ihdr, width);
  PutU32(&ihdr, height);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // depth 8, RGB, deflate, no filter, no interlace
  PutChunk(&s, "IHDR", ihdr, good_crc);
  PutChunk(&s, "IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8));  // empty zlib stream
  PutChunk(&s, "IEND", "");
  return s;
}

inline void WriteForgedPng(const std::filesystem::path& p, std::uint32_t width,
                           std::uint32_t height, bool good_crc = true) {
  const std::string bytes = ForgedPng(width, height, good_crc);
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace guidesim::test
