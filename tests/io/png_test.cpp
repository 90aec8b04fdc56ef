#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/png.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

Image Pattern(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.Pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 7 + y);
      p[1] = static_cast<std::uint8_t>(y * 3);
      p[2] = static_cast<std::uint8_t>((x ^ y) & 0xff);
    }
  return img;
}

fs::path TempDir(const char* name) {
  fs::path d = fs::temp_directory_path() / (std::string("guidesim_png_") + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Png, RoundTripIsLossless) {
  const fs::path dir = TempDir("roundtrip");
  const Image a = Pattern(37, 23);
  ASSERT_EQ(WritePng((dir / "a.png").string(), a), "");
  Image b;
  ASSERT_EQ(ReadPng((dir / "a.png").string(), &b), "");
  EXPECT_EQ(b.width, 37);
  EXPECT_EQ(b.height, 23);
  EXPECT_EQ(a.rgb, b.rgb);
  // Only the final file is left: the temporary was renamed.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(Png, EncodingIsDeterministic) {
  const Image a = Pattern(64, 64);
  std::string x, y;
  ASSERT_EQ(EncodePng(a, &x), "");
  ASSERT_EQ(EncodePng(a, &y), "");
  EXPECT_EQ(x, y);
  EXPECT_EQ(x.substr(1, 3), "PNG");
}

TEST(Png, UnwritableFolderIsAClearErrorAndLeavesNothing) {
  const std::string e = WritePng("/nonexistent-guidesim-dir/a.png", Pattern(4, 4));
  EXPECT_NE(e.find("cannot write '/nonexistent-guidesim-dir/a.png'"), std::string::npos) << e;
}

TEST(Png, ReadingGarbageFails) {
  const fs::path dir = TempDir("garbage");
  std::ofstream(dir / "bad.png") << "not a png at all";
  Image img;
  EXPECT_NE(ReadPng((dir / "bad.png").string(), &img).find("not a PNG"), std::string::npos);
  EXPECT_NE(ReadPng((dir / "missing.png").string(), &img).find("cannot read"), std::string::npos);
}

// A truncated PNG (an interrupted writer without atomic rename) is detected on read.
TEST(Png, TruncatedFileIsDetected) {
  const fs::path dir = TempDir("truncated");
  std::string bytes;
  ASSERT_EQ(EncodePng(Pattern(64, 64), &bytes), "");
  std::ofstream(dir / "t.png", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  Image img;
  EXPECT_NE(ReadPng((dir / "t.png").string(), &img), "");
}

}  // namespace
}  // namespace guidesim
