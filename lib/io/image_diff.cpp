#include "io/image_diff.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace guidesim {
namespace {

void RequireSameSize(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size()) {
    throw std::invalid_argument("image sizes differ: " + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + " vs " + std::to_string(b.width) +
                                "x" + std::to_string(b.height));
  }
}

int PixelMaxDiff(const std::uint8_t* p, const std::uint8_t* q) {
  int m = 0;
  for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int{p[c]} - int{q[c]}));
  return m;
}

}  // namespace

int MaxChannelDiff(const Image& a, const Image& b) {
  RequireSameSize(a, b);
  int m = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    m = std::max(m, std::abs(int{a.rgb[i]} - int{b.rgb[i]}));
  }
  return m;
}

std::int64_t DifferingPixels(const Image& a, const Image& b, int threshold) {
  RequireSameSize(a, b);
  std::int64_t n = 0;
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    if (PixelMaxDiff(&a.rgb[i], &b.rgb[i]) > threshold) ++n;
  }
  return n;
}

double DifferingFraction(const Image& a, const Image& b, int threshold) {
  const std::int64_t n = DifferingPixels(a, b, threshold);
  const size_t pixels = a.rgb.size() / 3;
  return pixels == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(pixels);
}

double Psnr(const Image& a, const Image& b) {
  RequireSameSize(a, b);
  std::uint64_t sum_sq = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const int d = int{a.rgb[i]} - int{b.rgb[i]};
    sum_sq += static_cast<std::uint64_t>(d * d);
  }
  if (sum_sq == 0) return std::numeric_limits<double>::infinity();
  const double mse = static_cast<double>(sum_sq) / static_cast<double>(a.rgb.size());
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

void HeatColor(int d, std::uint8_t rgb[3]) {
  d = std::clamp(d, 0, 255);
  if (d == 0) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  const double t = d / 255.0;
  double r, g, bl;
  if (t <= 128.0 / 255.0) {  // blue -> red
    const double s = t / (128.0 / 255.0);
    r = 255.0 * s, g = 0.0, bl = 255.0 * (1.0 - s);
  } else {  // red -> yellow
    const double s = (t - 128.0 / 255.0) / (127.0 / 255.0);
    r = 255.0, g = 255.0 * s, bl = 0.0;
  }
  rgb[0] = static_cast<std::uint8_t>(std::lround(r));
  rgb[1] = static_cast<std::uint8_t>(std::lround(g));
  rgb[2] = static_cast<std::uint8_t>(std::lround(bl));
  // The smallest differences must never round to black, which means "equal".
  if (rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 0) rgb[2] = 1;
}

Image HeatMap(const Image& a, const Image& b) {
  RequireSameSize(a, b);
  Image h(a.width, a.height);
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    HeatColor(PixelMaxDiff(&a.rgb[i], &b.rgb[i]), &h.rgb[i]);
  }
  return h;
}

}  // namespace guidesim
