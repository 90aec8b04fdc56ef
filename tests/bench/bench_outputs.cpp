// The writers' cost in the shot's length (issue 22, point 3): the manifest of N frames written
// and read back, N = 1e3 .. 1e6. Linear: 1e6 frames (a 70 MB manifest) in well under a second
// to write (docs/security.md, "Bounded writers").
#include <benchmark/benchmark.h>

#include <string>

#include "core/hash.h"
#include "shot/manifest.h"

namespace guidesim {
namespace {

Manifest ManifestOf(std::int64_t frames) {
  Manifest m;
  m.version = "bench";
  m.scene_hash = HashHex(1);
  m.fps = 24;
  m.width = 1280;
  m.height = 720;
  m.samples = 4;
  m.frame_count = static_cast<int>(frames);
  for (std::int64_t f = 0; f < frames; ++f) m.frames[FrameFileName(f)] = {HashHex(Fnv1a64(&f, sizeof f)), HashHex(0)};
  return m;
}

void BM_ManifestToJson(benchmark::State& state) {
  const Manifest m = ManifestOf(state.range(0));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = m.ToJson();
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}

void BM_ManifestFromJson(benchmark::State& state) {
  const std::string text = ManifestOf(state.range(0)).ToJson();
  for (auto _ : state) {
    Manifest m;
    if (!Manifest::FromJson(text, &m).ok()) state.SkipWithError("not read back");
    benchmark::DoNotOptimize(m.frames.size());
  }
}

BENCHMARK(BM_ManifestToJson)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ManifestFromJson)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace guidesim

BENCHMARK_MAIN();
