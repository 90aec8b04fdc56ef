#pragma once
// Text labels drawn into frames (render --compare's panel titles): FreeType rasterises the
// DejaVu Sans font (Debian's fonts-dejavu-core), found at run time. FreeType never leaves
// this module.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/status.h"

namespace guidesim {

// Where the font is looked for, in order, after the file named by the environment variable
// GUIDESIM_FONT (when set, it must exist): Debian's and other distributions' DejaVu Sans.
std::vector<std::string> LabelFontCandidates();

// A rectangle of an image, in pixels (x, y: its top-left corner).
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

class LabelFont {
 public:
  // Loads the first candidate font that exists. Errors: none found ("the label font DejaVu
  // Sans was not found (looked for ...): install fonts-dejavu-core, or set GUIDESIM_FONT to
  // a .ttf file"), or FreeType cannot read it.
  static Status Load(std::unique_ptr<LabelFont>* out);
  // Loads `path` (a TrueType or OpenType file).
  static Status LoadFile(const std::string& path, std::unique_ptr<LabelFont>* out);
  ~LabelFont();
  LabelFont(const LabelFont&) = delete;
  LabelFont& operator=(const LabelFont&) = delete;

  const std::string& path() const { return path_; }

  // Draws `text` (UTF-8; characters the font lacks show as its missing glyph) on an opaque
  // box of colour `box` at (x, y) of `image`, glyphs `pixel_height` pixels tall (the em size)
  // in colour `color`, with a margin of pixel_height / 3 around the text; all clipped to the
  // image. Returns the box drawn (clipped). Deterministic: the same inputs give the same
  // pixels (FreeType's grey-scale rasteriser, no hinting differences between runs).
  PixelRect DrawBoxed(Image* image, int x, int y, const std::string& text, int pixel_height,
                      std::array<std::uint8_t, 3> color, std::array<std::uint8_t, 3> box);

 private:
  LabelFont() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace guidesim
