// The cost per frame of the implicit deformable bodies (issue 11): simulate and render
// frames 0..59 of the soft Simply Implicit (scenes/simply_implicit.yaml), of the rigid one
// (scenes/simply_implicit_rigid.yaml) and of the deformable wheel (scenes/wheel.yaml), at
// 1280x720 with 4x multisampling and shadows, no PNG encoding. Goal: the soft Simply
// Implicit within 1.3x the rigid one's time per frame. BM_*Simulate is the simulation and
// the frame snapshots (deformed meshes included) alone.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "render/renderer.h"
#include "scene/loader.h"
#include "sim/frames.h"
#include "sim/world.h"

namespace guidesim {
namespace {

const Model& Scene(const std::string& name) {
  static std::map<std::string, Model> models;
  auto it = models.find(name);
  if (it == models.end()) {
    LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/" + name + ".yaml");
    if (!r.model) {
      std::fprintf(stderr, "%s", r.diagnostics.Format().c_str());
      std::abort();
    }
    it = models.emplace(name, std::move(*r.model)).first;
  }
  return it->second;
}

void RunShot(benchmark::State& state, const std::string& name, bool render) {
  const Model& model = Scene(name);
  RenderOptions options = RenderOptions::FromModel(model);
  options.width = 1280;
  options.height = 720;
  options.samples = 4;
  options.shadows = true;
  std::unique_ptr<Renderer> renderer;
  if (render) {
    if (const Status s = Renderer::Create(model, options, &renderer); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
  }
  Image image;
  int frames = 0;
  for (auto _ : state) {
    World world(model);
    RunFrames(world, 0, 59, [&](const FrameSnapshot& f) {
      if (renderer && !renderer->Render(f, &image).ok()) return false;
      ++frames;
      return true;
    });
  }
  // Seconds per frame (Google Benchmark prints it with an SI prefix: 250m is 250 ms).
  state.counters["s_per_frame"] = benchmark::Counter(
      frames, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SimplyImplicitRigid(benchmark::State& s) { RunShot(s, "simply_implicit_rigid", true); }
void BM_SimplyImplicitSoft(benchmark::State& s) { RunShot(s, "simply_implicit", true); }
void BM_Wheel(benchmark::State& s) { RunShot(s, "wheel", true); }
void BM_SimplyImplicitRigidSimulate(benchmark::State& s) {
  RunShot(s, "simply_implicit_rigid", false);
}
void BM_SimplyImplicitSoftSimulate(benchmark::State& s) { RunShot(s, "simply_implicit", false); }
void BM_WheelSimulate(benchmark::State& s) { RunShot(s, "wheel", false); }
BENCHMARK(BM_SimplyImplicitRigid)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_SimplyImplicitSoft)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_Wheel)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_SimplyImplicitRigidSimulate)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_SimplyImplicitSoftSimulate)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_WheelSimulate)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace guidesim

BENCHMARK_MAIN();
