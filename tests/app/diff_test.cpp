// `guidesim diff REF NEW`, run as a user would: exit statuses, the table and summary, the
// heat maps and the JSON report, on frame folders written here with WritePng.
#include <gtest/gtest.h>

#include "run_guidesim.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <utility>
#include <vector>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "io/png.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

using test::CmdResult;
using test::Guidesim;
using test::kBinary;
using test::Scratch;
using test::Slurp;

constexpr int kW = 10, kH = 8;  // 80 pixels

Image Frame(int i, int w = kW, int h = kH) {
  Image im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.Pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 20 + i);
      p[1] = static_cast<std::uint8_t>(y * 25);
      p[2] = static_cast<std::uint8_t>(50 + 10 * i);
    }
  }
  return im;
}

std::string Name(int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05d.png", i);
  return buf;
}

void Write(const fs::path& p, const Image& im) {
  ASSERT_EQ(WritePng(p.string(), im).message(), "");
}

// REF and NEW folders with frames 0..n-1, identical.
struct Folders {
  fs::path root, ref, cand;
  explicit Folders(const std::string& name, int n = 3) {
    root = Scratch(name);
    ref = root / "ref";
    cand = root / "new";
    fs::create_directories(ref);
    fs::create_directories(cand);
    for (int i = 0; i < n; ++i) {
      Write(ref / Name(i), Frame(i));
      Write(cand / Name(i), Frame(i));
    }
  }
  ~Folders() { fs::remove_all(root); }
  std::string Args() const { return "diff " + ref.string() + " " + cand.string(); }
  // Changes `count` pixels of NEW's frame i by `delta` in the green channel.
  void Change(int i, int count, int delta) const {
    Image im = Frame(i);
    for (int k = 0; k < count; ++k) {
      std::uint8_t* p = im.Pixel(k % kW, k / kW);
      p[1] = static_cast<std::uint8_t>(p[1] + delta);
    }
    Write(cand / Name(i), im);
  }
};

TEST(Cli_diff, IdenticalFoldersExit0) {
  Folders f("identical");
  const CmdResult r = Guidesim(f.Args());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("diff: 3 frames compared, 0 failed, 0 missing, 0 extra, "
                       "0 size mismatches: OK"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("frame_00001.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("inf"), std::string::npos) << r.out;
}

TEST(Cli_diff, ChangedPixelBeyondOrWithinMaxDiff) {
  Folders f("maxdiff");
  f.Change(1, 1, 10);
  CmdResult r = Guidesim(f.Args());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 failed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": FAILED"), std::string::npos) << r.out;
  EXPECT_EQ(Guidesim(f.Args() + " --max-diff 9").status, 1);
  r = Guidesim(f.Args() + " --max-diff 10");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(": OK"), std::string::npos) << r.out;
}

TEST(Cli_diff, MaxFractionTolerance) {
  Folders f("fraction");
  f.Change(2, 4, 30);  // 4 of 80 pixels = 0.05
  EXPECT_EQ(Guidesim(f.Args() + " --max-fraction 0.04").status, 1);
  EXPECT_EQ(Guidesim(f.Args() + " --max-fraction 0.05").status, 0);
  EXPECT_EQ(Guidesim(f.Args() + " --max-fraction 0.1").status, 0);
}

TEST(Cli_diff, PsnrThreshold) {
  Folders f("psnr");
  f.Change(0, 1, 10);
  // MSE = 100 / 240; PSNR = 10 log10(255^2 * 2.4) = 51.93 dB.
  const double psnr = 10.0 * std::log10(255.0 * 255.0 / (100.0 / 240.0));
  const std::string loose = f.Args() + " --max-fraction 1";
  EXPECT_EQ(Guidesim(loose).status, 0);
  EXPECT_EQ(Guidesim(loose + " --psnr " + std::to_string(psnr - 0.01)).status, 0);
  const CmdResult r = Guidesim(loose + " --psnr " + std::to_string(psnr + 0.01));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("51.93"), std::string::npos) << r.out;
  EXPECT_EQ(Guidesim(loose + " --psnr 40").status, 0);  // identical frames pass any --psnr
}

TEST(Cli_diff, MissingFrame) {
  Folders f("missing");
  fs::remove(f.cand / Name(1));
  const CmdResult r = Guidesim(f.Args());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("frame_00001.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 frames compared, 0 failed, 1 missing, 0 extra"), std::string::npos)
      << r.out;
}

