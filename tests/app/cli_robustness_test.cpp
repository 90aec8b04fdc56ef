// The command line against hostile or unlucky conditions, run as a user would: scene names
// that are paths, special files where manifest.json or a PNG should be, forged PNG headers,
// two renders in one folder, signals, a missing video folder, a failing ffmpeg; and the
// smaller promises (--frames forms, --stats, --resume counts, diff --psnr and --summary).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "app/diff.h"
#include "io/png.h"
#include "png_forge.h"
#include "child_process.h"
#include "run_guidesim.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using test::Child;
using test::CmdResult;
using test::Guidesim;
using test::HasEntryContaining;
using test::Spawn;
using test::WaitFor;
using test::kBinary;
using test::RunIn;
using test::Scratch;
using test::Slurp;

const std::string kData = std::string(GUIDESIM_SOURCE_DIR) + "/tests/app/data/";

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> Pngs(const fs::path& dir) {
  std::vector<std::string> names;
  for (const std::string& n : Entries(dir)) {
    if (fs::path(n).extension() == ".png") names.push_back(n);
  }
  return names;
}

// A scene that runs long (a box resting on a floor, 1,000,000 steps) unless stopped.
fs::path LongScene(const fs::path& dir) {
  const fs::path p = dir / "long.yaml";
  std::ofstream(p) << "guidesim: 1\nname: long\nduration: 1000\ntimestep: 0.001\nsubsteps: 1\n"
                      "fps: 10\nrender: {width: 32, height: 32, samples: 1}\n"
                      "bodies:\n"
                      "  - name: floor\n    type: static\n"
                      "    shape: {plane: {normal: [0, 1, 0], offset: 0}}\n"
                      "  - name: box\n    shape: {box: {size: [0.5, 0.5, 0.5]}}\n"
                      "    position: [0, 0.25, 0]\n";
  return p;
}

// ---------------------------------------------------------------------------------------
// The scene's name as a folder: out/NAME stays inside out/.

TEST(CliRobust, DefaultOutputFolderIsOnePlainComponent) {
  fs::path dir;
  EXPECT_TRUE(DefaultOutputFolder("shot_1", &dir).ok());
  EXPECT_EQ(dir, fs::path("out") / "shot_1");
  for (const char* bad : {"", ".", "..", "../escape", "a/b", "/abs", "a\\b", "tab\there"}) {
    fs::path d;
    const std::string e = DefaultOutputFolder(bad, &d).message();
    EXPECT_NE(e.find("cannot be a folder under out/"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("-o"), std::string::npos) << e;
    EXPECT_TRUE(d.empty()) << bad;
  }
}

TEST(CliRobust, SceneNameThatIsAPathWritesNothingOutsideOut) {
  const fs::path root = Scratch("name_path");
  const fs::path work = root / "a" / "b";
  fs::create_directories(work);
  std::string scene = Slurp(kData + "small.yaml");
  scene.replace(scene.find("name: small"), 11, "name: \"../../escaped\"");
  std::ofstream(work / "scene.yaml") << scene;
  const CmdResult r = RunIn(work, "render scene.yaml");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("name"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root / "escaped"));
  EXPECT_FALSE(fs::exists(root / "a" / "escaped"));
  EXPECT_FALSE(fs::exists(work / "out"));
}

// ---------------------------------------------------------------------------------------
// manifest.json: a regular file of bounded size, or a clear refusal (it used to read
// /dev/zero until bad_alloc, and block on a FIFO).

TEST(CliRobust, ManifestThatIsNotARegularFileIsRefusedAtOnce) {
  const fs::path dir = Scratch("manifest_special");
  struct Case {
    const char* name;
    std::function<void(const fs::path&)> make;
    const char* kind;
  };
  const std::vector<Case> cases = {
      {"zero", [](const fs::path& m) { fs::create_symlink("/dev/zero", m); },
       "it is a symbolic link (guidesim reads no file of an output folder through a link)"},
      {"folder", [](const fs::path& m) { fs::create_directories(m / "x"); }, "it is a directory"},
      {"fifo", [](const fs::path& m) { ASSERT_EQ(::mkfifo(m.c_str(), 0644), 0); },
       "it is not a regular file but a FIFO"},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / c.name;
    fs::create_directories(out);
    c.make(out / "manifest.json");
    for (const char* extra : {"", " --force", " --resume"}) {
      const CmdResult r = RunIn(dir, "render " + kData + "small.yaml -o " + Q(out) + extra);
      EXPECT_EQ(r.status, 1) << c.name << extra << ": " << r.err;
      EXPECT_NE(r.err.find("guidesim render: error: cannot read '" + (out / "manifest.json").string() +
                           "': " + c.kind + ": remove it, or choose another -o\n"),
                std::string::npos)
          << c.name << extra << ": " << r.err;
      EXPECT_TRUE(Pngs(out).empty()) << c.name;
    }
  }
}

