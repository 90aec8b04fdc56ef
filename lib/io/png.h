#pragma once
// PNG files through libpng: 8-bit RGB, written atomically.
#include <string>

#include "core/image.h"

namespace guidesim {

struct PngOptions {
  // zlib level 1 with no row filter: 7.2 ms for a rendered 1280x720 frame here (122 KB),
  // against 9.0 ms with SUB (123 KB), 9.8 ms with UP (166 KB), 23 ms at level 6 (100 KB) and
  // 21-36 ms with libpng's default filter heuristic (deps-probe.md). See tests/bench/bench_png.
  int compression_level = 1;
};

// Encodes `image` as an RGB PNG into *bytes. Returns an empty string or an error message.
std::string EncodePng(const Image& image, std::string* bytes, const PngOptions& options = {});

// Writes `image` to `path` atomically (temporary file, then rename). Empty string or error.
std::string WritePng(const std::string& path, const Image& image, const PngOptions& options = {});

// Reads an 8-bit (or 16-bit, reduced) RGB, RGBA, grey or palette PNG into RGB.
std::string ReadPng(const std::string& path, Image* image);

}  // namespace guidesim
