#pragma once
// Image regression metrics: pure functions comparing two guidesim::Image of the same size
// (an error Status when the sizes differ). Used by `guidesim diff`.
#include <cstddef>  // core/image.h uses size_t without including it
#include <cstdint>
#include <limits>

#include "core/image.h"
#include "core/status.h"

namespace guidesim {

// What CompareImages measures.
struct ImageDiff {
  // The largest absolute difference of any channel of any pixel, 0..255.
  int max_channel_diff = 0;
  // Pixels whose largest channel difference is over the threshold (0..255), of `pixels`.
  std::int64_t differing_pixels = 0;
  std::int64_t pixels = 0;
  // differing_pixels / pixels, in [0, 1]; 0 for empty images.
  double differing_fraction = 0;
  // Peak signal-to-noise ratio over the RGB channels with an 8-bit peak of 255, in dB:
  // 10 log10(255^2 / MSE), MSE the mean squared difference over all 3 * width * height
  // samples. +infinity when the images are identical (or empty).
  double psnr = std::numeric_limits<double>::infinity();
};

// Measures the differences of `a` and `b`, with `threshold` for differing_pixels. An error
// ("image sizes differ: 4x3 vs 3x4") when their sizes differ.
Status CompareImages(const Image& a, const Image& b, int threshold, ImageDiff* out);

// A heat map of the differences, the same size as the inputs: black where the pixels are
// equal, otherwise a ramp by the pixel's largest channel difference d (1..255, absolute, so
// maps of different frames compare): blue (d small) -> red (d = 128) -> yellow (d = 255).
// An error, as CompareImages, when the sizes differ.
Status HeatMap(const Image& a, const Image& b, Image* out);

// The heat map colour of one largest-channel difference d (0 -> black).
void HeatColor(int d, std::uint8_t rgb[3]);

}  // namespace guidesim