TEST(Cli_diff, ExtraFrame) {
  Folders f("extra");
  Write(f.cand / Name(3), Frame(3));
  Write(f.cand / "notes.png", Frame(0));  // not a frame_*.png: ignored
  const CmdResult r = Guidesim(f.Args());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("frame_00003.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 frames compared, 0 failed, 0 missing, 1 extra"), std::string::npos)
      << r.out;
}

TEST(Cli_diff, SizeMismatchFails) {
  Folders f("size");
  Write(f.cand / Name(0), Frame(0, kW + 2, kH));
  const CmdResult r = Guidesim(f.Args() + " --max-diff 255 --max-fraction 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("1 size mismatches"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("10x8 vs 12x8"), std::string::npos) << r.out;
}

TEST(Cli_diff, UnreadablePngFails) {
  Folders f("unreadable");
  std::ofstream(f.cand / Name(2)) << "not a png";
  const CmdResult r = Guidesim(f.Args());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("frame_00002.png"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("1 failed"), std::string::npos) << r.out;
}

TEST(Cli_diff, EmptyFoldersFail) {
  Folders f("empty", 0);
  const CmdResult r = Guidesim(f.Args());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no frame_*.png"), std::string::npos) << r.err;
}

TEST(Cli_diff, TwoFiles) {
  Folders f("files");
  const std::string a = (f.ref / Name(0)).string();
  EXPECT_EQ(Guidesim("diff " + a + " " + (f.cand / Name(0)).string()).status, 0);
  const CmdResult r = Guidesim("diff " + a + " " + (f.cand / Name(1)).string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("1 frames compared, 1 failed"), std::string::npos) << r.out;
}

TEST(Cli_diff, UsageErrorsExit2) {
  Folders f("usage");
  const std::string file = (f.ref / Name(0)).string();
  EXPECT_EQ(Guidesim("diff").status, 2);
  EXPECT_EQ(Guidesim("diff " + f.ref.string()).status, 2);
  CmdResult r = Guidesim("diff " + f.ref.string() + " " + (f.root / "nope").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = Guidesim("diff " + f.ref.string() + " " + file);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("two folders or two PNG files"), std::string::npos) << r.err;
  EXPECT_EQ(Guidesim("diff " + file + " " + f.cand.string()).status, 2);
  EXPECT_EQ(Guidesim(f.Args() + " --max-diff 300").status, 2);
  EXPECT_EQ(Guidesim(f.Args() + " --max-diff -1").status, 2);
  EXPECT_EQ(Guidesim(f.Args() + " --max-diff x").status, 2);
  EXPECT_EQ(Guidesim(f.Args() + " --max-fraction 1.5").status, 2);
  EXPECT_EQ(Guidesim(f.Args() + " --psnr -3").status, 2);
  EXPECT_EQ(Guidesim(f.Args() + " --psnr nan").status, 2);
  EXPECT_EQ(Guidesim(f.Args() + " --out " + f.cand.string()).status, 2);  // would overwrite
  EXPECT_TRUE(fs::exists(f.cand / Name(0)));
}

// --psnr takes 0 to 1000 dB and --max-fraction 0 to 1: infinity, NaN, a number past the range
// of a double or past the option's own range is refused in one short line naming the range
// as written (no 309-digit bound), exit 2; the bounds themselves are accepted.
TEST(Cli_diff, FloatingOptionsRefuseInfiniteNanAndAbsurdValuesShortly) {
  Folders f("floating");
  const std::vector<std::pair<std::string, std::string>> options = {
      {"--psnr", "0 to 1000"}, {"--max-fraction", "0 to 1"}};
  for (const auto& [option, range] : options) {
    for (const std::string v : {"1e999", "inf", "-inf", "nan", "1e300", "-0.5", "1001", "x"}) {
      const CmdResult r = Guidesim(f.Args() + " " + option + " " + v);
      EXPECT_EQ(r.status, 2) << option << " " << v;
      const std::string line = option + ": expected a number from " + range + ", got '" + v + "'";
      EXPECT_EQ(r.err.substr(0, r.err.find('\n')), line) << r.err;
    }
  }
  EXPECT_EQ(Guidesim(f.Args() + " --psnr 1000").status, 0);
  EXPECT_EQ(Guidesim(f.Args() + " --psnr 0 --max-fraction 1").status, 0);
  EXPECT_EQ(Guidesim(f.Args() + " --max-fraction 1").status, 0);
}

TEST(Cli_diff, OutWritesHeatMaps) {
  Folders f("out");
  f.Change(1, 1, 10);
  const fs::path out = f.root / "heat" / "maps";
  const CmdResult r = Guidesim(f.Args() + " --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.err;
  // Identical frames get no heat map.
  EXPECT_FALSE(fs::exists(out / Name(0)));
  EXPECT_FALSE(fs::exists(out / Name(2)));
  for (int i = 1; i < 2; ++i) {
    Image h;
    ASSERT_EQ(ReadPng((out / Name(i)).string(), &h).message(), "") << i;
    ASSERT_EQ(h.width, kW);
    ASSERT_EQ(h.height, kH);
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const std::uint8_t* p = h.Pixel(x, y);
        const bool black = p[0] == 0 && p[1] == 0 && p[2] == 0;
        EXPECT_EQ(black, !(i == 1 && x == 0 && y == 0)) << i << " " << x << "," << y;
      }
    }
  }
  for (const auto& e : fs::directory_iterator(out)) {  // no temporary files left behind
    EXPECT_EQ(e.path().filename().string().rfind("frame_", 0), 0u) << e.path();
  }
}

