// A farm render from the command line (issue 13, points 1 and 2): `render --chunk` tasks
// rendering their frame ranges from one cache into one folder at once, and `guidesim merge`
// checking and merging them. The frames and the merged manifest of N chunks (N = 1, 3 and 4,
// uneven sizes, run concurrently) are byte-identical to one render's; a missing chunk is named
// and nothing is merged; a resubmitted chunk keeps its finished frames; the locks hold.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "app/run_guidesim.h"
#include "core/atomic_file.h"
#include "temp_dir.h"

namespace guidesim::test {
namespace {

const std::string kKnockdown = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/knockdown.yaml";
// Small frames, and the overlays whose trails grow over every frame before a chunk's first.
const std::string kLook = " --width 64 --height 36 --samples 1 -q --overlay paths,trails,contacts";
constexpr int kFrames = 121;  // knockdown: 4 s at 30 fps

std::vector<fs::path> Pngs(const fs::path& dir) {
  std::vector<fs::path> frames;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".png") frames.push_back(e.path().filename());
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

class FarmCli : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    cache_ = (dir_ / "knockdown.gsc").string();
    CmdResult r = Guidesim("simulate " + ShellQuote(kKnockdown) + " -q --cache " + ShellQuote(cache_));
    ASSERT_EQ(r.status, 0) << r.err;
    r = Guidesim("render " + ShellQuote(kKnockdown) + kLook + " --cache " + ShellQuote(cache_) +
                 " -o " + ShellQuote((dir_ / "single").string()));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  // `render --chunk` of frames a:b into `out`.
  CmdResult Chunk(const fs::path& out, int a, int b, const std::string& extra = "",
                  const std::string& look = kLook) {
    return Guidesim("render " + ShellQuote(kKnockdown) + look + " --cache " + ShellQuote(cache_) +
                    " -o " + ShellQuote(out.string()) + " --chunk --frames " + std::to_string(a) +
                    ":" + std::to_string(b) + extra);
  }
  CmdResult Merge(const fs::path& out, const std::string& extra = "") {
    return Guidesim("merge " + ShellQuote(kKnockdown) + " -q -o " + ShellQuote(out.string()) + extra);
  }
  // The chunks of `size` frames (the last one shorter), all at once, each in its own process.
  void RenderChunks(const fs::path& out, int size) {
    std::vector<std::pair<int, int>> ranges;
    for (int a = 0; a < kFrames; a += size) ranges.push_back({a, std::min(a + size, kFrames) - 1});
    std::vector<CmdResult> results(ranges.size());
    std::vector<std::thread> tasks;
    for (size_t i = 0; i < ranges.size(); ++i) {
      tasks.emplace_back([&, i]() { results[i] = Chunk(out, ranges[i].first, ranges[i].second); });
    }
    for (std::thread& t : tasks) t.join();
    for (size_t i = 0; i < ranges.size(); ++i) {
      ASSERT_EQ(results[i].status, 0) << ranges[i].first << ":" << ranges[i].second << ": "
                                      << results[i].err;
      EXPECT_NE(results[i].out.find("listed in " + (out / "chunks").string() + "/"),
                std::string::npos)
          << results[i].out;
    }
  }
  std::string cache_;
};

// Point 2: N = 1, 3 and 4 chunks (sizes 121; 50, 50, 21; 37, 37, 37, 10).
TEST_F(FarmCli, ChunksMergeIntoTheFramesOfOneRender) {
  for (const auto& [size, n] : std::vector<std::pair<int, int>>{{121, 1}, {50, 3}, {37, 4}}) {
    SCOPED_TRACE("chunks of " + std::to_string(size));
    const fs::path out = dir_ / ("farm" + std::to_string(n));
    RenderChunks(out, size);
    EXPECT_FALSE(fs::exists(out / "manifest.json"));  // the chunks list their own frames
    const CmdResult r = Merge(out);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("merged " + std::to_string(n) + (n == 1 ? " chunk " : " chunks ") +
                         "(frames 0:120 checked, 121 listed in all)"),
              std::string::npos)
        << r.out;
    const std::vector<fs::path> frames = Pngs(dir_ / "single");
    ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
    EXPECT_EQ(Pngs(out), frames);
    for (const fs::path& f : frames) {
      EXPECT_TRUE(Slurp(dir_ / "single" / f) == Slurp(out / f)) << f << " differs";
    }
    EXPECT_EQ(Slurp(out / "manifest.json"), Slurp(dir_ / "single" / "manifest.json"));
    EXPECT_FALSE(fs::exists(out / "chunks")) << "merge leaves the chunks' lists behind";
  }
}

