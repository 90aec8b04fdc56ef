// World::Step for a chain of 100 hinged capsule links (0.26 m each, axis Z) hanging from a
// static anchor, released from horizontal: joints plus the links' contacts with each other.
// Reports the cost per timestep and per substep (counters "per_step", "per_substep", in s).
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "scene/model.h"
#include "sim/builders.h"
#include "sim/world.h"

namespace {

using namespace guidesim;


void BM_Chain100Step(benchmark::State& state) {
  const Model m = test::HingedChain(100, 1e9);
  World w(m);
  for (int i = 0; i < 50; ++i) w.Step();  // let it fall and bend a little (1 s)
  for (auto _ : state) {
    w.Step();
    benchmark::DoNotOptimize(w.state().bodies.back().x);
  }
  const double steps = static_cast<double>(state.iterations());
  // Seconds per timestep and per substep (printed with SI prefixes: "790u" is 790 us).
  state.counters["per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["per_substep"] = benchmark::Counter(
      steps * m.substeps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Chain100Step)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
