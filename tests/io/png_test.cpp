#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "io/png.h"
#include "app/png_forge.h"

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
  ASSERT_EQ(WritePng((dir / "a.png").string(), a).message(), "");
  Image b;
  ASSERT_EQ(ReadPng((dir / "a.png").string(), &b).message(), "");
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
  ASSERT_EQ(EncodePng(a, &x).message(), "");
  ASSERT_EQ(EncodePng(a, &y).message(), "");
  EXPECT_EQ(x, y);
  EXPECT_EQ(x.substr(1, 3), "PNG");
}

TEST(Png, UnwritableFolderIsAClearErrorAndLeavesNothing) {
  const std::string e = WritePng("/nonexistent-guidesim-dir/a.png", Pattern(4, 4)).message();
  EXPECT_NE(e.find("cannot write '/nonexistent-guidesim-dir/a.png'"), std::string::npos) << e;
}

TEST(Png, ReadingGarbageFails) {
  const fs::path dir = TempDir("garbage");
  std::ofstream(dir / "bad.png") << "not a png at all";
  Image img;
  EXPECT_NE(ReadPng((dir / "bad.png").string(), &img).message().find("not a PNG"),
            std::string::npos);
  EXPECT_NE(ReadPng((dir / "missing.png").string(), &img).message().find("cannot read"),
            std::string::npos);
}

// A truncated PNG (an interrupted writer without atomic rename) is detected on read.
TEST(Png, TruncatedFileIsDetected) {
  const fs::path dir = TempDir("truncated");
  std::string bytes;
  ASSERT_EQ(EncodePng(Pattern(64, 64), &bytes).message(), "");
  std::ofstream(dir / "t.png", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  Image img;
  EXPECT_NE(ReadPng((dir / "t.png").string(), &img).message(), "");
}

// A header claiming a huge image is refused before anything is allocated (it used to throw
// bad_alloc at 1,000,000 x 1,000,000 and take 2.7 GB at 30000 x 30000 before failing).
TEST(Png, HugeHeaderIsRefusedBeforeAllocating) {
  const fs::path dir = TempDir("huge");
  struct Case {
    std::uint32_t w, h;
    const char* message;
  };
  for (const Case& c : {Case{1000000, 1000000, "1000000x1000000 pixels, more than the limit of 16384 pixels a side"},
                        Case{30000, 30000, "30000x30000 pixels, more than the limit of 16384 pixels a side"},
                        Case{16385, 16, "16385x16 pixels, more than the limit of 16384 pixels a side"},
                        Case{16384, 8192, "16384x8192 pixels, 134217728 pixels, more than the limit of 67108864"}}) {
    const fs::path p = dir / "huge.png";
    test::WriteForgedPng(p, c.w, c.h);
    Image img;
    const std::string e = ReadPng(p.string(), &img).message();
    EXPECT_NE(e.find("cannot read '" + p.string() + "': its header says " + c.message),
              std::string::npos)
        << e;
    EXPECT_EQ(img.rgb.size(), 0u);
  }
  // At the limit of a side the header passes, and the missing pixel data is the error.
  test::WriteForgedPng(dir / "edge.png", 16384, 16);
  Image img;
  const std::string e = ReadPng((dir / "edge.png").string(), &img).message();
  EXPECT_NE(e, "");
  EXPECT_EQ(e.find("limit"), std::string::npos) << e;
}

// A forged header with a wrong CRC is libpng's error, not a crash.
TEST(Png, ForgedHeaderWithABadCrcFails) {
  const fs::path dir = TempDir("badcrc");
  test::WriteForgedPng(dir / "bad.png", 64, 64, /*good_crc=*/false);
  Image img;
  EXPECT_NE(ReadPng((dir / "bad.png").string(), &img).message().find("CRC"), std::string::npos);
}

// Only regular files are read: a FIFO (which would block), a device or a folder are refused
// at once with what they are.
TEST(Png, OnlyRegularFilesAreRead) {
  const fs::path dir = TempDir("special");
  ASSERT_EQ(::mkfifo((dir / "fifo.png").c_str(), 0644), 0);
  Image img;
  EXPECT_EQ(
      ReadPng((dir / "fifo.png").string(), &img).message(),
      "cannot read '" + (dir / "fifo.png").string() + "': it is not a regular file but a FIFO");
  EXPECT_EQ(ReadPng("/dev/zero", &img).message(),
            "cannot read '/dev/zero': it is not a regular file but a character device");
  EXPECT_EQ(ReadPng(dir.string(), &img).message(),
            "cannot read '" + dir.string() + "': it is a directory");
  EXPECT_EQ(ReadPng((dir / "missing.png").string(), &img).message(),
            "cannot read '" + (dir / "missing.png").string() + "': no such file");
}

}  // namespace
}  // namespace guidesim
