#include "io/png.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/atomic_file.h"
#include "core/regular_file.h"
#include "core/status.h"

namespace guidesim {
namespace {

void AppendToString(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void NoFlush(png_structp) {}

void ErrorToMessage(png_structp png, png_const_charp message) {
  auto* error = static_cast<std::string*>(png_get_error_ptr(png));
  if (error) *error = message;
  png_longjmp(png, 1);
}

void IgnoreWarning(png_structp, png_const_charp) {}

}  // namespace

Status EncodePng(const Image& image, std::string* bytes, const PngOptions& options) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    return Status::Error("invalid image");
  }
  bytes->clear();
  bytes->reserve(static_cast<size_t>(image.width) * image.height);
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, ErrorToMessage,
                                            IgnoreWarning);
  if (!png) return Status::Error("out of memory creating PNG writer");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return Status::Error("out of memory creating PNG writer");
  }
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Status::Error("PNG encoding failed: " + error);
  }
  png_set_write_fn(png, bytes, AppendToString, NoFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_set_compression_level(png, options.compression_level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<size_t>(y)] = const_cast<png_bytep>(image.Pixel(0, y));
  }
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return OkStatus();
}

Status WritePng(const std::string& path, const Image& image, const PngOptions& options) {
  std::string bytes;
  if (Status s = EncodePng(image, &bytes, options); !s.ok()) {
    return s.Prefixed("cannot write '" + path + "': ");
  }
  return WriteFileAtomically(path, bytes);
}

Status ReadPng(const std::string& path, Image* image) {
  std::FILE* f = nullptr;
  if (Status s = OpenRegularFile(path, &f); !s.ok()) {
    return s.Prefixed("cannot read '" + path + "': ");
  }
  std::string error;  // libpng's message
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    std::fclose(f);
    return Status::Error("'" + path + "' is not a PNG file");
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, ErrorToMessage,
                                           IgnoreWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    if (png) png_destroy_read_struct(&png, nullptr, nullptr);
    std::fclose(f);
    return Status::Error("out of memory creating PNG reader");
  }
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return Status::Error("cannot read '" + path + "': " + error);
  }
  png_init_io(png, f);
  png_set_sig_bytes(png, 8);
  // libpng's own limit (1,000,000 a side) would let 1,000,000 x 1,000,000 through to the
  // allocation; the check below has the limits and a clearer message.
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  png_read_info(png, info);
  {
    const std::uint64_t w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    std::string why;
    if (w > kMaxPngSide || h > kMaxPngSide) {
      why = "more than the limit of " + std::to_string(kMaxPngSide) + " pixels a side";
    } else if (w * h > kMaxPngPixels) {
      why = std::to_string(w * h) + " pixels, more than the limit of " +
            std::to_string(kMaxPngPixels);
    }
    if (!why.empty()) {
      png_destroy_read_struct(&png, &info, nullptr);
      std::fclose(f);
      return Status::Error("cannot read '" + path + "': its header says " + std::to_string(w) +
                           "x" + std::to_string(h) + " pixels, " + why);
    }
  }
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_palette_to_rgb(png);
  png_set_expand_gray_1_2_4_to_8(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  const int width = static_cast<int>(png_get_image_width(png, info));
  const int height = static_cast<int>(png_get_image_height(png, info));
  if (png_get_rowbytes(png, info) != static_cast<size_t>(width) * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return Status::Error("cannot read '" + path + "': unsupported PNG layout");
  }
  *image = Image(width, height);
  rows.resize(static_cast<size_t>(height));
  for (int y = 0; y < height; ++y) rows[static_cast<size_t>(y)] = image->Pixel(0, y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return OkStatus();
}

}  // namespace guidesim