TEST(CliRobust, OversizedManifestIsAnotherShotAndForceReplacesIt) {
  const fs::path dir = Scratch("manifest_big");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  { std::ofstream(out / "manifest.json") << "{"; }
  fs::resize_file(out / "manifest.json", kMaxManifestBytes + 1);  // sparse: no disk used
  const CmdResult r = RunIn(dir, "render " + kData + "small.yaml -o " + Q(out));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("holds frames of another shot"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; cannot read '" + (out / "manifest.json").string() +
                       "': it is 134217729 bytes, more than the limit of 134217728 bytes (128 MiB))"),
            std::string::npos)
      << r.err;
  const CmdResult forced = RunIn(dir, "render " + kData + "small.yaml -o " + Q(out) + " --force");
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_LT(fs::file_size(out / "manifest.json"), 10000u);
}

// ---------------------------------------------------------------------------------------
// PNG headers claiming huge images (diff used to die of bad_alloc, or take 2.7 GB).

TEST(CliRobust, DiffOfAForgedHugePngIsAClearError) {
  const fs::path dir = Scratch("huge_png");
  fs::create_directories(dir / "ref");
  fs::create_directories(dir / "new");
  for (const char* side : {"ref", "new"}) {
    test::WriteForgedPng(dir / side / "frame_00000.png", 1000000, 1000000);
    test::WriteForgedPng(dir / side / "frame_00001.png", 30000, 30000);
  }
  const CmdResult files = RunIn(dir, "diff ref/frame_00000.png new/frame_00000.png");
  EXPECT_EQ(files.status, 1) << files.err;
  EXPECT_NE(files.err.find("diff: error: cannot read 'ref/frame_00000.png': its header says "
                           "1000000x1000000 pixels, more than the limit of 16384 pixels a side"),
            std::string::npos)
      << files.err;
  const CmdResult folders = RunIn(dir, "diff ref new");
  EXPECT_EQ(folders.status, 1) << folders.err;
  EXPECT_NE(folders.err.find("its header says 30000x30000 pixels"), std::string::npos)
      << folders.err;
  EXPECT_NE(folders.out.find("2 frames compared, 2 failed"), std::string::npos) << folders.out;
}

// ---------------------------------------------------------------------------------------
// One render at a time in a folder.

TEST(CliRobust, ALockedOutputFolderIsRefused) {
  const fs::path dir = Scratch("lock");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  // Another process holds the folder (here: this test, as guidesim would).
  const int fd = ::open((out / ".guidesim.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(::write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  const CmdResult r = RunIn(dir, "render " + kData + "small.yaml -o " + Q(out));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("guidesim render: error: output folder '" + out.string() +
                       "' is in use by another guidesim (process " + pid + ")"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Entries(out), std::vector<std::string>{".guidesim.lock"});
  ::close(fd);
  // Released: the render goes ahead; the lock file stays, and is no frame.
  const CmdResult ok = RunIn(dir, "render " + kData + "small.yaml -o " + Q(out));
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(Pngs(out).size(), 6u);
  const CmdResult same = RunIn(dir, "diff " + Q(out) + " " + Q(out));
  EXPECT_NE(same.out.find("6 frames compared, 0 failed, 0 missing, 0 extra"), std::string::npos)
      << same.out;
}

// Two guidesim processes: the second of two renders into one folder fails, naming the first.
TEST(CliRobust, TwoRendersIntoOneFolder) {
  const fs::path dir = Scratch("two_renders");
  const fs::path out = dir / "out";
  Child first;
  Spawn(&first, dir, {"render", LongScene(dir).string(), "-o", out.string(), "-q"});
  const std::string pid = std::to_string(first.pid);
  ASSERT_TRUE(WaitFor([&] { return Slurp(out / ".guidesim.lock").find(pid) == 0; }));
  const CmdResult second = RunIn(dir, "render " + kData + "small.yaml -o " + Q(out));
  EXPECT_EQ(second.status, 1);
  EXPECT_NE(second.err.find("output folder '" + out.string() +
                            "' is in use by another guidesim (process " + pid + ")"),
            std::string::npos)
      << second.err;
  // Ctrl-C is handled from the first frame on (before it, the default action ends the render,
  // with nothing written): wait for one, on a loaded machine the start-up can be slow.
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out / "frame_00000.png"); }));
  ::kill(first.pid, SIGINT);
  EXPECT_EQ(first.Wait(), 130) << Slurp(first.err);
}

