// report.html in a real browser: Debian's chromium, headless. The page must render without a
// page error (no "Uncaught", no console error), its rendered DOM must hold the SVG plots and
// the red flags, and the screenshot must not be blank (decoded with io/png.h) and must show
// the red of the flags. Chromium prints harmless dbus/gpu noise on stderr: only page errors
// fail the test. Bounded with timeout; chromium is installed by scripts/install-deps.sh, and
// its absence fails the test (never skipped silently).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/run_guidesim.h"
#include "core/image.h"
#include "io/png.h"
#include "temp_dir.h"

namespace guidesim::test {
namespace {

const std::string kSource = GUIDESIM_SOURCE_DIR;
const char* kChromium = "/usr/bin/chromium";

class ReportBrowserTest : public TempDirTest {
 protected:
  // Writes the report of `scene` into dir_/NAME; returns the report.html path.
  std::string Report(const std::string& scene, const std::string& name) {
    const fs::path out = dir_ / name;
    const CmdResult r = Guidesim("report " + ShellQuote(kSource + "/" + scene) + " -o " +
                                 ShellQuote(out.string()));
    EXPECT_EQ(r.status, 0) << r.err;
    return (out / "report.html").string();
  }

  // Runs chromium headless on `html` with `what` (--screenshot=F or --dump-dom); stdout and
  // stderr into files; returns the exit status.
  int Chromium(const std::string& html, const std::string& what, const fs::path& out,
               const fs::path& err) {
    const std::string cmd =
        "timeout 90 " + std::string(kChromium) +
        " --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions"
        " --user-data-dir=" + ShellQuote((dir_ / "profile").string()) +
        " --enable-logging=stderr --v=0 --window-size=1200,2400 " + what + " " +
        ShellQuote("file://" + html) + " >" + ShellQuote(out.string()) + " 2>" +
        ShellQuote(err.string()) + " </dev/null";
    const int raw = std::system(cmd.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }

  // The page's errors in chromium's log: uncaught exceptions and console errors.
  static std::string PageErrors(const std::string& log) {
    std::istringstream in(log);
    std::string line, errors;
    while (std::getline(in, line)) {
      // Chromium logs every console message of the page as "INFO:CONSOLE:N" (an uncaught
      // exception too, with "Uncaught"); the report has no script, so any one is an error.
      if (line.find("Uncaught") != std::string::npos ||
          line.find(":CONSOLE") != std::string::npos ||
          line.find("net::ERR_") != std::string::npos) {
        errors += line + "\n";
      }
    }
    return errors;
  }
};

TEST_F(ReportBrowserTest, TooWeakRendersItsPlotsAndRedFlags) {
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing: scripts/install-deps.sh installs it";
  const std::string html = Report("scenes/examples/too_weak.yaml", "too_weak");
  // The rendered DOM.
  ASSERT_EQ(Chromium(html, "--dump-dom", dir_ / "dom.html", dir_ / "dom.err"), 0)
      << Slurp(dir_ / "dom.err");
  const std::string dom = Slurp(dir_ / "dom.html");
  EXPECT_EQ(PageErrors(Slurp(dir_ / "dom.err")), "");
  int svgs = 0;
  for (size_t at = 0; (at = dom.find("<svg", at)) != std::string::npos; ++at) ++svgs;
  EXPECT_EQ(svgs, 5) << "path_dist, effort, sensed force, top view, side view";
  EXPECT_NE(dom.find("<polyline"), std::string::npos);
  EXPECT_NE(dom.find("id=\"red-flags\""), std::string::npos);
  EXPECT_NE(dom.find("<h2>Red flags: 2</h2>"), std::string::npos);
  EXPECT_NE(dom.find("was saturated 100.0% of the shot"), std::string::npos);
  EXPECT_NE(dom.find("ball never reached its last key"), std::string::npos);

  // The screenshot.
  const fs::path png = dir_ / "too_weak.png";
  ASSERT_EQ(Chromium(html, "--screenshot=" + png.string(), dir_ / "shot.out", dir_ / "shot.err"), 0)
      << Slurp(dir_ / "shot.err");
  EXPECT_EQ(PageErrors(Slurp(dir_ / "shot.err")), "");
  Image image;
  ASSERT_TRUE(ReadPng(png.string(), &image).ok());
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 2400);
  // Not blank: many pixels differ from the page's white, and some are the flags' red.
  long dark = 0, flag_red = 0, white = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      if (p[0] > 245 && p[1] > 245 && p[2] > 245) ++white;
      if (p[0] < 100 && p[1] < 100 && p[2] < 100) ++dark;
      if (p[0] > 170 && p[1] < 70 && p[2] < 70) ++flag_red;  // #c62828, #b71c1c
    }
  }
  const long all = static_cast<long>(image.width) * image.height;
  EXPECT_GT(white, all / 4) << "the page's white";
  EXPECT_GT(dark, 5000) << "text and axes";
  EXPECT_GT(flag_red, 2000) << "the red flags' box and text";
  // Only in the top part of the page: the flags come first.
  long red_top = 0;
  for (int y = 0; y < 400; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.Pixel(x, y);
      if (p[0] > 170 && p[1] < 70 && p[2] < 70) ++red_top;
    }
  }
  EXPECT_GT(red_top, 1500);
}

// The check of page errors can fail: a page with a script error is caught.
TEST_F(ReportBrowserTest, APageErrorIsCaught) {
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing: scripts/install-deps.sh installs it";
  const fs::path page = dir_ / "broken.html";
  std::ofstream(page) << "<!DOCTYPE html><html><body><p>x</p><script>undefined_function();"
                         "</script></body></html>\n";
  ASSERT_EQ(Chromium(page.string(), "--dump-dom", dir_ / "dom.html", dir_ / "dom.err"), 0);
  EXPECT_NE(PageErrors(Slurp(dir_ / "dom.err")).find("Uncaught ReferenceError"), std::string::npos)
      << Slurp(dir_ / "dom.err");
}

TEST_F(ReportBrowserTest, HoverRendersWithoutFlags) {
  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing: scripts/install-deps.sh installs it";
  const std::string html = Report("scenes/examples/hover.yaml", "hover");
  ASSERT_EQ(Chromium(html, "--dump-dom", dir_ / "dom.html", dir_ / "dom.err"), 0)
      << Slurp(dir_ / "dom.err");
  const std::string dom = Slurp(dir_ / "dom.html");
  EXPECT_EQ(PageErrors(Slurp(dir_ / "dom.err")), "");
  EXPECT_NE(dom.find("No red flags"), std::string::npos);
  EXPECT_EQ(dom.find("class=\"flags\""), std::string::npos);
  int svgs = 0;
  for (size_t at = 0; (at = dom.find("<svg", at)) != std::string::npos; ++at) ++svgs;
  EXPECT_EQ(svgs, 5);
}

}  // namespace
}  // namespace guidesim::test
