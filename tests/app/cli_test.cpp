// The guidesim command line, run as a user would: exit statuses, messages, outputs,
// determinism of the CSV and of the frames.
#include <gtest/gtest.h>

#include "run_guidesim.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "io/png.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(GUIDESIM_SOURCE_DIR) + "/tests/app/data/";
using test::CmdResult;
using test::Guidesim;
using test::kBinary;
using test::Scratch;
using test::Slurp;

TEST(Cli, Version) {
  const CmdResult r = Guidesim("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(^guidesim \d+\.\d+\.\d+)"))) << r.out;
}

TEST(Cli, HelpForEachSubcommand) {
  for (const char* sub : {"", "check ", "simulate ", "render "}) {
    const CmdResult r = Guidesim(std::string(sub) + "--help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << r.out;
  }
  EXPECT_NE(Guidesim("render --help").out.find("--frames"), std::string::npos);
}

TEST(Cli, UsageMistakesExit2) {
  EXPECT_EQ(Guidesim("").status, 2);
  EXPECT_EQ(Guidesim("frobnicate").status, 2);
  EXPECT_EQ(Guidesim("render").status, 2);  // no scene
  EXPECT_EQ(Guidesim("render " + kData + "small.yaml --samples 3").status, 2);
  EXPECT_EQ(Guidesim("render " + kData + "small.yaml --width 8").status, 2);
  EXPECT_EQ(Guidesim("simulate " + kData + "small.yaml --no-such-flag").status, 2);
  const fs::path dir = Scratch("frames_usage");
  const CmdResult bad = Guidesim("render " + kData + "small.yaml -o " + dir.string() + "/x --frames 3x");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--frames: expected A:B, A, A: or :B"), std::string::npos) << bad.err;
  const CmdResult range =
      Guidesim("render " + kData + "small.yaml -o " + dir.string() + "/x --frames 2:99");
  EXPECT_EQ(range.status, 2);
  EXPECT_NE(range.err.find("outside the scene's frames 0:5"), std::string::npos) << range.err;
  EXPECT_FALSE(fs::exists(dir / "x"));
}

// An integer option given a value that is not a whole number, or is out of its range, is a
// usage error whose message names the option, says it takes a whole number and gives the
// range; nothing is written.
TEST(Cli, IntegerOptionsSayTheyTakeAWholeNumberInTheirRange) {
  const fs::path dir = Scratch("whole_numbers");
  const std::string render = "render " + kData + "small.yaml -o " + (dir / "x").string();
  const std::string diff = "diff " + kData + " " + kData;
  struct Case {
    std::string command, option, expected;
    std::vector<std::string> bad;
  };
  const std::vector<Case> cases = {
      {render, "--width", "a whole number from 16 to 8192", {"16.5", "15", "8193", "1e3", "w"}},
      {render, "--height", "a whole number from 16 to 8192", {"16.5", "15", "8193", "1e3"}},
      {render, "--encode-threads", "a whole number from 0 to 16", {"1.5", "-1", "17"}},
      {render, "--samples", "1, 2 or 4", {"3", "2.5", "0"}},
      {diff, "--max-diff", "a whole number from 0 to 255", {"2.5", "-1", "256"}},
  };
  for (const Case& c : cases) {
    for (const std::string& v : c.bad) {
      const CmdResult r = Guidesim(c.command + " " + c.option + " " + v);
      EXPECT_EQ(r.status, 2) << c.option << " " << v;
      EXPECT_EQ(r.err.find(c.option + ": expected " + c.expected + ", got '" + v + "'\n"), 0u)
          << r.err;
    }
  }
  // --frames (render, export, merge): whole numbers, and a huge one is outside the frames.
  CmdResult r = Guidesim(render + " --frames 1.5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--frames: expected A:B, A, A: or :B with whole numbers, got '1.5'"),
            std::string::npos) << r.err;
  r = Guidesim(render + " --frames 2:99999999999");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--frames: 2:99999999999 is outside the scene's frames 0:5"),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x"));
}