// ---------------------------------------------------------------------------------------
// Signals: simulate removes its temporary CSV; render stops on SIGTERM like on Ctrl-C.

TEST(CliRobust, SignalsStopSimulateWithoutLeavingItsCsv) {
  for (const int sig : {SIGTERM, SIGINT}) {
    const fs::path dir = Scratch("sim_signal_" + std::to_string(sig));
    const fs::path csvdir = dir / "csv";
    fs::create_directories(csvdir);
    Child c;
    Spawn(&c, dir, {"simulate", LongScene(dir).string(), "--csv", (csvdir / "t.csv").string()});
    ASSERT_TRUE(WaitFor([&] { return HasEntryContaining(csvdir, ".tmp-"); }));
    ::kill(c.pid, sig);
    EXPECT_EQ(c.Wait(), 128 + sig);
    const std::string err = Slurp(c.err);
    EXPECT_TRUE(std::regex_search(
        err, std::regex(std::string("guidesim simulate: interrupted \\(") +
                        (sig == SIGTERM ? "SIGTERM" : "SIGINT") +
                        "\\) after \\d+ of 1000000 steps; '.*t.csv' not written")))
        << err;
    EXPECT_TRUE(fs::is_empty(csvdir)) << "left behind: " << Entries(csvdir)[0];
  }
}

TEST(CliRobust, SigtermStopsARenderWithAValidManifest) {
  const fs::path dir = Scratch("render_sigterm");
  const fs::path out = dir / "out";
  Child c;
  Spawn(&c, dir, {"render", LongScene(dir).string(), "-o", out.string(), "--encode-threads", "2"});
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out / "frame_00002.png"); }));
  ::kill(c.pid, SIGTERM);
  EXPECT_EQ(c.Wait(), 143);
  const std::string err = Slurp(c.err);
  EXPECT_NE(err.find("guidesim render: interrupted (SIGTERM) after"), std::string::npos) << err;
  EXPECT_NE(err.find("manifest.json is valid: rerun with --resume to go on"), std::string::npos)
      << err;
  const std::string manifest = Slurp(out / "manifest.json");
  int listed = 0;
  for (size_t at = manifest.find("\"frame_0"); at != std::string::npos;
       at = manifest.find("\"frame_0", at + 1)) {
    ++listed;
    Image img;
    EXPECT_EQ(ReadPng((out / manifest.substr(at + 1, 15)).string(), &img).message(), "");
  }
  EXPECT_GE(listed, 3);
  EXPECT_FALSE(HasEntryContaining(out, ".tmp-"));
}

// ---------------------------------------------------------------------------------------
// --video: its folder is checked before anything starts; ffmpeg's failure says why.

