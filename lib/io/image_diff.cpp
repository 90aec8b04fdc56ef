#include "io/image_diff.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>

namespace guidesim {
namespace {

Status CheckSameSize(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size()) {
    return Status::Error("image sizes differ: " + std::to_string(a.width) + "x" +
                         std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                         std::to_string(b.height));
  }
  return OkStatus();
}

int PixelMaxDiff(const std::uint8_t* p, const std::uint8_t* q) {
  int m = 0;
  for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int{p[c]} - int{q[c]}));
  return m;
}

}  // namespace

Status CompareImages(const Image& a, const Image& b, int threshold, ImageDiff* out) {
  *out = ImageDiff{};
  if (Status s = CheckSameSize(a, b); !s.ok()) return s;
  int max_diff = 0;
  std::uint64_t sum_sq = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const int d = int{a.rgb[i]} - int{b.rgb[i]};
    max_diff = std::max(max_diff, std::abs(d));
    sum_sq += static_cast<std::uint64_t>(d * d);
  }
  std::int64_t differing = 0;
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    if (PixelMaxDiff(&a.rgb[i], &b.rgb[i]) > threshold) ++differing;
  }
  const size_t pixels = a.rgb.size() / 3;
  out->max_channel_diff = max_diff;
  out->differing_pixels = differing;
  out->pixels = static_cast<std::int64_t>(pixels);
  out->differing_fraction =
      pixels == 0 ? 0.0 : static_cast<double>(differing) / static_cast<double>(pixels);
  if (sum_sq != 0) {
    const double mse = static_cast<double>(sum_sq) / static_cast<double>(a.rgb.size());
    out->psnr = 10.0 * std::log10(255.0 * 255.0 / mse);
  }
  return OkStatus();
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

Status HeatMap(const Image& a, const Image& b, Image* out) {
  if (Status s = CheckSameSize(a, b); !s.ok()) return s;
  Image h(a.width, a.height);
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    HeatColor(PixelMaxDiff(&a.rgb[i], &b.rgb[i]), &h.rgb[i]);
  }
  *out = std::move(h);
  return OkStatus();
}

}  // namespace guidesim