// A chunk that never ran: named by its frames; nothing merged, so a rerun can finish it.
TEST_F(FarmCli, AMissingChunkIsNamedAndNothingIsMerged) {
  const fs::path out = dir_ / "farm";
  ASSERT_EQ(Chunk(out, 0, 59).status, 0);
  CmdResult r = Merge(out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("61 of the 121 frames 0:120 in '" + out.string() +
                       "' are missing or bad; nothing merged"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("missing 60:120: no chunk lists them"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
  EXPECT_TRUE(fs::exists(out / "chunks" / "chunk_00000-00059.json"));

  // A chunk stopped early (its last frames gone, its list short): the chunk is named.
  ASSERT_EQ(Chunk(out, 60, 120).status, 0);
  fs::remove(out / "frame_00100.png");
  r = Merge(out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad frame_00100.png: cannot read"), std::string::npos) << r.err;

  // The task resubmitted alone, with --resume: its finished frames are kept, the lost one redone.
  r = Chunk(out, 60, 120, " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 1 frame, kept 60 by --resume"), std::string::npos) << r.out;
  r = Merge(out);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const fs::path& f : Pngs(dir_ / "single")) {
    EXPECT_TRUE(Slurp(dir_ / "single" / f) == Slurp(out / f)) << f << " differs";
  }
  EXPECT_EQ(Slurp(out / "manifest.json"), Slurp(dir_ / "single" / "manifest.json"));

  // A finished folder: a chunk of other sizes resumes from manifest.json, rendering nothing.
  r = Chunk(out, 10, 30, " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 0 frames, kept 21 by --resume"), std::string::npos) << r.out;
}

// A chunk of another size (here another width): refused by the next chunk and by merge.
TEST_F(FarmCli, ChunksOfAnotherShotAreRefused) {
  const fs::path out = dir_ / "farm";
  ASSERT_EQ(Chunk(out, 0, 9, "", " --width 32 --height 36 --samples 1 -q").status, 0);
  CmdResult r = Chunk(out, 10, 19);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("output folder '" + out.string() +
                       "' holds frames of another shot (chunks/chunk_00000-00009.json: "),
            std::string::npos)
      << r.err;
  ASSERT_EQ(Chunk(out, 10, 19, " --force").status, 0);
  r = Merge(out, " --frames 10:19");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("chunks/chunk_00000-00009.json is of another shot (32x36 at 1x samples, "
                       "not 64x36 at 1x)"),
            std::string::npos)
      << r.err;
  r = Merge(out, " --frames 10:19 --force");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("dropped 1 manifest of another shot or unreadable (--force)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "chunks"));

  // A chunk list that is not one (a damaged file): refused, and dropped with --force.
  fs::create_directories(out / "chunks");
  { std::ofstream(out / "chunks" / "chunk_00000-00009.json") << "{bad"; }
  r = Merge(out, " --frames 10:19");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("chunks/chunk_00000-00009.json: cannot be read: not a guidesim manifest"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(out / "manifest.json")) << "the merged one stays";
  r = Merge(out, " --frames 10:19 --force");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "chunks"));
}

// Chunks share the folder; each chunk's frames are its own; a whole render or a merge waits
// for no chunk (refused while one runs). The test holds the locks the way a running task does.
TEST_F(FarmCli, TheLocksKeepTasksApart) {
  const fs::path out = dir_ / "farm";
  ASSERT_EQ(Chunk(out, 0, 9).status, 0);
  {
    FolderLock shared;  // a chunk running
    ASSERT_TRUE(shared.Acquire(out.string(), FolderLock::Mode::kShared).ok());
    EXPECT_EQ(Chunk(out, 10, 19).status, 0) << "chunks render side by side";
    CmdResult r = Merge(out);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("output folder '" + out.string() +
                         "' is in use by another guidesim (a render or the chunks of a farm "
                         "render)"),
              std::string::npos)
        << r.err;
    r = Guidesim("render " + ShellQuote(kKnockdown) + kLook + " --cache " + ShellQuote(cache_) +
                 " -o " + ShellQuote(out.string()) + " --frames 0:3");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("is in use by another guidesim"), std::string::npos) << r.err;
  }
  {
    FolderLock same_frames;  // the same chunk still running (a task resubmitted too early)
    ASSERT_TRUE(same_frames
                    .Acquire((out / "chunks").string(), FolderLock::Mode::kExclusive,
                             ".chunk_00000-00009.lock")
                    .ok());
    const CmdResult r = Chunk(out, 0, 9, " --resume");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("frames 0:9 of output folder '" + out.string() +
                         "' is in use by another guidesim (process " +
                         std::to_string(::getpid()) + ")"),
              std::string::npos)
        << r.err;
  }
  EXPECT_EQ(Merge(out, " --frames 0:19").status, 0);
}

TEST_F(FarmCli, UsageErrors) {
  const fs::path out = dir_ / "farm";
  CmdResult r = Guidesim("render " + ShellQuote(kKnockdown) + kLook + " --chunk --video " +
                         ShellQuote((dir_ / "v.mp4").string()) + " -o " + ShellQuote(out.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--chunk makes no video: 'guidesim merge --video' makes it"),
            std::string::npos)
      << r.err;
  r = Guidesim("render " + ShellQuote(kKnockdown) + kLook + " --chunk --compare timed -o " +
               ShellQuote(out.string()));
  EXPECT_EQ(r.status, 2);
  r = Merge(out, " --frames 5:500");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--frames: 5:500 is outside the scene's frames 0:120"), std::string::npos)
      << r.err;
  r = Merge(out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no output folder '" + out.string() + "': nothing to merge"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// merge --video: the video of the merged frames, as many as the shot has.
TEST_F(FarmCli, MergeMakesTheVideo) {
  const fs::path out = dir_ / "farm";
  RenderChunks(out, 61);
  const fs::path video = dir_ / "shot.mp4";
  const CmdResult r = Merge(out, " --video " + ShellQuote(video.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string probe = dir_.string() + "/probe.txt";
  ASSERT_EQ(std::system(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                         "stream=nb_read_frames,width,height -of csv=p=0 " +
                         ShellQuote(video.string()) + " > " + ShellQuote(probe))
                            .c_str()),
            0);
  EXPECT_EQ(Slurp(probe), "64,36,121\n");
}

}  // namespace
}  // namespace guidesim::test
