#pragma once
// Image regression metrics: pure functions comparing two guidesim::Image of the same size
// (they throw std::invalid_argument when the sizes differ). Used by `guidesim diff`.
#include <cstddef>  // core/image.h uses size_t without including it
#include <cstdint>

#include "core/image.h"

namespace guidesim {

// The largest absolute difference of any channel of any pixel, 0..255.
int MaxChannelDiff(const Image& a, const Image& b);

// Pixels whose largest channel difference is over `threshold` (0..255).
std::int64_t DifferingPixels(const Image& a, const Image& b, int threshold);

// DifferingPixels / pixel count, in [0, 1]; 0 for empty images.
double DifferingFraction(const Image& a, const Image& b, int threshold);

// Peak signal-to-noise ratio over the RGB channels with an 8-bit peak of 255, in dB:
// 10 log10(255^2 / MSE), MSE the mean squared difference over all 3 * width * height
// samples. +infinity when the images are identical (or empty).
double Psnr(const Image& a, const Image& b);

// A heat map of the differences, the same size as the inputs: black where the pixels are
// equal, otherwise a ramp by the pixel's largest channel difference d (1..255, absolute, so
// maps of different frames compare): blue (d small) -> red (d = 128) -> yellow (d = 255).
Image HeatMap(const Image& a, const Image& b);

// The heat map colour of one largest-channel difference d (0 -> black).
void HeatColor(int d, std::uint8_t rgb[3]);

}  // namespace guidesim
