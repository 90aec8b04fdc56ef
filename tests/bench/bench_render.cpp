// Render time per frame at 1280x720 for ~50 mixed primitives over a checker plane, shadows
// on, with 4x multisampling and without. The first frame (shader JIT, ~0.3 s) is rendered
// before timing starts. Poses move a little every iteration so no frame is a repeat.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "render/renderer.h"
#include "render/scenes.h"

namespace {

using namespace guidesim;

// CPU time of the whole process, all threads (llvmpipe rasterises on worker threads).
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void BM_RenderFrame(benchmark::State& state) {
  const int samples = static_cast<int>(state.range(0));
  const bool shadows = state.range(1) != 0;
  const Model model = testing::ManyPrimitivesScene(1280, 720, samples, 49);
  RenderOptions options = RenderOptions::FromModel(model);
  options.shadows = shadows;
  std::unique_ptr<Renderer> renderer;
  if (const Status s = Renderer::Create(model, options, &renderer); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  FrameSnapshot snapshot = testing::InitialSnapshot(model);
  std::vector<BodyPose>& poses = snapshot.poses;
  Image image;
  if (const Status s = renderer->Render(snapshot, &image); !s.ok()) {  // warm-up: shaders
    state.SkipWithError(s.message().c_str());
    return;
  }
  int frame = 0;
  const double cpu_start = ProcessCpuSeconds();
  double min_ms = 1e30;  // the fastest frame: robust against other load on the machine
  for (auto _ : state) {
    ++frame;
    for (size_t i = 1; i < poses.size(); ++i) {
      poses[i].position.y() = model.bodies[i].position.y() + 0.2 * std::sin(0.1 * frame + static_cast<double>(i));
    }
    const auto start = std::chrono::steady_clock::now();
    snapshot.frame = frame;
    if (const Status s = renderer->Render(snapshot, &image); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
    min_ms = std::min(min_ms, took.count());
    benchmark::DoNotOptimize(image.rgb.data());
  }
  // Process CPU per frame: less sensitive than wall time to other load on the machine.
  state.counters["cpu_ms_per_frame"] =
      1e3 * (ProcessCpuSeconds() - cpu_start) / static_cast<double>(std::max(frame, 1));
  state.counters["min_ms"] = min_ms;
  state.SetLabel(std::to_string(model.bodies.size() - 1) + " primitives + plane, " +
                 std::to_string(samples) + "x, shadows " + (shadows ? "on" : "off"));
}

}  // namespace

BENCHMARK(BM_RenderFrame)
    ->ArgNames({"samples", "shadows"})
    ->Args({4, 1})
    ->Args({1, 1})
    ->Args({4, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

BENCHMARK_MAIN();
