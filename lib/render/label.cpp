// FreeType: the whole of it in guidesim is here.
#include "render/label.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace guidesim {

struct LabelFont::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

namespace {

// The next code point of UTF-8 `s` at *i (advanced); U+FFFD for a malformed sequence.
std::uint32_t NextCodePoint(const std::string& s, size_t* i) {
  const auto c = static_cast<unsigned char>(s[(*i)++]);
  if (c < 0x80) return c;
  int extra = c >= 0xf0 ? 3 : c >= 0xe0 ? 2 : c >= 0xc0 ? 1 : -1;
  if (extra < 0) return 0xfffd;
  std::uint32_t cp = c & (0x3f >> extra);
  for (; extra > 0; --extra) {
    if (*i >= s.size() || (static_cast<unsigned char>(s[*i]) & 0xc0) != 0x80) return 0xfffd;
    cp = (cp << 6) | (static_cast<unsigned char>(s[(*i)++]) & 0x3f);
  }
  return cp;
}

}  // namespace

std::vector<std::string> LabelFontCandidates() {
  return {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",  // Debian, Ubuntu
          "/usr/share/fonts/dejavu/DejaVuSans.ttf",           // Fedora
          "/usr/share/fonts/TTF/DejaVuSans.ttf",              // Arch
          "/usr/local/share/fonts/DejaVuSans.ttf"};
}

LabelFont::~LabelFont() = default;

Status LabelFont::LoadFile(const std::string& path, std::unique_ptr<LabelFont>* out) {
  std::unique_ptr<LabelFont> font(new LabelFont());
  font->impl_ = std::make_unique<Impl>();
  font->path_ = path;
  if (FT_Init_FreeType(&font->impl_->library) != 0) {
    return Status::Error("cannot start the FreeType library");
  }
  if (const FT_Error e = FT_New_Face(font->impl_->library, path.c_str(), 0, &font->impl_->face);
      e != 0) {
    return Status::Error("cannot read the label font '" + path + "' (FreeType error " +
                         std::to_string(e) + ")");
  }
  *out = std::move(font);
  return OkStatus();
}

Status LabelFont::Load(std::unique_ptr<LabelFont>* out) {
  std::error_code ec;
  if (const char* env = std::getenv("GUIDESIM_FONT"); env && *env) {
    if (!std::filesystem::is_regular_file(env, ec)) {
      return Status::Error(std::string("GUIDESIM_FONT names '") + env +
                           "', which is not a font file");
    }
    return LoadFile(env, out);
  }
  std::string looked;
  for (const std::string& p : LabelFontCandidates()) {
    if (std::filesystem::is_regular_file(p, ec)) return LoadFile(p, out);
    looked += (looked.empty() ? "" : ", ") + p;
  }
  return Status::Error("the label font DejaVu Sans was not found (looked for " + looked +
                       "): install fonts-dejavu-core (scripts/install-deps.sh), or set "
                       "GUIDESIM_FONT to a .ttf file");
}

PixelRect LabelFont::DrawBoxed(Image* image, int x, int y, const std::string& text,
                               int pixel_height, std::array<std::uint8_t, 3> color,
                               std::array<std::uint8_t, 3> box) {
  FT_Face face = impl_->face;
  pixel_height = std::max(4, pixel_height);
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_height));
  const int margin = std::max(1, pixel_height / 3);
  const int ascender = static_cast<int>(face->size->metrics.ascender >> 6);
  const int descender = static_cast<int>(-(face->size->metrics.descender >> 6));
  // Width of the text: the advances.
  std::vector<std::uint32_t> cps;
  for (size_t i = 0; i < text.size();) cps.push_back(NextCodePoint(text, &i));
  int width = 0;
  for (const std::uint32_t cp : cps) {
    if (FT_Load_Char(face, cp, FT_LOAD_DEFAULT) == 0) {
      width += static_cast<int>(face->glyph->advance.x >> 6);
    }
  }
  PixelRect r{x, y, width + 2 * margin, ascender + descender + 2 * margin};
  // The box, clipped.
  const int x0 = std::max(0, r.x), y0 = std::max(0, r.y);
  const int x1 = std::min(image->width, r.x + r.width), y1 = std::min(image->height, r.y + r.height);
  for (int py = y0; py < y1; ++py) {
    for (int px = x0; px < x1; ++px) {
      std::uint8_t* p = image->Pixel(px, py);
      p[0] = box[0];
      p[1] = box[1];
      p[2] = box[2];
    }
  }
  // The glyphs, blended by coverage over the box, clipped to it.
  int pen = x + margin;
  const int baseline = y + margin + ascender;
  for (const std::uint32_t cp : cps) {
    if (FT_Load_Char(face, cp, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot g = face->glyph;
    const FT_Bitmap& bm = g->bitmap;
    for (unsigned row = 0; row < bm.rows; ++row) {
      const int py = baseline - g->bitmap_top + static_cast<int>(row);
      if (py < y0 || py >= y1) continue;
      for (unsigned col = 0; col < bm.width; ++col) {
        const int px = pen + g->bitmap_left + static_cast<int>(col);
        if (px < x0 || px >= x1) continue;
        const unsigned a = bm.buffer[static_cast<long>(row) * bm.pitch + col];
        if (a == 0) continue;
        std::uint8_t* p = image->Pixel(px, py);
        for (int c = 0; c < 3; ++c) {
          p[c] = static_cast<std::uint8_t>((color[static_cast<size_t>(c)] * a + p[c] * (255 - a) + 127) / 255);
        }
      }
    }
    pen += static_cast<int>(g->advance.x >> 6);
  }
  r.x = x0;
  r.y = y0;
  r.width = std::max(0, x1 - x0);
  r.height = std::max(0, y1 - y0);
  return r;
}

}  // namespace guidesim
