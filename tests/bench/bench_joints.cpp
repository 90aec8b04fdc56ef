// World::Step for a chain of 100 hinged capsule links (0.26 m each, axis Z) hanging from a
// static anchor, released from horizontal: joints plus the links' contacts with each other.
// Reports the cost per timestep and per substep (counters "per_step", "per_substep", in s).
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "scene/model.h"
#include "sim/world.h"

namespace {

using namespace guidesim;

Model Chain(int n) {
  Model m;
  m.file = "bench.yaml";
  m.name = "chain";
  m.duration = 1e9;
  m.materials.push_back(Material{});
  Body anchor;
  anchor.name = "anchor";
  anchor.is_static = true;
  anchor.shape.kind = ShapeKind::kSphere;
  anchor.shape.radius = 0.02;
  anchor.material = 0;
  m.bodies.push_back(anchor);
  const double r = 0.03, len = 0.2, link = len + 2 * r;
  for (int i = 0; i < n; ++i) {
    Body b;
    b.name = "link" + std::to_string(i);
    b.shape.kind = ShapeKind::kCapsule;
    b.shape.radius = r;
    b.shape.length = len;
    b.position = Vec3((i + 0.5) * link, 0, 0);
    b.rotation = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
    b.material = 0;
    m.bodies.push_back(b);
    Joint j;
    j.type = JointType::kHinge;
    j.bodies = {i, i + 1};
    j.anchor = Vec3(i * link, 0, 0);
    j.axis = Vec3::UnitZ();
    m.joints.push_back(j);
  }
  return m;
}

void BM_Chain100Step(benchmark::State& state) {
  const Model m = Chain(100);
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
