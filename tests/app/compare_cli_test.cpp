// `guidesim render SCENE --compare timed` (shot/compare.h) on the shipped scenes it is made
// for, the bird with balls and Simply Implicit: frames of two panels (2 W x H), each labelled,
// showing different motions once the guided and the timed drive part; and its usage errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "app/run_guidesim.h"
#include "core/image.h"
#include "io/png.h"
#include "sanitized.h"
#include "shot/compare.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

using test::Guidesim;
using test::ShellQuote;
using test::Slurp;

const std::string kScenes = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/";
constexpr int kW = 160, kH = 90;

// Pixels of the panel starting at x0 whose colour is `rgb` (within tol per channel), in the
// rectangle [x0 + x, x0 + x + w) x [y, y + h).
int CountColour(const Image& im, int x0, int x, int y, int w, int h, const std::uint8_t rgb[3],
                int tol) {
  int n = 0;
  for (int py = y; py < y + h; ++py) {
    for (int px = x0 + x; px < x0 + x + w; ++px) {
      const std::uint8_t* p = im.Pixel(px, py);
      if (std::abs(p[0] - rgb[0]) <= tol && std::abs(p[1] - rgb[1]) <= tol &&
          std::abs(p[2] - rgb[2]) <= tol) {
        ++n;
      }
    }
  }
  return n;
}

// Pixels below the label boxes that differ between the two panels by more than 30 in a
// channel.
int PanelDifference(const Image& im) {
  int n = 0;
  for (int y = kH / 3; y < kH; ++y) {
    for (int x = 2; x < kW - 2; ++x) {
      const std::uint8_t* a = im.Pixel(x, y);
      const std::uint8_t* b = im.Pixel(kW + x, y);
      if (std::abs(a[0] - b[0]) > 30 || std::abs(a[1] - b[1]) > 30 || std::abs(a[2] - b[2]) > 30) ++n;
    }
  }
  return n;
}

// Checks the frame's size and labels; returns PanelDifference (-1 if unreadable).
int CheckFrame(const std::filesystem::path& png) {
  Image im;
  if (!ReadPng(png.string(), &im).ok()) {
    ADD_FAILURE() << png << " is not a PNG";
    return -1;
  }
  EXPECT_EQ(im.width, 2 * kW) << png;  // two panels of the asked size, side by side
  EXPECT_EQ(im.height, kH) << png;
  if (im.width != 2 * kW || im.height != kH) return -1;
  // The label box at each panel's top-left corner: its colour, and text of the label
  // colour inside it (anti-aliased: near white).
  const int px = std::max(kMinLabelPixels, kH / kLabelHeightDivisor);
  for (int panel = 0; panel < 2; ++panel) {
    const int x0 = panel * kW;
    EXPECT_GT(CountColour(im, x0, px / 2, px / 2, kW / 2, px, kLabelBoxColor, 0), 50)
        << png << " panel " << panel << ": no label box";
    EXPECT_GT(CountColour(im, x0, px / 2, px / 2, kW / 2, px, kLabelColor, 40), 10)
        << png << " panel " << panel << ": no label text";
  }
  return PanelDifference(im);
}

// Each test's scratch folder dir_, removed after it.
class CompareCli : public test::TempDirTest {};

// The bird: the first ball hits it at about 1.75 s. Frame 0: both shots at the start, the
// panels alike below the labels; frames 58 to 60 (about 2 s): the timed bird, knocked, is
// behind the guided one.
TEST_F(CompareCli, BirdTwoLabelledPanelsThatPart) {
  const auto& dir = dir_;
  const test::CmdResult r =
      Guidesim("render " + ShellQuote(kScenes + "bird/balls.yaml") +
               " --compare timed -q --width 160 --height 90 --samples 1 --frames 0:60 -o " +
               ShellQuote(dir.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  // The travel times found on the guided shot are reported.
  EXPECT_NE(r.err.find("timed targets: 'body' translation: T = 5.28 s"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("'right_wing' rotation (loop, one lap): T = "), std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "manifest.json"));
  EXPECT_EQ(CheckFrame(dir / "frame_00000.png"), 0);
  for (const char* f : {"frame_00058.png", "frame_00059.png", "frame_00060.png"}) {
    EXPECT_GT(CheckFrame(dir / f), 20) << f << ": the guided and the timed panel look alike";
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_00061.png"));
  EXPECT_NE(Slurp(dir / "manifest.json").find("\"width\": 320"), std::string::npos)
      << Slurp(dir / "manifest.json");
}

// Simply Implicit: the ball knocks the soft bodies off the plank; at 5 s the timed ball lags
// the guided one and the knocked bodies lie elsewhere.
TEST_F(CompareCli, SimplyImplicitTwoLabelledPanelsThatPart) {
  if (test::kSanitized) {
    GTEST_SKIP() << "the Release stage runs it; under the sanitizers the comparison's panels "
                    "and labels are drawn by the other CompareCli tests";
  }
  const auto& dir = dir_;
  const test::CmdResult r =
      Guidesim("render " + ShellQuote(kScenes + "simply_implicit.yaml") +
               " --compare timed -q --width 160 --height 90 --samples 1 --frames 150:151 -o " +
               ShellQuote(dir.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("timed targets: 'ball' translation: T = "), std::string::npos) << r.err;
  for (const char* f : {"frame_00150.png", "frame_00151.png"}) {
    EXPECT_GT(CheckFrame(dir / f), 20) << f << ": the guided and the timed panel look alike";
  }
}

// Usage errors: exit 2, the message, nothing written.
TEST_F(CompareCli, UsageErrors) {
  const auto& dir = dir_;
  const std::string scene = ShellQuote(kScenes + "bird/balls.yaml");
  const std::string out = " -o " + ShellQuote((dir / "out").string());
  struct Case {
    std::string args, message;
  } cases[] = {
      {"--compare keyframes", "guidesim render: error: --compare: expected one of: timed; got "
                              "'keyframes'\n"},
      {"--compare timed --cache c.gscache",
       "guidesim render: error: --compare cannot read --cache: it simulates both shots (the "
       "guided one and the timed one) itself\n"},
      {"--compare timed --resume",
       "guidesim render: error: --compare cannot --resume: its frames are rendered anew\n"},
      {"--compare timed --profile", "guidesim render: error: --compare cannot --profile"},
      {"", ""},
  };
  cases[4] = {"--compare timed", "guidesim render: error: --compare timed: the scene has no "
                                 "actuators, so the guided and the timed shot would be the same\n"};
  for (int i = 0; i < 5; ++i) {
    const Case& c = cases[i];
    const std::string file = i == 4 ? ShellQuote(kScenes + "knockdown.yaml") : scene;
    const test::CmdResult r = Guidesim("render " + file + " " + c.args + out + " -q");
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << c.args;
  }
}

// No font: a runtime failure (exit 1) that says what to install, nothing written.
TEST_F(CompareCli, MissingFontIsAClearFailure) {
  const auto& dir = dir_;
  const test::CmdResult r = test::RunIn(
      dir, "render " + ShellQuote(kScenes + "bird/balls.yaml") +
               " --compare timed -q --width 64 --height 36 --frames 0 -o out",
      "GUIDESIM_FONT=/nonexistent/DejaVuSans.ttf");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "guidesim render: error: GUIDESIM_FONT names '/nonexistent/DejaVuSans.ttf', "
                   "which is not a font file\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace guidesim
