#pragma once
// Tolerant image comparison for rendering regressions (after pbrt's `imgtool diff`): the
// largest channel difference and the fraction of pixels with any channel off by more than
// a threshold.
#include <algorithm>
#include <cstdlib>
#include <string>

#include "core/image.h"

namespace guidesim::testing {

struct ImageDiff {
  bool same_size = false;
  int max_channel_diff = 0;       // 0..255
  double fraction_over = 0;       // of pixels with a channel diff > threshold
  std::string ToString() const {
    if (!same_size) return "images differ in size";
    return "max channel diff " + std::to_string(max_channel_diff) + ", " +
           std::to_string(100.0 * fraction_over) + "% of pixels over the threshold";
  }
};

inline ImageDiff CompareImages(const Image& a, const Image& b, int threshold) {
  ImageDiff diff;
  diff.same_size = a.width == b.width && a.height == b.height &&
                   a.rgb.size() == b.rgb.size();
  if (!diff.same_size) return diff;
  size_t over = 0;
  const size_t pixels = static_cast<size_t>(a.width) * a.height;
  for (size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(a.rgb[3 * p + c] - b.rgb[3 * p + c]));
    diff.max_channel_diff = std::max(diff.max_channel_diff, worst);
    if (worst > threshold) ++over;
  }
  diff.fraction_over = pixels == 0 ? 0.0 : static_cast<double>(over) / static_cast<double>(pixels);
  return diff;
}

}  // namespace guidesim::testing