TEST(Cli_diff, JsonReport) {
  Folders f("json");
  f.Change(1, 2, 10);
  fs::remove(f.cand / Name(2));
  Write(f.cand / Name(5), Frame(5));
  Write(f.ref / Name(6), Frame(6));
  Write(f.cand / Name(6), Frame(6, kW, kH + 1));
  const fs::path report = f.root / "report.json";
  const CmdResult r = Guidesim(f.Args() + " --json " + report.string());
  EXPECT_EQ(r.status, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(report));  // throws when invalid
  ASSERT_TRUE(j["frames"].is_array());
  ASSERT_EQ(j["frames"].size(), 3u);  // 0, 1, 6
  const auto& f0 = j["frames"][0];
  EXPECT_EQ(f0["name"], Name(0));
  EXPECT_EQ(f0["max_diff"], 0);
  EXPECT_EQ(f0["fraction"], 0.0);
  EXPECT_EQ(f0["psnr"], "inf");
  EXPECT_EQ(f0["status"], "ok");
  const auto& f1 = j["frames"][1];
  EXPECT_EQ(f1["name"], Name(1));
  EXPECT_EQ(f1["max_diff"], 10);
  EXPECT_DOUBLE_EQ(f1["fraction"].get<double>(), 2.0 / 80.0);
  EXPECT_NEAR(f1["psnr"].get<double>(), 10.0 * std::log10(255.0 * 255.0 / (200.0 / 240.0)),
              1e-9);
  EXPECT_EQ(f1["status"], "fail");
  EXPECT_EQ(j["frames"][2]["status"], "size_mismatch");
  EXPECT_EQ(j["missing"], nlohmann::json::array({Name(2)}));
  EXPECT_EQ(j["extra"], nlohmann::json::array({Name(5)}));
  ASSERT_EQ(j["size_mismatches"].size(), 1u);
  EXPECT_EQ(j["size_mismatches"][0]["name"], Name(6));
  EXPECT_EQ(j["size_mismatches"][0]["new_size"], nlohmann::json::array({kW, kH + 1}));
  const auto& s = j["summary"];
  EXPECT_EQ(s["compared"], 3);
  EXPECT_EQ(s["failed"], 1);
  EXPECT_EQ(s["missing"], 1);
  EXPECT_EQ(s["extra"], 1);
  EXPECT_EQ(s["size_mismatches"], 1);
  EXPECT_EQ(s["ok"], false);
}

TEST(Cli_diff, JsonReportWhenIdentical) {
  Folders f("json_ok");
  const fs::path report = f.root / "r.json";
  EXPECT_EQ(Guidesim(f.Args() + " --json " + report.string()).status, 0);
  const nlohmann::json j = nlohmann::json::parse(Slurp(report));
  EXPECT_EQ(j["summary"]["ok"], true);
  EXPECT_EQ(j["summary"]["compared"], 3);
}

}  // namespace
}  // namespace guidesim
