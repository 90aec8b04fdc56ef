// The attacker's suite (docs/security.md): what a careless or hostile user who can write into
// an output folder, or who names outputs on the command line, can make guidesim do. Each test
// plants the trap, runs the real binary and checks that nothing outside what it was told is
// written, followed, replaced or removed. Run as root in CI (where permissions stop nothing),
// and as an unprivileged user where that changes the outcome (UnprivilegedRunIsRefusedTheSame).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/run_guidesim.h"
#include "core/atomic_file.h"
#include "temp_dir.h"

namespace guidesim::test {
namespace {

const std::string kSmall = std::string(GUIDESIM_SOURCE_DIR) + "/tests/app/data/small.yaml";
const std::string kLook = " --width 32 --height 24 --samples 1 -q";

void Put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

class Security : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    // A world-writable folder without the sticky bit: the kernel's protected_symlinks does not
    // stop links there, so only guidesim's own care does.
    fs::permissions(dir_, fs::perms::all);
    victim_ = dir_ / "victim.txt";
    Put(victim_, "precious\n");
    scene_ = dir_ / "scene.yaml";
    fs::copy_file(kSmall, scene_);
  }
  std::string Victim() const { return Slurp(victim_); }
  CmdResult Render(const fs::path& out, const std::string& extra = "") {
    return Guidesim("render " + ShellQuote(scene_.string()) + kLook + " -o " +
                    ShellQuote(out.string()) + extra);
  }
  fs::path victim_, scene_;
};

// 1. The temporary files: unpredictable, created O_EXCL | O_NOFOLLOW in the folder.
TEST_F(Security, TemporaryNamesAreUnpredictableAndNeverFollowed) {
  Folder folder;
  ASSERT_TRUE(folder.Open(dir_.string()).ok());
  std::vector<std::string> temps;
  for (int k = 0; k < 2; ++k) {
    AtomicFile f(folder, "out.bin");
    ASSERT_TRUE(f.Open().ok());
    for (const std::string& n : folder.Names()) {
      if (n.rfind(".out.bin.tmp-", 0) == 0 &&
          std::find(temps.begin(), temps.end(), n) == temps.end()) {
        temps.push_back(n);
        EXPECT_TRUE(folder.IsRegularFile(n)) << n;
      }
    }
    ASSERT_TRUE(f.Commit().ok());
  }
  ASSERT_EQ(temps.size(), 2u);
  EXPECT_NE(temps[0], temps[1]);
  // No process id or counter in it: 16 hex digits of getrandom.
  EXPECT_EQ(temps[0].size(), std::string(".out.bin.tmp-").size() + 16);
  EXPECT_EQ(temps[0].find(std::to_string(::getpid())), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / temps[0]));  // renamed away
}

TEST_F(Security, AFrameNamedByALinkIsNotWrittenThrough) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  fs::create_symlink(victim_, out / "frame_00000.png");
  // A frame with no manifest: refused as someone else's (point 2) ...
  CmdResult r = Render(out);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("holds 1 frame file (frame_00000.png) but no manifest.json"),
            std::string::npos) << r.err;
  // ... and with --force, the link is refused by the writer, never followed.
  r = Render(out, " --force");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("frame_00000.png': it is a symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(Victim(), "precious\n");
  EXPECT_TRUE(fs::is_symlink(out / "frame_00000.png"));
}

TEST_F(Security, AManifestNamedByALinkIsNeitherReadNorReplaced) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  fs::create_symlink(victim_, out / "manifest.json");
  for (const std::string extra : {"", " --force"}) {
    const CmdResult r = Render(out, extra);
    EXPECT_EQ(r.status, 1) << extra << r.err;
    EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  }
  EXPECT_EQ(Victim(), "precious\n");
}

// 2. merge: a chunks folder that is a link, and forged frame names.
class SecurityMerge : public Security {
 protected:
  void SetUp() override {
    Security::SetUp();
    out_ = dir_ / "shot";
    const CmdResult r = Guidesim("render " + ShellQuote(scene_.string()) + kLook + " -o " +
                                 ShellQuote(out_.string()) + " --chunk --frames 0:4");
    ASSERT_EQ(r.status, 0) << r.err;
    list_ = out_ / "chunks" / "chunk_00000-00004.json";
    ASSERT_TRUE(fs::exists(list_));
  }
  CmdResult Merge(const std::string& extra = "") {
    return Guidesim("merge " + ShellQuote(scene_.string()) + " -q -o " + ShellQuote(out_.string()) +
                    " --frames 0:4" + extra);
  }
  fs::path out_, list_;
};