TEST(Cli, CheckSummarisesAScene) {
  const CmdResult r = Guidesim("check " + kData + "small.yaml");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("scene: small"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames: 6 (0:5) at 10 fps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bodies: 3"), std::string::npos);
  EXPECT_NE(r.out.find("brick: dynamic box, mass 2 kg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("actuators: 0"), std::string::npos);
  EXPECT_NE(r.out.find("joints: 0"), std::string::npos);
  EXPECT_NE(r.out.find("duration: 0.5 s"), std::string::npos);
}

TEST(Cli, BadSceneReportsAllErrorsExits2AndWritesNothing) {
  const fs::path dir = Scratch("bad");
  for (const std::string sub : {"check ", "simulate ", "render "}) {
    std::string extra = sub == "render " ? " -o " + (dir / "frames").string()
                        : sub == "simulate " ? " --csv " + (dir / "t.csv").string() : "";
    const CmdResult r = Guidesim(sub + kData + "bad.yaml" + extra);
    EXPECT_EQ(r.status, 2) << sub;
    EXPECT_NE(r.err.find("bad.yaml:5:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bad.yaml:6:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Cli, MissingSceneFile) {
  const CmdResult r = Guidesim("check /nonexistent/scene.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/scene.yaml"), std::string::npos) << r.err;
}

TEST(Cli, SimulateWritesTheTelemetryCsv) {
  const fs::path dir = Scratch("csv");
  const CmdResult r = Guidesim("simulate " + kData + "small.yaml --csv " + (dir / "t.csv").string() +
                         " --stats");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream csv(Slurp(dir / "t.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "time,body,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,target_u,tx,ty,tz,path_dist,fx,fy,"
            "fz,f_sat,ext_fx,ext_fy,ext_fz,target_ru,rot_err,mx,my,mz,m_sat");
  int rows = 0;
  std::vector<std::string> first_rows;
  while (std::getline(csv, line)) {
    ++rows;
    if (rows <= 3) first_rows.push_back(line);
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 32) << line;
  }
  // 0.5 s / 0.02 s = 25 steps, plus t = 0; three bodies.
  EXPECT_EQ(rows, 26 * 3);
  ASSERT_EQ(first_rows.size(), 3u);
  EXPECT_EQ(first_rows[1].rfind("0,ball,-1,1,0,1,0,0,0,1,3,0,0,0,0,", 0), 0u) << first_rows[1];
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(R"(stats: steps=25 wall_s=[0-9.]+ ms_per_step=[0-9.]+ contacts_max=\d+\n$)")))
      << r.out;
}

TEST(Cli, StatsCountTheContacts) {
  const CmdResult r = Guidesim("simulate " + kData + "rest.yaml --stats");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("contacts_max=4\n"), std::string::npos) << r.out;
}

TEST(Cli, SimulateIsDeterministic) {
  const fs::path dir = Scratch("det_csv");
  for (const char* n : {"a.csv", "b.csv"}) {
    ASSERT_EQ(Guidesim("simulate " + kData + "small.yaml --csv " + (dir / n).string()).status, 0);
  }
  const std::string a = Slurp(dir / "a.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, Slurp(dir / "b.csv"));
}

TEST(Cli, RenderWritesFramesDeterministically) {
  const fs::path dir = Scratch("render");
  for (const char* n : {"a", "b"}) {
    const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + (dir / n).string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("wrote 6 frames"), std::string::npos) << r.out;
  }
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    const std::string a = Slurp(dir / "a" / name);
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, Slurp(dir / "b" / name)) << name;
    Image img;
    ASSERT_EQ(ReadPng((dir / "a" / name).string(), &img).message(), "");
    EXPECT_EQ(img.width, 96);
    EXPECT_EQ(img.height, 64);
  }
  // Frames differ over time: the bodies move.
  EXPECT_NE(Slurp(dir / "a" / "frame_00000.png"), Slurp(dir / "a" / "frame_00005.png"));
  // Nothing but the frames, the manifest and the lock file is left in the folder.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "a")) {
    files += e.path().filename() != ".guidesim.lock";
  }
  EXPECT_EQ(files, 7);
  EXPECT_TRUE(fs::exists(dir / "a" / "manifest.json"));
  EXPECT_TRUE(fs::exists(dir / "a" / ".guidesim.lock"));
}

