// Image regression metrics on small synthetic images with known answers.
#include "io/image_diff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace guidesim {
namespace {

Image Gradient(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.Pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 20);
      p[1] = static_cast<std::uint8_t>(y * 30);
      p[2] = static_cast<std::uint8_t>(100 + x + y);
    }
  }
  return im;
}

TEST(image_diff, IdenticalImages) {
  const Image a = Gradient(7, 5), b = a;
  EXPECT_EQ(MaxChannelDiff(a, b), 0);
  EXPECT_EQ(DifferingPixels(a, b, 0), 0);
  EXPECT_EQ(DifferingFraction(a, b, 0), 0.0);
  EXPECT_TRUE(std::isinf(Psnr(a, b)));
  EXPECT_GT(Psnr(a, b), 0.0);
  const Image h = HeatMap(a, b);
  ASSERT_EQ(h.width, 7);
  ASSERT_EQ(h.height, 5);
  for (std::uint8_t v : h.rgb) EXPECT_EQ(v, 0);
}

TEST(image_diff, OnePixelOneChannelBy10) {
  const int w = 7, hgt = 5, n = w * hgt;
  const Image a = Gradient(w, hgt);
  Image b = a;
  b.Pixel(3, 2)[1] = static_cast<std::uint8_t>(b.Pixel(3, 2)[1] + 10);
  EXPECT_EQ(MaxChannelDiff(a, b), 10);
  EXPECT_EQ(MaxChannelDiff(b, a), 10);
  EXPECT_EQ(DifferingPixels(a, b, 0), 1);
  EXPECT_DOUBLE_EQ(DifferingFraction(a, b, 0), 1.0 / n);
  EXPECT_DOUBLE_EQ(DifferingFraction(a, b, 9), 1.0 / n);
  EXPECT_EQ(DifferingFraction(a, b, 10), 0.0);  // "more than N"
  const double expected = 10.0 * std::log10(255.0 * 255.0 / (100.0 / (3.0 * n)));
  EXPECT_DOUBLE_EQ(Psnr(a, b), expected);
  EXPECT_DOUBLE_EQ(Psnr(b, a), expected);

  const Image h = HeatMap(a, b);
  for (int y = 0; y < hgt; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = h.Pixel(x, y);
      const bool black = p[0] == 0 && p[1] == 0 && p[2] == 0;
      EXPECT_EQ(black, !(x == 3 && y == 2)) << x << "," << y;
    }
  }
}

TEST(image_diff, PsnrOfAMaximalDifferenceIsZero) {
  Image a(4, 4), b(4, 4);
  for (auto& v : b.rgb) v = 255;
  EXPECT_EQ(MaxChannelDiff(a, b), 255);
  EXPECT_DOUBLE_EQ(DifferingFraction(a, b, 254), 1.0);
  EXPECT_DOUBLE_EQ(Psnr(a, b), 0.0);
}

TEST(image_diff, HeatRampBlueRedYellow) {
  std::uint8_t c[3];
  HeatColor(0, c);
  EXPECT_EQ(c[0] + c[1] + c[2], 0);
  HeatColor(1, c);  // the smallest difference is visible, and blue
  EXPECT_GT(c[2], 200);
  EXPECT_GT(c[0] + c[1] + c[2], 0);
  HeatColor(128, c);
  EXPECT_EQ(c[0], 255);
  EXPECT_EQ(c[1], 0);
  EXPECT_EQ(c[2], 0);
  HeatColor(255, c);
  EXPECT_EQ(c[0], 255);
  EXPECT_EQ(c[1], 255);
  EXPECT_EQ(c[2], 0);
  for (int d = 1; d < 255; ++d) {  // red never decreases, blue never increases
    std::uint8_t p[3], q[3];
    HeatColor(d, p);
    HeatColor(d + 1, q);
    EXPECT_LE(p[0], q[0]) << d;
    EXPECT_GE(p[2], q[2]) << d;
    EXPECT_LE(p[1], q[1]) << d;
  }
}

TEST(image_diff, SizeMismatchThrows) {
  const Image a(4, 3), b(3, 4);
  EXPECT_THROW(MaxChannelDiff(a, b), std::invalid_argument);
  EXPECT_THROW(DifferingFraction(a, b, 0), std::invalid_argument);
  EXPECT_THROW(Psnr(a, b), std::invalid_argument);
  EXPECT_THROW(HeatMap(a, b), std::invalid_argument);
}

TEST(image_diff, EmptyImages) {
  const Image a, b;
  EXPECT_EQ(MaxChannelDiff(a, b), 0);
  EXPECT_EQ(DifferingFraction(a, b, 0), 0.0);
  EXPECT_TRUE(std::isinf(Psnr(a, b)));
}

}  // namespace
}  // namespace guidesim
