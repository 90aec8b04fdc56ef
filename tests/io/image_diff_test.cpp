// Image regression metrics on small synthetic images with known answers.
#include "io/image_diff.h"

#include <gtest/gtest.h>

#include <cmath>

namespace guidesim {
namespace {

// CompareImages of same-size images (the test fails if it does not succeed).
ImageDiff Diff(const Image& a, const Image& b, int threshold = 0) {
  ImageDiff d;
  const Status s = CompareImages(a, b, threshold, &d);
  EXPECT_TRUE(s.ok()) << s.message();
  return d;
}

Image Heat(const Image& a, const Image& b) {
  Image h;
  const Status s = HeatMap(a, b, &h);
  EXPECT_TRUE(s.ok()) << s.message();
  return h;
}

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
  EXPECT_EQ(Diff(a, b).max_channel_diff, 0);
  EXPECT_EQ(Diff(a, b, 0).differing_pixels, 0);
  EXPECT_EQ(Diff(a, b, 0).differing_fraction, 0.0);
  EXPECT_TRUE(std::isinf(Diff(a, b).psnr));
  EXPECT_GT(Diff(a, b).psnr, 0.0);
  const Image h = Heat(a, b);
  ASSERT_EQ(h.width, 7);
  ASSERT_EQ(h.height, 5);
  for (std::uint8_t v : h.rgb) EXPECT_EQ(v, 0);
}

TEST(image_diff, OnePixelOneChannelBy10) {
  const int w = 7, hgt = 5, n = w * hgt;
  const Image a = Gradient(w, hgt);
  Image b = a;
  b.Pixel(3, 2)[1] = static_cast<std::uint8_t>(b.Pixel(3, 2)[1] + 10);
  EXPECT_EQ(Diff(a, b).max_channel_diff, 10);
  EXPECT_EQ(Diff(b, a).max_channel_diff, 10);
  EXPECT_EQ(Diff(a, b, 0).differing_pixels, 1);
  EXPECT_DOUBLE_EQ(Diff(a, b, 0).differing_fraction, 1.0 / n);
  EXPECT_DOUBLE_EQ(Diff(a, b, 9).differing_fraction, 1.0 / n);
  EXPECT_EQ(Diff(a, b, 10).differing_fraction, 0.0);  // "more than N"
  const double expected = 10.0 * std::log10(255.0 * 255.0 / (100.0 / (3.0 * n)));
  EXPECT_DOUBLE_EQ(Diff(a, b).psnr, expected);
  EXPECT_DOUBLE_EQ(Diff(b, a).psnr, expected);

  const Image h = Heat(a, b);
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
  EXPECT_EQ(Diff(a, b).max_channel_diff, 255);
  EXPECT_DOUBLE_EQ(Diff(a, b, 254).differing_fraction, 1.0);
  EXPECT_DOUBLE_EQ(Diff(a, b).psnr, 0.0);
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

TEST(image_diff, SizeMismatchIsAnError) {
  const Image a(4, 3), b(3, 4);
  ImageDiff d;
  d.max_channel_diff = 7;  // reset by the call
  const Status s = CompareImages(a, b, 0, &d);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "image sizes differ: 4x3 vs 3x4");
  EXPECT_EQ(d.max_channel_diff, 0);
  Image h(2, 2);
  EXPECT_EQ(HeatMap(a, b, &h).message(), "image sizes differ: 4x3 vs 3x4");
  EXPECT_EQ(h.width, 2) << "*out untouched on an error";
  // Same pixel count, other shape: still a mismatch.
  EXPECT_EQ(CompareImages(Image(6, 2), Image(4, 3), 0, &d).message(),
            "image sizes differ: 6x2 vs 4x3");
}

TEST(image_diff, EmptyImages) {
  const Image a, b;
  EXPECT_EQ(Diff(a, b).max_channel_diff, 0);
  EXPECT_EQ(Diff(a, b, 0).differing_fraction, 0.0);
  EXPECT_EQ(Diff(a, b).pixels, 0);
  EXPECT_TRUE(std::isinf(Diff(a, b).psnr));
}

}  // namespace
}  // namespace guidesim