TEST(Cli, RenderFrameRangeAndSize) {
  const fs::path dir = Scratch("range");
  const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + dir.string() +
                         " --frames 2:4 --width 40 --height 30 --samples 1");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".png") names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"frame_00002.png", "frame_00003.png",
                                             "frame_00004.png"}));
  Image img;
  ASSERT_EQ(ReadPng((dir / "frame_00003.png").string(), &img).message(), "");
  EXPECT_EQ(img.width, 40);
  EXPECT_EQ(img.height, 30);
  // The same frame from a full run is identical: the range still simulates from t = 0.
  const fs::path full = Scratch("range_full");
  ASSERT_EQ(Guidesim("render " + kData + "small.yaml -o " + full.string() +
                     " --width 40 --height 30 --samples 1")
                .status,
            0);
  EXPECT_EQ(Slurp(dir / "frame_00003.png"), Slurp(full / "frame_00003.png"));
}

TEST(Cli, UnwritableOutputFolderExits1) {
  const fs::path dir = Scratch("unwritable");
  std::ofstream(dir / "file") << "x";
  const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + (dir / "file" / "sub").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot create output folder"), std::string::npos) << r.err;
  const CmdResult c = Guidesim("simulate " + kData + "small.yaml --csv " +
                         (dir / "file" / "t.csv").string());
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.err.find("cannot write"), std::string::npos) << c.err;
}