TEST_F(SecurityMerge, AChunksFolderThatIsALinkIsRefusedAndNothingElsewhereRemoved) {
  const fs::path elsewhere = dir_ / "elsewhere";
  fs::rename(out_ / "chunks", elsewhere);
  fs::create_symlink(elsewhere, out_ / "chunks");
  Put(elsewhere / "chunk_00005-00009.json", "someone's\n");
  Put(elsewhere / ".chunk_00000-00004.lock", "");
  for (const std::string extra : {"", " --force"}) {
    const CmdResult r = Merge(extra);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("chunks' is a symbolic link"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::exists(elsewhere / "chunk_00000-00004.json"));
  EXPECT_TRUE(fs::exists(elsewhere / "chunk_00005-00009.json"));
  EXPECT_TRUE(fs::exists(elsewhere / ".chunk_00000-00004.lock"));
  EXPECT_FALSE(fs::exists(out_ / "manifest.json"));
}

TEST_F(SecurityMerge, ForgedFrameNamesAreNeverCopiedIntoTheManifest) {
  const std::string text = Slurp(list_);
  const std::string good = "\"frame_00000.png\"";
  ASSERT_NE(text.find(good), std::string::npos);
  for (const std::string forged : {"../../x.png", "/etc/passwd", "frame_99999.png", "frame_0.png",
                                   "frame_00000.png/../../y"}) {
    std::string t = text;
    t.replace(t.find(good), good.size(), "\"" + forged + "\"");
    Put(list_, t);
    CmdResult r = Merge();
    EXPECT_EQ(r.status, 1) << forged << ": " << r.err;
    EXPECT_NE(r.err.find("which is no frame of its shot"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out_ / "manifest.json")) << forged;
    // --force drops the forged list: its frames are then missing, and nothing is merged.
    r = Merge(" --force");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_FALSE(fs::exists(out_ / "manifest.json")) << forged;
  }
  Put(list_, text);
  const CmdResult r = Merge();
  EXPECT_EQ(r.status, 0) << r.err;
  const std::string merged = Slurp(out_ / "manifest.json");
  EXPECT_EQ(merged.find(".."), std::string::npos);
  EXPECT_EQ(merged.find("passwd"), std::string::npos);
}

// 3. The CSVs: devices, FIFOs, links, the scene, the cache, and one file under two names.
TEST_F(Security, ACsvNeverReplacesADeviceAFifoOrALink) {
  std::vector<fs::path> targets;
  if (::geteuid() == 0) {
    const fs::path dev = dir_ / "null";  // a second /dev/null: replacing it would be the bug
    ASSERT_EQ(::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
    targets.push_back(dev);
  }
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0666), 0);
  targets.push_back(fifo);
  fs::create_symlink("/dev/null", dir_ / "link_to_device");
  targets.push_back(dir_ / "link_to_device");
  fs::create_symlink(victim_, dir_ / "link_to_file");
  targets.push_back(dir_ / "link_to_file");
  fs::create_symlink(dir_ / "nowhere", dir_ / "dangling");
  targets.push_back(dir_ / "dangling");
  for (const fs::path& t : targets) {
    const fs::file_status before = fs::symlink_status(t);
    for (const std::string option : {"--csv", "--contacts-csv", "--events-csv", "--cache"}) {
      const CmdResult r = Guidesim("simulate " + ShellQuote(scene_.string()) + " -q " + option +
                                   " " + ShellQuote(t.string()));
      EXPECT_EQ(r.status, 1) << t << " " << option << ": " << r.err;
      EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
      EXPECT_EQ(fs::symlink_status(t).type(), before.type()) << t << " " << option;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "nowhere"));
  EXPECT_EQ(Victim(), "precious\n");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST_F(Security, NoOutputReplacesAFileTheRunReads) {
  const std::string scene = ShellQuote(scene_.string());
  const std::string scene_bytes = Slurp(scene_);
  for (const std::string option : {"--csv", "--events-csv", "--contacts-csv", "--cache"}) {
    const CmdResult r = Guidesim("simulate " + scene + " -q " + option + " " + scene);
    EXPECT_EQ(r.status, 2) << option << ": " << r.err;
    EXPECT_NE(r.err.find(option + " names SCENE"), std::string::npos) << r.err;
  }
  // Through another spelling, and a hard link.
  const CmdResult dotted = Guidesim("simulate " + scene + " -q --csv " +
                                    ShellQuote((dir_ / "." / "scene.yaml").string()));
  EXPECT_EQ(dotted.status, 2) << dotted.err;
  fs::create_hard_link(scene_, dir_ / "hard.csv");
  const CmdResult hard = Guidesim("simulate " + scene + " -q --csv " +
                                  ShellQuote((dir_ / "hard.csv").string()));
  EXPECT_EQ(hard.status, 2) << hard.err;
  EXPECT_EQ(Slurp(scene_), scene_bytes);

  // The cache being written, and the cache being read.
  const std::string cache = ShellQuote((dir_ / "c.gsc").string());
  CmdResult r = Guidesim("simulate " + scene + " -q --cache " + cache + " --csv " + cache);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--csv and --cache name one file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.gsc"));
  ASSERT_EQ(Guidesim("simulate " + scene + " -q --cache " + cache).status, 0);
  const std::string cache_bytes = Slurp(dir_ / "c.gsc");
  fs::copy_file(dir_ / "c.gsc", dir_ / "c.mp4");
  r = Guidesim("render " + scene + kLook + " --cache " + ShellQuote((dir_ / "c.mp4").string()) +
               " --no-frames --video " + ShellQuote((dir_ / "c.mp4").string()));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--video names --cache"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(dir_ / "c.mp4"), cache_bytes);
  fs::copy_file(dir_ / "c.gsc", dir_ / "c.glb");
  r = Guidesim("export " + scene + " -q --cache " + ShellQuote((dir_ / "c.glb").string()) +
               " -o " + ShellQuote((dir_ / "c.glb").string()));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Slurp(dir_ / "c.gsc"), cache_bytes);
  // The scene inside the output folder, under a name the render writes.
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  fs::copy_file(scene_, out / "manifest.json");
  r = Guidesim("render " + ShellQuote((out / "manifest.json").string()) + kLook + " -o " +
               ShellQuote(out.string()) + " --force");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("it is the scene file this run reads"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out / "manifest.json"), scene_bytes);
}

