#pragma once
// PNG files through libpng: 8-bit RGB, written atomically.
#include <string>

#include "core/image.h"

namespace guidesim {

struct PngOptions {
  // zlib level 1 with the SUB filter: about 8 ms for a 1280x720 frame here, against 21-36 ms
  // for libpng's default filter heuristic (deps-probe.md), at a size within 2x of the best.
  int compression_level = 1;
};

// Encodes `image` as an RGB PNG into *bytes. Returns an empty string or an error message.
std::string EncodePng(const Image& image, std::string* bytes, const PngOptions& options = {});

// Writes `image` to `path` atomically (temporary file, then rename). Empty string or error.
std::string WritePng(const std::string& path, const Image& image, const PngOptions& options = {});

// Reads an 8-bit (or 16-bit, reduced) RGB, RGBA, grey or palette PNG into RGB.
std::string ReadPng(const std::string& path, Image* image);

}  // namespace guidesim