TEST(CliRobust, VideoIntoAMissingFolderFailsBeforeAnything) {
  const fs::path dir = Scratch("video_folder");
  const CmdResult r = RunIn(dir, "render " + kData + "small.yaml -o out --video " +
                                     Q(dir / "missing" / "shot.mp4"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("guidesim render: error: --video: the folder of '" +
                       (dir / "missing" / "shot.mp4").string() + "', '" +
                       (dir / "missing").string() + "', does not exist"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Entries(dir), std::vector<std::string>{});  // no out/, no manifest, no log
}

TEST(CliRobust, FailingFfmpegSaysWhyAndLeavesNothing) {
  const fs::path dir = Scratch("video_fail");
  fs::create_directories(dir / "bin");
  const fs::path fake = dir / "bin" / "ffmpeg";
  struct Case {
    const char* script;
    const char* reason;
  };
  for (const Case& c :
       {Case{"echo \"Unknown encoder 'libx264'\" >&2; exit 1", "Unknown encoder 'libx264'"},
        Case{"exit 3", "ffmpeg exited with status 3"}}) {
    std::ofstream(fake) << "#!/bin/sh\n" << c.script << "\n";
    fs::permissions(fake, fs::perms::owner_all);
    // 320x240 frames overflow the pipe at once: the first frame meets the closed pipe.
    for (const char* frames : {"", " --no-frames"}) {
      const CmdResult r =
          RunIn(dir, "render " + kData + "small.yaml -o deep/out --width 320 --height 240 --video " +
                         Q(dir / "v.mp4") + frames,
                "PATH=" + (dir / "bin").string() + ":$PATH");
      EXPECT_EQ(r.status, 1) << frames;
      EXPECT_NE(r.err.find("guidesim render: error: ffmpeg stopped taking frames for '" +
                           (dir / "v.mp4").string() + "': " + c.reason),
                std::string::npos)
          << frames << ": " << r.err;
      // No video, no frame folder (nor the one above it, made for it), no manifest, no log.
      EXPECT_EQ(Entries(dir), std::vector<std::string>{"bin"}) << frames << r.err;
    }
  }
}

// ---------------------------------------------------------------------------------------
// The smaller promises.

TEST(CliRobust, FramesForms) {
  int a = -1, b = -1;
  std::string e;
  EXPECT_TRUE(ParseFrameRange("5", 10, &a, &b, &e));
  EXPECT_EQ(a, 5);
  EXPECT_EQ(b, 5);
  EXPECT_TRUE(ParseFrameRange("5:", 10, &a, &b, &e));
  EXPECT_EQ(a, 5);
  EXPECT_EQ(b, 9);
  EXPECT_TRUE(ParseFrameRange(":3", 10, &a, &b, &e));
  EXPECT_EQ(a, 0);
  EXPECT_EQ(b, 3);
  EXPECT_TRUE(ParseFrameRange("2:4", 10, &a, &b, &e));
  EXPECT_EQ(a, 2);
  EXPECT_EQ(b, 4);
  for (const char* bad : {":", "", "x", "1:x", "1:2:3", " 1", "-1:"}) {
    EXPECT_FALSE(ParseFrameRange(bad, 10, &a, &b, &e)) << "[" << bad << "]";
  }
  EXPECT_FALSE(ParseFrameRange("10:", 10, &a, &b, &e));
  EXPECT_NE(e.find("outside the scene's frames 0:9"), std::string::npos) << e;

  const fs::path dir = Scratch("frames_forms");
  struct Case {
    const char* frames;
    std::vector<std::string> pngs;
  };
  for (const Case& c : {Case{"5", {"frame_00005.png"}},
                        Case{"3:", {"frame_00003.png", "frame_00004.png", "frame_00005.png"}},
                        Case{":1", {"frame_00000.png", "frame_00001.png"}}}) {
    const fs::path out = dir / (std::string("f") + std::to_string(c.pngs.size()));
    const CmdResult r = RunIn(dir, "render " + kData + "small.yaml -o " + Q(out) +
                                       " --samples 1 --frames " + c.frames);
    ASSERT_EQ(r.status, 0) << c.frames << r.err;
    EXPECT_EQ(Pngs(out), c.pngs) << c.frames;
  }
  const CmdResult colon = RunIn(dir, "render " + kData + "small.yaml -o x --frames :");
  EXPECT_EQ(colon.status, 2);
  EXPECT_NE(colon.err.find("--frames: expected A:B, A, A: or :B with whole numbers, got ':'"),
            std::string::npos)
      << colon.err;
}

// simulate --csv of a CSV too big to be meant (it used to write gigabytes): refused before
// anything is written, at the duration's line.
TEST(CliRobust, CsvRowsOverTheLimitAreRefused) {
  const fs::path dir = Scratch("csv_rows");
  std::string text = "guidesim: 1\nduration: 2\ntimestep: 1e-6\nsubsteps: 1\nbodies:\n";
  for (int i = 0; i < 5; ++i) {
    text += "  - name: b" + std::to_string(i) + "\n    shape: {sphere: {radius: 1}}\n";
  }
  std::ofstream(dir / "many.yaml") << text;
  fs::create_directories(dir / "csv");
  const CmdResult r = RunIn(dir, "simulate many.yaml --csv csv/t.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("many.yaml:2:11: error: duration 2 s at timestep 1e-06 s gives 10000005 "
                       "telemetry rows (2000001 times x 5 bodies); --csv is limited to 10000000 "
                       "rows"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_empty(dir / "csv"));
}

TEST(CliRobust, StatsComeAfterTheSummaryLine) {
  const CmdResult r = Guidesim("simulate " + kData + "small.yaml --stats");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::regex_match(
      r.out, std::regex("simulated 25 steps \\(0\\.5 s of animation\\) in [0-9.]+ s \\([0-9.]+ "
                        "steps/s\\)\nstats: steps=25 wall_s=[0-9.]+ ms_per_step=[0-9.]+ "
                        "contacts_max=\\d+\n")))
      << r.out;
}

TEST(CliRobust, ResumeSaysWhatItWroteAndKept) {
  const fs::path dir = Scratch("resume_counts");
  const std::string render = "render " + kData + "small.yaml -o " + Q(dir / "out");
  ASSERT_EQ(RunIn(dir, render).status, 0);
  fs::remove(dir / "out" / "frame_00001.png");
  fs::remove(dir / "out" / "frame_00004.png");
  const CmdResult r = RunIn(dir, render + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::regex_match(
      r.out, std::regex("wrote 2 frames, kept 4 by --resume \\(frame_00000.png .. "
                        "frame_00005.png\\) to .*out in [0-9.]+ s \\([0-9.]+ fps\\)\n")))
      << r.out;
}

// A full disk: the frames written whole before it are in the manifest (a 64 KiB tmpfs,
// which needs root; CI runs as root).
TEST(CliRobust, FullDiskKeepsTheManifestOfTheWholeFrames) {
  const fs::path mnt = Scratch("fulldisk");
  if (std::system(("mount -t tmpfs -o size=64k tmpfs " + mnt.string() + " 2>/dev/null").c_str()) !=
      0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
  }
  struct Unmount {
    fs::path at;
    ~Unmount() { std::system(("umount " + at.string()).c_str()); }
  } unmount{mnt};
  const CmdResult r = Guidesim("render " + kData + "small.yaml -o " + (mnt / "out").string() +
                               " --width 320 --height 240");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  const std::vector<std::string> pngs = Pngs(mnt / "out");
  ASSERT_GT(pngs.size(), 0u) << r.err;
  ASSERT_LT(pngs.size(), 6u);
  EXPECT_NE(r.err.find("manifest.json lists the " + std::to_string(pngs.size()) +
                       " frames written whole: rerun with --resume to go on"),
            std::string::npos)
      << r.err;
  const std::string manifest = Slurp(mnt / "out" / "manifest.json");
  for (const std::string& n : pngs) EXPECT_NE(manifest.find("\"" + n + "\""), std::string::npos) << n;
  EXPECT_EQ(std::count(manifest.begin(), manifest.end(), '"') % 2, 0);
  size_t listed = 0;
  for (size_t at = manifest.find("\"frame_0"); at != std::string::npos;
       at = manifest.find("\"frame_0", at + 1)) {
    ++listed;
  }
  EXPECT_EQ(listed, pngs.size());
}

// diff: --psnr alone judges by PSNR; --summary prints the summary only; heat maps only for
// frames that differ.
struct DiffFolders {
  fs::path root, ref, cand;
  explicit DiffFolders(const std::string& name) {
    root = Scratch(name);
    ref = root / "ref";
    cand = root / "new";
    fs::create_directories(ref);
    fs::create_directories(cand);
    for (int i = 0; i < 3; ++i) {
      Image im(20, 10);
      for (size_t k = 0; k < im.rgb.size(); ++k) im.rgb[k] = static_cast<std::uint8_t>(k * 7 + i);
      char n[32];
      std::snprintf(n, sizeof n, "frame_%05d.png", i);
      EXPECT_EQ(WritePng((ref / n).string(), im).message(), "");
      if (i == 1) im.rgb[0] = static_cast<std::uint8_t>(im.rgb[0] + 2);  // PSNR 70.8 dB
      EXPECT_EQ(WritePng((cand / n).string(), im).message(), "");
    }
  }
  std::string Args() const { return "diff " + Q(ref) + " " + Q(cand); }
};

TEST(CliRobust, DiffPsnrAloneJudgesByPsnr) {
  DiffFolders f("diff_psnr");
  EXPECT_EQ(FractionLimit(DiffArgs{}), std::optional<double>(0.0));
  CmdResult r = RunIn(f.root, f.Args() + " --psnr 44");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("3 frames compared, 0 failed"), std::string::npos) << r.out;
  r = RunIn(f.root, f.Args() + " --psnr 75");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("1 failed"), std::string::npos) << r.out;
  // Both given: both judge.
  EXPECT_EQ(RunIn(f.root, f.Args() + " --psnr 44 --max-fraction 0").status, 1);
  // Neither: any differing pixel fails, as before.
  EXPECT_EQ(RunIn(f.root, f.Args()).status, 1);
}

TEST(CliRobust, DiffSummaryAndHeatMapsOnlyWhereFramesDiffer) {
  DiffFolders f("diff_summary");
  const fs::path heat = f.root / "heat";
  fs::create_directories(heat);
  {
    Image stale(20, 10);
    // An old run's map.
    ASSERT_EQ(WritePng((heat / "frame_00002.png").string(), stale).message(), "");
  }
  const CmdResult r = RunIn(f.root, f.Args() + " --summary --out " + Q(heat));
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out,
            "diff: 3 frames compared, 1 failed, 0 missing, 0 extra, 0 size mismatches: FAILED\n");
  EXPECT_EQ(Entries(heat), std::vector<std::string>{"frame_00001.png"});
}

}  // namespace
}  // namespace guidesim
