#pragma once
// PNG files through libpng: 8-bit RGB, written atomically.
#include <cstdint>
#include <string>

#include "core/image.h"
#include "core/status.h"

namespace guidesim {

// ReadPng refuses a PNG whose header claims more than these, before allocating anything:
// twice the widest frame `render` writes (8192) a side, and as many pixels as its largest
// frame (8192 x 8192: 192 MiB as RGB).
inline constexpr std::uint32_t kMaxPngSide = 16384;
inline constexpr std::uint64_t kMaxPngPixels = std::uint64_t{1} << 26;  // 67,108,864

struct PngOptions {
  // zlib level 1 with no row filter: 7.2 ms for a rendered 1280x720 frame here (122 KB),
  // against 9.0 ms with SUB (123 KB), 9.8 ms with UP (166 KB), 23 ms at level 6 (100 KB) and
  // 21-36 ms with libpng's default filter heuristic (measured when libpng was chosen);
  // tests/bench/bench_png measures levels 1 and 6.
  int compression_level = 1;
};

// Encodes `image` as an RGB PNG into *bytes.
Status EncodePng(const Image& image, std::string* bytes, const PngOptions& options = {});

// Writes `image` to `path` atomically (temporary file, then rename).
Status WritePng(const std::string& path, const Image& image, const PngOptions& options = {});

// Reads an 8-bit (or 16-bit, reduced) RGB, RGBA, grey or palette PNG into RGB. Only a
// regular file is read (a FIFO or a device is refused at once), and only up to kMaxPngSide
// a side and kMaxPngPixels in all.
Status ReadPng(const std::string& path, Image* image);

}  // namespace guidesim
