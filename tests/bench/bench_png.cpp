// PNG encode time per frame at 1280x720, on a real rendered frame of scenes/demo.yaml
// (content matters for compression speed). Goal on the 2-core machine: <= 10 ms.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "io/png.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "sim/frames.h"
#include "sim/world.h"

namespace guidesim {
namespace {

const Image& DemoFrame() {
  static const Image image = [] {
    LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/demo.yaml");
    if (!r.model) {
      std::fprintf(stderr, "%s", r.diagnostics.Format().c_str());
      std::abort();
    }
    static const Model model = *r.model;
    RenderOptions options = RenderOptions::FromModel(model);
    options.width = 1280;
    options.height = 720;
    std::unique_ptr<Renderer> renderer;
    if (const Status s = Renderer::Create(model, options, &renderer); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      std::abort();
    }
    World world(model);
    Image img;
    // Frame 30 (t = 1 s): the bodies are in the air, spread over the picture.
    RunFrames(world, 30, 30, [&](const FrameSnapshot& f) { return renderer->Render(f, &img).ok(); });
    return img;
  }();
  return image;
}

void BM_EncodePng1280x720(benchmark::State& state) {
  const Image& img = DemoFrame();
  std::string bytes;
  PngOptions options;
  options.compression_level = static_cast<int>(state.range(0));
  for (auto _ : state) {
    if (Status s = EncodePng(img, &bytes, options); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      break;
    }
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_EncodePng1280x720)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace guidesim

BENCHMARK_MAIN();