// Every scene shipped under scenes/ is valid.
TEST(Cli, EveryShippedSceneChecks) {
  int count = 0;
  for (const auto& e : fs::recursive_directory_iterator(std::string(GUIDESIM_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    ++count;
    const CmdResult r = Guidesim("check " + e.path().string());
    EXPECT_EQ(r.status, 0) << e.path() << "\n" << r.err;
  }
  EXPECT_GE(count, 1);
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// The scene example in the README is a valid scene.
TEST(Cli, ReadmeSceneExampleChecks) {
  const std::string readme = Slurp(std::string(GUIDESIM_SOURCE_DIR) + "/README.md");
  const size_t start = readme.find("```yaml\n");
  ASSERT_NE(start, std::string::npos);
  const size_t end = readme.find("```", start + 8);
  const fs::path dir = Scratch("readme");
  std::ofstream(dir / "example.yaml") << readme.substr(start + 8, end - start - 8);
  const CmdResult r = Guidesim("check " + (dir / "example.yaml").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("actuators: 1"), std::string::npos) << r.out;
}

TEST(Cli, OverlayFlag) {
  const std::string scene = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/examples/hover.yaml";
  const fs::path dir = Scratch("overlay");
  const CmdResult bad = Guidesim("render " + scene + " -o " + (dir / "x").string() +
                                 " --overlay paths,arrows");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--overlay: unknown overlay 'arrows'"), std::string::npos) << bad.err;
  for (const char* o : {"none", "paths,targets,trails,forces"}) {
    const CmdResult r = Guidesim("render " + scene + " -o " + (dir / o).string() +
                                 " --frames 30:30 --width 96 --height 64 --samples 1 --overlay " + o);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string none = Slurp(dir / "none" / "frame_00030.png");
  const std::string all = Slurp(dir / "paths,targets,trails,forces" / "frame_00030.png");
  ASSERT_FALSE(none.empty());
  EXPECT_NE(none, all);  // the overlays are drawn
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// The guidance columns are filled for guided bodies, empty for the others, and target_u never
// decreases in the file.
TEST(Cli, TelemetryHasTheGuidanceColumns) {
  const std::string scene = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/examples/hover.yaml";
  const fs::path dir = Scratch("guidance_csv");
  ASSERT_EQ(Guidesim("simulate " + scene + " --csv " + (dir / "t.csv").string()).status, 0);
  std::istringstream csv(Slurp(dir / "t.csv"));
  std::string line;
  std::getline(csv, line);
  double last_u = -1;
  int ball_rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    ASSERT_EQ(f.size(), 33u) << line;
    if (f[1] == "floor") {
      for (size_t k = 15; k < 33; ++k) EXPECT_EQ(f[k], "") << line;
      continue;
    }
    ++ball_rows;
    for (size_t k = 15; k < 27; ++k) EXPECT_NE(f[k], "") << "column " << k << ": " << line;
    for (size_t k = 27; k < 33; ++k) EXPECT_EQ(f[k], "") << line;  // no rotation actuator
    const double u = std::stod(f[15]);
    EXPECT_GE(u, last_u);
    last_u = u;
    EXPECT_TRUE(f[23] == "0" || f[23] == "1");  // f_sat
  }
  EXPECT_EQ(ball_rows, 201);
  EXPECT_DOUBLE_EQ(last_u, 2.0);  // reached the last key
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// Runs `cmd` under script(1), which gives it a terminal, and returns what it wrote there.
std::string OnTerminal(const std::string& cmd) {
  const fs::path out = Scratch("tty") / "typescript";
  const std::string full = "script -qec '" + cmd + "' /dev/null > " + out.string() + " 2>&1";
  EXPECT_EQ(std::system(full.c_str()), 0) << full;
  return Slurp(out);
}

TEST(Cli, ProgressBarOnlyOnATerminal) {
  const fs::path dir = Scratch("progress");
  const std::string render = kBinary + " render " + kData + "small.yaml -o " + (dir / "a").string();
  // On a terminal: a bar redrawn in place, then the summary line.
  const std::string tty = OnTerminal(render);
  EXPECT_NE(tty.find("\r["), std::string::npos) << tty;
  EXPECT_NE(tty.find("/6 frames"), std::string::npos) << tty;
  EXPECT_NE(tty.find("wrote 6 frames"), std::string::npos) << tty;
  // With -q: no bar, the summary line only.
  const std::string quiet = OnTerminal(render + " -q");
  EXPECT_EQ(quiet.find("\r["), std::string::npos) << quiet;
  EXPECT_NE(quiet.find("wrote 6 frames"), std::string::npos) << quiet;
  // Not a terminal: stderr stays empty.
  const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + (dir / "b").string());
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(R"(^wrote 6 frames .* in [0-9.]+ s \([0-9.]+ fps\)\n$)")))
      << r.out;
  const CmdResult s = Guidesim("simulate " + kData + "small.yaml");
  EXPECT_EQ(s.err, "");
  EXPECT_TRUE(std::regex_search(s.out, std::regex(R"(^simulated 25 steps .* in [0-9.]+ s)")))
      << s.out;
  EXPECT_NE(OnTerminal(kBinary + " simulate " + kData + "small.yaml").find("/25 steps"),
            std::string::npos);
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// Encoding on worker threads (pipelined with rendering) writes the same bytes as encoding in
// turn on one thread.
TEST(Cli, PipelinedOutputIsBitIdentical) {
  const fs::path dir = Scratch("pipeline");
  for (const char* t : {"0", "1", "3"}) {
    const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + (dir / t).string() +
                                 " --encode-threads " + t);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    const std::string one = Slurp(dir / "0" / name);
    ASSERT_FALSE(one.empty());
    EXPECT_EQ(one, Slurp(dir / "1" / name)) << name;
    EXPECT_EQ(one, Slurp(dir / "3" / name)) << name;
  }
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// --video pipes the frames into ffmpeg; each container has its magic bytes; --no-frames
// writes no PNG; no ffmpeg on PATH is a clear error (exit 1); an unknown extension exit 2.
TEST(Cli, VideoThroughFfmpeg) {
  const fs::path dir = Scratch("video");
  struct Case {
    const char* ext;
    std::string magic;
    size_t offset;
  };
  for (const Case& c : {Case{"mp4", "ftyp", 4}, Case{"webm", "\x1a\x45\xdf\xa3", 0},
                        Case{"gif", "GIF89a", 0}}) {
    const fs::path out = dir / c.ext;
    const fs::path file = dir / (std::string("shot.") + c.ext);
    const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + out.string() +
                                 " --no-frames --video " + file.string());
    ASSERT_EQ(r.status, 0) << c.ext << ": " << r.err;
    const std::string bytes = Slurp(file);
    ASSERT_GT(bytes.size(), c.offset + c.magic.size()) << c.ext;
    EXPECT_EQ(bytes.substr(c.offset, c.magic.size()), c.magic) << c.ext;
    EXPECT_FALSE(fs::exists(out)) << c.ext;  // --no-frames: no frame folder at all
  }
  // Frames and video together, at an odd size (padded for H.264).
  const CmdResult both = Guidesim("render " + kData + "small.yaml -o " + (dir / "both").string() +
                                  " --width 97 --height 63 --video " + (dir / "odd.mp4").string());
  EXPECT_EQ(both.status, 0) << both.err;
  EXPECT_TRUE(fs::exists(dir / "both" / "frame_00005.png"));
  EXPECT_GT(fs::file_size(dir / "odd.mp4"), 100u);
  // No ffmpeg.
  const std::string cmd = "env PATH=/nonexistent " + kBinary + " render " + kData +
                          "small.yaml -o " + (dir / "none").string() + " --video " +
                          (dir / "none.mp4").string() + " >/dev/null 2>" + (dir / "err").string();
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  EXPECT_NE(Slurp(dir / "err").find("needs the ffmpeg program"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "none.mp4"));
  // Usage mistakes.
  EXPECT_EQ(Guidesim("render " + kData + "small.yaml -o " + (dir / "x").string() +
                     " --video " + (dir / "x.avi").string())
                .status,
            2);
  EXPECT_EQ(Guidesim("render " + kData + "small.yaml -o " + (dir / "x").string() + " --no-frames")
                .status,
            2);
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// --resume keeps the frames that exist, are valid and match the manifest, and renders the
// rest; a folder of another shot is refused unless --force.
TEST(Cli, ResumeAndStaleFolders) {
  const fs::path dir = Scratch("resume");
  const std::string render = "render " + kData + "small.yaml -o " + (dir / "out").string();
  ASSERT_EQ(Guidesim(render).status, 0);
  const std::string f3 = Slurp(dir / "out" / "frame_00003.png");
  const std::string f4 = Slurp(dir / "out" / "frame_00004.png");
  fs::remove(dir / "out" / "frame_00003.png");
  std::ofstream(dir / "out" / "frame_00004.png", std::ios::binary) << "garbage";
  const CmdResult r = Guidesim(render + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 2 frames, kept 4 by --resume"), std::string::npos) << r.out;
  EXPECT_EQ(Slurp(dir / "out" / "frame_00003.png"), f3);
  EXPECT_EQ(Slurp(dir / "out" / "frame_00004.png"), f4);
  // Another scene in the same folder: refused, then --force.
  std::string scene = Slurp(kData + "small.yaml");
  scene.replace(scene.find("velocity: [1, 3, 0]"), 19, "velocity: [2, 3, 0]");
  std::ofstream(dir / "other.yaml") << scene;
  const std::string other = "render " + (dir / "other.yaml").string() + " -o " + (dir / "out").string();
  const CmdResult stale = Guidesim(other + " --resume");
  EXPECT_EQ(stale.status, 1);
  EXPECT_NE(stale.err.find("holds frames of another shot"), std::string::npos) << stale.err;
  EXPECT_EQ(Slurp(dir / "out" / "frame_00003.png"), f3);  // untouched
  EXPECT_EQ(Guidesim(other + " --force").status, 0);
  EXPECT_NE(Slurp(dir / "out" / "frame_00005.png"), Slurp(dir / "out" / "frame_00000.png"));
}

// One definition of the shot: a frame drawn with other overlays is drawn again by --resume,
// which says so (on main before, `--overlay none --frames 0:2` then `--resume` kept the three
// frames without their trails); the manifest records each frame's look.
TEST(Cli, ResumeDrawsAgainTheFramesOfOtherOverlays) {
  const fs::path dir = Scratch("resume_look");
  // A guided body, whose path, target and trail the scene's overlays draw.
  const std::string base = "render " + std::string(GUIDESIM_SOURCE_DIR) +
                           "/scenes/examples/figure_eight.yaml --width 96 --height 64 -o ";
  const std::string frames = " --frames 0:4";
  ASSERT_EQ(Guidesim(base + (dir / "fresh").string() + frames).status, 0);
  ASSERT_EQ(Guidesim(base + (dir / "bare").string() + frames + " --overlay none").status, 0);
  // The test can fail: the overlays change the pixels.
  ASSERT_TRUE(Slurp(dir / "fresh" / "frame_00002.png") != Slurp(dir / "bare" / "frame_00002.png"));
  const std::string out = (dir / "mixed").string();
  ASSERT_EQ(Guidesim(base + out + " --frames 0:2 --overlay none").status, 0);
  const CmdResult r = Guidesim(base + out + frames + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 5 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("--resume: 3 frames of the folder had been drawn with other options "
                       "(overlays), drawn again with this run's"),
            std::string::npos)
      << r.err;
  for (int f = 0; f < 5; ++f) {
    const std::string name = "frame_0000" + std::to_string(f) + ".png";
    EXPECT_TRUE(Slurp(dir / "mixed" / name) == Slurp(dir / "fresh" / name)) << name;
  }
  const std::string manifest = Slurp(dir / "mixed" / "manifest.json");
  EXPECT_NE(manifest.find("\"overlays\": \"paths,targets,trails,forces\""), std::string::npos)
      << manifest.substr(0, 400);
  EXPECT_NE(manifest.find("\"look\": \"fnv1a64:"), std::string::npos);
  // The same options again: everything kept.
  const CmdResult again = Guidesim(base + out + frames + " --resume");
  EXPECT_NE(again.out.find("wrote 0 frames, kept 5 by --resume"), std::string::npos) << again.out;
  EXPECT_EQ(again.err.find("drawn again"), std::string::npos) << again.err;
}

// The folder's idea of the same shot is the cache's: an edited mesh file is another shot,
// though the scene file did not change (on main the manifest hashed the scene's bytes alone).
TEST(Cli, AnEditedMeshMakesAnotherShot) {
  const fs::path dir = Scratch("mesh_shot");
  fs::copy_file(fs::path(GUIDESIM_SOURCE_DIR) / "assets" / "cube.obj", dir / "cube.obj");
  std::string scene = Slurp(kData + "small.yaml");
  scene.replace(scene.find("shape: {box: {size: [0.6, 0.3, 0.4]}}"), 37,
                "shape: {mesh: {file: cube.obj, scale: 0.3}}");
  std::ofstream(dir / "mesh.yaml") << scene;
  const std::string render = "render " + (dir / "mesh.yaml").string() + " -o " + (dir / "out").string();
  ASSERT_EQ(Guidesim(render).status, 0) << Guidesim(render).err;
  std::string mesh = Slurp(dir / "cube.obj");
  mesh.replace(mesh.find("v 0.5 0.5 0.5"), 13, "v 0.5 0.6 0.5");  // one corner moved
  std::ofstream(dir / "cube.obj") << mesh;
  const CmdResult r = Guidesim(render + " --resume");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.err.find("holds frames of another shot"), std::string::npos) << r.err;
}

// Ctrl-C stops after the current frame with a valid manifest; --resume then finishes.
TEST(Cli, InterruptLeavesAValidManifest) {
  const fs::path dir = Scratch("interrupt");
  const std::string scene = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/simply_implicit_rigid.yaml";
  const std::string args = " render " + scene + " -o " + (dir / "out").string() +
                           " --width 320 --height 180 --samples 1 --overlay none";
  const std::string cmd = "timeout --preserve-status -s INT 3 " + kBinary + args + " >" + (dir / "o").string() +
                          " 2>" + (dir / "e").string();
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 130) << Slurp(dir / "e");
  EXPECT_NE(Slurp(dir / "e").find("interrupted (SIGINT) after"), std::string::npos)
      << Slurp(dir / "e");
  const std::string manifest = Slurp(dir / "out" / "manifest.json");
  ASSERT_FALSE(manifest.empty());
  int listed = 0;
  for (size_t at = manifest.find("\"frame_0"); at != std::string::npos;
       at = manifest.find("\"frame_0", at + 1)) {
    ++listed;
    Image img;
    EXPECT_EQ(ReadPng((dir / "out" / manifest.substr(at + 1, 15)).string(), &img).message(), "");
  }
  EXPECT_GT(listed, 0);
  EXPECT_LT(listed, 601);  // it really stopped early
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();  // no partial file
  }
  const CmdResult rest = Guidesim(args.substr(1) + " --resume");
  ASSERT_EQ(rest.status, 0) << rest.err;
  EXPECT_NE(rest.out.find("wrote " + std::to_string(601 - listed) + " frames, kept " +
                          std::to_string(listed) + " by --resume (frame_00000.png .. "
                          "frame_00600.png)"),
            std::string::npos)
      << rest.out << " listed " << listed;
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// A full disk (a 64 KiB tmpfs, which needs root: CI runs as root) is a clear error, exit 1,
// and leaves no truncated frame: every PNG there reads back whole, no temporary file stays.
TEST(Cli, FullDiskLeavesNoTruncatedFrame) {
  const fs::path mnt = Scratch("fulldisk");
  if (std::system(("mount -t tmpfs -o size=64k tmpfs " + mnt.string() + " 2>/dev/null").c_str()) !=
      0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
  }
  const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + (mnt / "out").string() +
                               " --width 320 --height 240");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  int pngs = 0;
  EXPECT_TRUE(fs::exists(mnt / "out"));
  std::error_code ec;  // (no throw if it is missing: the umount below must run)
  for (const auto& e : fs::directory_iterator(mnt / "out", ec)) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
    if (e.path().extension() != ".png") continue;
    ++pngs;
    Image img;
    EXPECT_EQ(ReadPng(e.path().string(), &img).message(), "") << e.path();
  }
  EXPECT_LT(pngs, 6);  // it did run out of space
  std::system(("umount " + mnt.string()).c_str());
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// check warns (stderr, exit 0) where the parameters predict trouble: the shipped example of a
// too weak actuator.
TEST(Cli, CheckWarnsOfATooWeakActuator) {
  const CmdResult r =
      Guidesim("check " + std::string(GUIDESIM_SOURCE_DIR) + "/scenes/examples/too_weak.yaml");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("too_weak.yaml:23:7: warning: body 'ball': max_force 5 N cannot hold the "
                       "body against gravity, its weight m |g| being 64.2 N (6.54 kg)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("is valid"), std::string::npos);
}

}  // namespace
}  // namespace guidesim
