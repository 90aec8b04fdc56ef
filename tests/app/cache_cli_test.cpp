// The simulation cache from the command line (issue 10, points 2 and 3): simulate --cache,
// render --cache (byte-identical frames), --resume (byte-identical cache), a cache that stops
// early (the missing frames simulated from its last checkpoint), and the refusals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/run_guidesim.h"
#include "temp_dir.h"

namespace guidesim::test {
namespace {

const std::string kBird = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/bird/balls.yaml";
const std::string kKnockdown = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/knockdown.yaml";
// Small frames and every overlay: the trails accumulate over all the frames before.
const std::string kLook =
    " --width 64 --height 36 --samples 1 -q --overlay paths,targets,trails,forces,contacts";

fs::path Dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("guidesim_cache_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Every frame_*.png of `a` is in `b` with the same bytes, and there are `count` of them.
void ExpectSameFrames(const fs::path& a, const fs::path& b, size_t count) {
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(a)) {
    if (e.path().extension() == ".png") frames.push_back(e.path());
  }
  EXPECT_EQ(frames.size(), count);
  for (const fs::path& f : frames) {
    ASSERT_TRUE(fs::exists(b / f.filename())) << f.filename();
    EXPECT_TRUE(Slurp(f) == Slurp(b / f.filename())) << f.filename() << " differs";
  }
}

void Truncate(const fs::path& p, std::uintmax_t size) { fs::resize_file(p, size); }

TEST(CacheCli, RenderFromTheCacheIsByteIdentical) {
  const fs::path d = Dir("identical");
  const std::string cache = (d / "bird.gsc").string();
  CmdResult r = Guidesim("simulate " + ShellQuote(kBird) + " -q --cache " + ShellQuote(cache));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote the simulation cache"), std::string::npos) << r.out;
  r = Guidesim("render " + ShellQuote(kBird) + kLook + " --frames 100:140 -o " +
               ShellQuote((d / "plain").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  r = Guidesim("render " + ShellQuote(kBird) + kLook + " --frames 100:140 --cache " +
               ShellQuote(cache) + " -o " + ShellQuote((d / "cached").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // a complete cache: nothing simulated, nothing to say
  ExpectSameFrames(d / "plain", d / "cached", 41);
  // The manifests list the same state hashes.
  EXPECT_EQ(Slurp(d / "plain" / "manifest.json"), Slurp(d / "cached" / "manifest.json"));
}

TEST(CacheCli, ResumeEndsWithTheSameBytes) {
  const fs::path d = Dir("resume");
  const std::string full = (d / "full.gsc").string();
  CmdResult r = Guidesim("simulate " + ShellQuote(kBird) + " -q --checkpoint-every 10 --cache " +
                         ShellQuote(full));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string bytes = Slurp(full);
  ASSERT_GT(bytes.size(), 1000u);
  // An interrupted simulate leaves a prefix, torn anywhere: cut at several places.
  for (const double fraction : {0.03, 0.37, 0.5, 0.81, 0.999}) {
    const fs::path part = d / "part.gsc";
    fs::copy_file(full, part, fs::copy_options::overwrite_existing);
    Truncate(part, static_cast<std::uintmax_t>(fraction * static_cast<double>(bytes.size())));
    r = Guidesim("simulate " + ShellQuote(kBird) + " -q --resume --cache " +
                 ShellQuote(part.string()));
    ASSERT_EQ(r.status, 0) << fraction << ": " << r.err;
    EXPECT_NE(r.out.find("resumed at frame"), std::string::npos) << r.out;
    EXPECT_TRUE(Slurp(part) == bytes) << "cut at " << fraction << ": the resumed cache differs";
  }
}

TEST(CacheCli, FramesPastAnIncompleteCacheAreSimulatedFromItsCheckpoint) {
  const fs::path d = Dir("incomplete");
  const std::string cache = (d / "part.gsc").string();
  CmdResult r = Guidesim("simulate " + ShellQuote(kBird) + " -q --checkpoint-every 20 --cache " +
                         ShellQuote(cache));
  ASSERT_EQ(r.status, 0) << r.err;
  Truncate(cache, fs::file_size(cache) / 2);  // frames up to about 120, torn
  r = Guidesim("render " + ShellQuote(kBird) + kLook + " --frames 110:150 --cache " +
               ShellQuote(cache) + " -o " + ShellQuote((d / "cached").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("are simulated from its checkpoint at frame"), std::string::npos) << r.err;
  r = Guidesim("render " + ShellQuote(kBird) + kLook + " --frames 110:150 -o " +
               ShellQuote((d / "plain").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectSameFrames(d / "plain", d / "cached", 41);
}

TEST(CacheCli, ACacheOfAnotherSceneIsRefused) {
  const fs::path d = Dir("another");
  const std::string cache = (d / "knockdown.gsc").string();
  ASSERT_EQ(Guidesim("simulate " + ShellQuote(kKnockdown) + " -q --cache " + ShellQuote(cache)).status, 0);
  const CmdResult r = Guidesim("render " + ShellQuote(kBird) + kLook + " --cache " +
                               ShellQuote(cache) + " -o " + ShellQuote((d / "out").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("was made from another scene"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));  // nothing written
}

TEST(CacheCli, ACorruptedCacheIsNeverRenderedFrom) {
  const fs::path d = Dir("corrupt");
  const std::string cache = (d / "bird.gsc").string();
  ASSERT_EQ(Guidesim("simulate " + ShellQuote(kBird) + " -q --cache " + ShellQuote(cache)).status, 0);
  std::string bytes = Slurp(cache);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  std::ofstream(cache, std::ios::binary | std::ios::trunc) << bytes;
  const CmdResult r = Guidesim("render " + ShellQuote(kBird) + kLook + " --cache " +
                               ShellQuote(cache) + " -o " + ShellQuote((d / "out").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is corrupted"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(CacheCli, ASceneFileIsNotACache) {
  const fs::path d = Dir("scene");
  const fs::path copy = d / "scene.yaml";
  fs::copy_file(kBird, copy);
  const CmdResult r = Guidesim("simulate " + ShellQuote(kBird) + " -q --cache " +
                               ShellQuote(copy.string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is not a guidesim cache"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(copy), Slurp(kBird));  // the scene is untouched
}

TEST(CacheCli, UsageMistakes) {
  CmdResult r = Guidesim("simulate " + ShellQuote(kBird) + " -q --resume");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--resume needs --cache"), std::string::npos) << r.err;
  r = Guidesim("simulate " + ShellQuote(kBird) + " -q --resume --cache x.gsc --csv x.csv");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--csv cannot go with --resume"), std::string::npos) << r.err;
  // An option that would do nothing is refused, not ignored.
  r = Guidesim("simulate " + ShellQuote(kBird) + " -q --checkpoint-every 5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--checkpoint-every needs --cache"), std::string::npos) << r.err;
  r = Guidesim("simulate " + ShellQuote(kBird) + " -q --resume --cache x.gsc --checkpoint-every 5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--checkpoint-every cannot go with --resume"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("x.gsc"));
}

// --checkpoint-every takes 0 (none) to the cache's 1,000,000 frames: past either end, or not a
// whole number, a usage error naming the option and the range, before anything is written.
TEST(CacheCli, CheckpointEveryOutsideItsRangeIsAUsageError) {
  const fs::path d = Dir("checkpoint_every");
  const std::string cache = (d / "small.gsc").string();
  const std::string small = std::string(GUIDESIM_SOURCE_DIR) + "/tests/app/data/small.yaml";
  for (const std::string bad : {"1000001", "-1", "2.5", "99999999999", "x"}) {
    const CmdResult r = Guidesim("simulate " + ShellQuote(small) + " -q --cache " +
                                 ShellQuote(cache) + " --checkpoint-every " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_EQ(r.err.find("--checkpoint-every: expected a whole number from 0 to 1000000, got '" +
                         bad + "'\n"),
              0u)
        << r.err;
    EXPECT_FALSE(fs::exists(cache)) << bad;
  }
  for (const std::string good : {"1000000", "0"}) {
    const CmdResult r = Guidesim("simulate " + ShellQuote(small) + " -q --cache " +
                                 ShellQuote(cache) + " --checkpoint-every " + good);
    EXPECT_EQ(r.status, 0) << good << ": " << r.err;
    EXPECT_TRUE(fs::exists(cache)) << good;
    fs::remove(cache);
  }
}

TEST(CacheCli, ProfilePrintsEveryPhase) {
  const fs::path d = Dir("profile");
  CmdResult r = Guidesim("simulate " + ShellQuote(kKnockdown) + " -q --profile --cache " +
                         ShellQuote((d / "k.gsc").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* phase : {"guide", "detect", "solve", "integrate", "snapshot", "write"}) {
    EXPECT_NE(r.out.find(std::string("\n") + phase + " "), std::string::npos) << phase << r.out;
  }
  r = Guidesim("render " + ShellQuote(kKnockdown) + kLook + " --frames 0:5 --profile -o " +
               ShellQuote((d / "out").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* phase : {"guide", "detect", "solve", "integrate", "snapshot", "render", "encode",
                            "write", "total"}) {
    EXPECT_NE(r.out.find(std::string("\n") + phase + " "), std::string::npos) << phase << r.out;
  }
}

}  // namespace
}  // namespace guidesim::test