TEST_F(Security, TwoOutputsUnderTwoSpellingsAreOneFile) {
  const std::string scene = ShellQuote(scene_.string());
  const std::string a = ShellQuote((dir_ / "a.csv").string());
  const std::string dot_a = ShellQuote((dir_ / "." / "a.csv").string());
  CmdResult r = Guidesim("simulate " + scene + " -q --csv " + a + " --contacts-csv " + dot_a);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--csv and --contacts-csv name one file"), std::string::npos) << r.err;
  r = RunIn(dir_, "simulate scene.yaml -q --csv a.csv --events-csv " + a);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "a.csv"));
  // An existing file under a second name (a hard link) is the same file too.
  Put(dir_ / "a.csv", "old\n");
  fs::create_hard_link(dir_ / "a.csv", dir_ / "b.csv");
  r = Guidesim("simulate " + scene + " -q --csv " + a + " --contacts-csv " +
               ShellQuote((dir_ / "b.csv").string()));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Slurp(dir_ / "a.csv"), "old\n");
}

// 4. A folder of someone's frames is not overwritten without --force.
TEST_F(Security, FramesWithoutAManifestAreSomeoneElses) {
  const fs::path out = dir_ / "theirs";
  fs::create_directories(out);
  Put(out / "frame_00000.png", "their frame");
  Put(out / "frame_00003.png", "their frame");
  CmdResult r = Render(out);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("holds 2 frame files (frame_00000.png, ...) but no manifest.json"),
            std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out / "frame_00000.png"), "their frame");
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
  r = Render(out, " --force");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(Slurp(out / "frame_00000.png"), "their frame");
  // Other files are no frames: a folder of notes is written into as before.
  const fs::path notes = dir_ / "notes";
  fs::create_directories(notes);
  Put(notes / "frame_notes.txt", "x");
  EXPECT_EQ(Render(notes).status, 0);
}

// 5. The events CSV streams to disk (an interrupted or failed run keeps no partial file).
TEST_F(Security, TheEventsCsvIsWrittenWholeOrNotAtAll) {
  const std::string relay = ShellQuote(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/sync/relay.yaml");
  const fs::path events = dir_ / "events.csv";
  const CmdResult r = Guidesim("simulate " + relay + " -q --events-csv " + ShellQuote(events.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = Slurp(events);
  EXPECT_EQ(text.rfind("time,script,from,to,event\n", 0), 0u) << text.substr(0, 80);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 3);
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

// An unprivileged user, where permissions are no longer what stops a write: the same refusals.
TEST_F(Security, UnprivilegedRunIsRefusedTheSame) {
  if (::geteuid() != 0) GTEST_SKIP() << "run as root to switch to an unprivileged user";
  if (std::system("command -v setpriv >/dev/null 2>&1") != 0) GTEST_SKIP() << "no setpriv";
  const std::string as_nobody = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  // The build folder may sit where nobody cannot reach it (a clone under a private folder).
  if (std::system((as_nobody + kBinary + " --version >/dev/null 2>&1").c_str()) != 0) {
    GTEST_SKIP() << "the unprivileged user cannot run " << kBinary;
  }
  fs::permissions(scene_, fs::perms::all);
  fs::permissions(victim_, fs::perms::all);
  fs::create_symlink(victim_, dir_ / "link.csv");
  const std::string cmd = as_nobody + kBinary + " simulate " + ShellQuote(scene_.string()) +
                          " -q --csv " + ShellQuote((dir_ / "link.csv").string()) +
                          " 2>/dev/null";
  const int raw = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 1) << raw;
  const std::string same = as_nobody + kBinary + " simulate " + ShellQuote(scene_.string()) +
                           " -q --csv " + ShellQuote(scene_.string()) + " 2>/dev/null";
  const int raw2 = std::system(same.c_str());
  EXPECT_TRUE(WIFEXITED(raw2) && WEXITSTATUS(raw2) == 2) << raw2;
  // And what nobody may write, it writes: a CSV in the world-writable folder.
  const std::string ok = as_nobody + kBinary + " simulate " + ShellQuote(scene_.string()) +
                         " -q --csv " + ShellQuote((dir_ / "mine.csv").string());
  EXPECT_EQ(std::system(ok.c_str()), 0);
  EXPECT_TRUE(fs::exists(dir_ / "mine.csv"));
  EXPECT_EQ(Victim(), "precious\n");
}

}  // namespace
}  // namespace guidesim::test
