// End-to-end frames per second (simulate, render, encode and write PNGs on a worker thread)
// against render-only frames per second (simulate and render), on scenes/bird.yaml at
// 1280x720 with 4x multisampling and shadows. Goal: end-to-end >= 90% of render-only.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "io/frame_writer.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "sim/frames.h"
#include "sim/world.h"

namespace guidesim {
namespace {

const Model& Demo() {
  static const Model model = [] {
    LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/bird.yaml");
    if (!r.model) {
      std::fprintf(stderr, "%s", r.diagnostics.Format().c_str());
      std::abort();
    }
    return *r.model;
  }();
  return model;
}

// Frames 0..59 of the bird; `encode_threads` < 0 renders only.
void RunShot(benchmark::State& state, int encode_threads) {
  const Model& model = Demo();
  RenderOptions options = RenderOptions::FromModel(model);
  options.width = 1280;
  options.height = 720;
  options.samples = 4;
  options.shadows = true;
  std::unique_ptr<Renderer> renderer;
  if (const Status s = Renderer::Create(model, options, &renderer); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "guidesim_bench_pipe";
  std::filesystem::create_directories(dir);
  Image image;
  {  // warm-up frame: shader compilation
    World w(model);
    RunFrames(w, 0, 0, [&](const FrameSnapshot& f) { return renderer->Render(f, &image).ok(); });
  }
  int frames = 0;
  for (auto _ : state) {
    World world(model);
    FrameWriter writer(encode_threads < 0 ? 0 : encode_threads);
    RunFrames(world, 0, 59, [&](const FrameSnapshot& f) {
      if (!renderer->Render(f, &image).ok()) return false;
      if (encode_threads >= 0) {
        writer.Submit((dir / ("frame_" + std::to_string(f.frame) + ".png")).string(),
                      std::move(image));
      }
      ++frames;
      return true;
    });
    (void)writer.Finish();
  }
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
}

void BM_RenderOnly(benchmark::State& state) { RunShot(state, -1); }
void BM_EndToEndPipelined(benchmark::State& state) { RunShot(state, 1); }
void BM_EndToEndInline(benchmark::State& state) { RunShot(state, 0); }
BENCHMARK(BM_RenderOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_EndToEndPipelined)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_EndToEndInline)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace
}  // namespace guidesim

BENCHMARK_MAIN();
