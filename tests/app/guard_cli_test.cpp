// The NaN and explosion guard from the command line: a scene that blows up stops with exit 1
// and the guard's message, and what was written before it is sound: the frames and their
// manifest, or the CSV rows.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/png.h"
#include "run_guidesim.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using test::Guidesim;
using test::Slurp;

// Thrown down at 1e5 m/s under 1e4 m/s^2 (both at their limits, so the scene is valid): past
// the guard's 1e6 m/s at t = 90 s. One frame a second, 16 x 16.
const char* kRunaway = R"(guidesim: 1
duration: 100
fps: 1
gravity: [0, -10000, 0]
render: {width: 16, height: 16, samples: 1}
camera: {position: [0, 0, 10], look_at: [0, 0, 0]}
bodies:
  - name: rock
    shape: {sphere: {radius: 0.1}}
    velocity: [0, -100000, 0]
)";

fs::path WriteScene(const fs::path& dir) {
  std::ofstream(dir / "runaway.yaml") << kRunaway;
  return dir / "runaway.yaml";
}

TEST(guard_cli, RenderStopsWithSoundFramesAndManifest) {
  const fs::path dir = test::ScratchDir("guidesim_guard_render");
  const fs::path scene = WriteScene(dir);
  const test::CmdResult r =
      Guidesim("render -q " + scene.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("error: body 'rock' moved too fast at t = 90.002 s"), std::string::npos)
      << r.err;
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) != 0) continue;
    Image image;
    EXPECT_EQ(ReadPng(e.path().string(), &image).message(), "") << name;
    EXPECT_EQ(image.width, 16);
    ++frames;
  }
  EXPECT_EQ(frames, 91);  // t = 0 .. 90 s
  const std::string manifest = Slurp(dir / "out" / "manifest.json");
  EXPECT_NE(manifest.find("frame_00090.png"), std::string::npos);
  EXPECT_EQ(manifest.find("frame_00091.png"), std::string::npos);
}

TEST(guard_cli, SimulateStopsAndKeepsTheSoundRows) {
  const fs::path dir = test::ScratchDir("guidesim_guard_simulate");
  const fs::path scene = WriteScene(dir);
  const test::CmdResult r =
      Guidesim("simulate -q " + scene.string() + " --csv " + (dir / "t.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("error: body 'rock' moved too fast at t = 90.002 s"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("(after 4500 of 5000 steps; '"), std::string::npos) << r.err;
  const std::string csv = Slurp(dir / "t.csv");
  EXPECT_NE(csv.find("\n90,rock,"), std::string::npos);
  EXPECT_EQ(csv.find("\n90.02,rock,"), std::string::npos);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(r.out.find("simulated"), std::string::npos);  // no success summary
}

}  // namespace
}  // namespace guidesim
