// The frames of a shot (shot/frame_source.h): from a cache they are the frames a simulation
// makes, bit for bit, guidance samples included (the report reads them); a cache that stops
// early is finished from its last checkpoint, whose pending samples carry over; a cache of
// another build is refused; a stop request stops.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../cache/cache_test_util.h"
#include "../temp_dir.h"
#include "scene/loader.h"
#include "shot/frame_source.h"
#include "shot/shot.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

class FrameSourceTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    // The bird hit by balls: both actuators, contacts, frames between timesteps (30 fps on
    // 0.02 s), so that checkpoints fall between frames with samples pending.
    scene_ = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/bird/balls.yaml";
    LoadResult r = LoadScene(scene_);
    ASSERT_TRUE(r.model) << r.diagnostics.Format();
    model_ = *r.model;
  }
  std::vector<std::string> Frames(const ShotFramesOptions& o, ShotFramesResult* result,
                                  Status* status) {
    std::vector<std::string> out;
    *status = ForEachShotFrame(model_, o, -1, [&](const FrameSnapshot& f) {
      out.push_back(test::Dump(f));
      return true;
    }, result);
    return out;
  }
  std::string WriteCache(int checkpoint_every) {
    SimulateShotOptions o;
    o.scene_path = scene_;
    o.cache = (dir_ / "shot.gsc").string();
    o.checkpoint_every = checkpoint_every;
    o.build_id = "test build";
    const ShotResult r = SimulateShot(model_, o);
    EXPECT_EQ(r.exit, ShotExit::kOk) << r.error;
    return o.cache;
  }
  std::string scene_;
  Model model_;
};

TEST_F(FrameSourceTest, ACacheGivesTheSimulatedFramesBitForBit) {
  ShotFramesOptions sim;
  sim.scene_path = scene_;
  ShotFramesResult result;
  Status st;
  const std::vector<std::string> simulated = Frames(sim, &result, &st);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(static_cast<std::int64_t>(simulated.size()), model_.FrameCount());
  EXPECT_EQ(result.note, "");

  ShotFramesOptions cached = sim;
  cached.cache = WriteCache(7);
  cached.build_id = "test build";
  const std::vector<std::string> read = Frames(cached, &result, &st);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(result.note, "");
  ASSERT_EQ(read.size(), simulated.size());
  for (size_t i = 0; i < read.size(); ++i) ASSERT_EQ(read[i], simulated[i]) << "frame " << i;

  // Cut the cache inside a frame record after its third checkpoint: the frames after that
  // checkpoint are simulated from it, with the samples it held, and are still the same.
  const std::uintmax_t size = fs::file_size(cached.cache);
  fs::resize_file(cached.cache, size / 2);
  const std::vector<std::string> resumed = Frames(cached, &result, &st);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_NE(result.note.find("are simulated from its checkpoint at frame"), std::string::npos)
      << result.note;
  ASSERT_EQ(resumed.size(), simulated.size());
  for (size_t i = 0; i < resumed.size(); ++i) ASSERT_EQ(resumed[i], simulated[i]) << "frame " << i;
}

TEST_F(FrameSourceTest, ACacheOfAnotherBuildIsRefused) {
  ShotFramesOptions o;
  o.scene_path = scene_;
  o.cache = WriteCache(25);
  o.build_id = "another build";
  ShotFramesResult result;
  Status st;
  const std::vector<std::string> frames = Frames(o, &result, &st);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(frames.empty());
  EXPECT_EQ(st.message(), "cache '" + o.cache +
                              "' was made by another build of guidesim (build 'test build', "
                              "this build 'another build'): simulate it again");
}

TEST_F(FrameSourceTest, AStopRequestStopsAfterTheFrame) {
  ShotFramesOptions o;
  o.scene_path = scene_;
  int calls = 0;
  o.stop = [&]() { return ++calls == 3 ? 15 : 0; };
  ShotFramesResult result;
  Status st;
  const std::vector<std::string> frames = Frames(o, &result, &st);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(frames.size(), 3u);
  EXPECT_TRUE(result.stopped);
  EXPECT_EQ(result.signal, 15);
}

// Frames without the deformed surfaces (what the report asks for): no per-frame mesh, all
// else the same bit for bit.
TEST(FrameSource, FramesWithoutMeshesAreTheSameButForThem) {
  const std::string scene = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/examples/squash.yaml";
  LoadResult r = LoadScene(scene);
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  ShotFramesOptions with, without;
  with.scene_path = without.scene_path = scene;
  without.meshes = false;
  std::vector<FrameSnapshot> a, b;
  ShotFramesResult result;
  ASSERT_TRUE(ForEachShotFrame(*r.model, with, -1, [&](const FrameSnapshot& f) {
                a.push_back(f);
                return true;
              }, &result).ok());
  ASSERT_TRUE(ForEachShotFrame(*r.model, without, -1, [&](const FrameSnapshot& f) {
                b.push_back(f);
                return true;
              }, &result).ok());
  ASSERT_EQ(a.size(), b.size());
  size_t meshes = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    meshes += a[i].meshes.size();
    EXPECT_TRUE(b[i].meshes.empty()) << "frame " << i;
    a[i].meshes.clear();
    ASSERT_EQ(test::Dump(a[i]), test::Dump(b[i])) << "frame " << i;
  }
  EXPECT_GT(meshes, 0u);  // the balls land: there were surfaces to leave out
}

}  // namespace
}  // namespace guidesim
