// Per-timestep guidance costs for one guided body on a 20-key path (a wavy closed curve, about
// 1.9 m between keys, basic distance 0.5 m): the translation target update and the nearest
// point of the path (telemetry's path_dist). The body moves along the path the way a guided
// body does: each call it closes 20% of the distance to its target (a small step), so the
// target moves a little every call and the march takes one or two steps.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "control/actuator.h"
#include "control/target.h"
#include "math/spline.h"

namespace {

using namespace guidesim;

CardinalSpline Path20() {
  std::vector<Vec3> keys;
  for (int i = 0; i < 20; ++i) {
    const double a = 2 * kPi * i / 20;
    keys.push_back(Vec3(6 * std::cos(a), 2 + 0.8 * std::sin(3 * a), 6 * std::sin(a)));
  }
  return CardinalSpline(keys, 0.0, true);
}

struct Chase {
  double u = 0;
  Vec3 body;
  void Move(const CardinalSpline& path) {
    body += 0.2 * (path.Eval(u) - body) + Vec3(0, 0.003 * std::sin(7 * u), 0);
  }
};

void BM_AdvanceTranslationTarget(benchmark::State& state) {
  const CardinalSpline path = Path20();
  Chase c;
  c.body = path.Eval(0);
  for (auto _ : state) {
    const TargetUpdate t = AdvanceTranslationTarget(path, c.u, c.body, 0.5);
    benchmark::DoNotOptimize(t);
    c.u = t.u;
    c.Move(path);
  }
  state.counters["turns"] = c.u / path.MaxParam();
}
BENCHMARK(BM_AdvanceTranslationTarget);

void BM_Nearest(benchmark::State& state) {
  const CardinalSpline path = Path20();
  Chase c;
  c.body = path.Eval(0);
  for (auto _ : state) {
    double d;
    benchmark::DoNotOptimize(path.Nearest(c.body, &d));
    benchmark::DoNotOptimize(d);
    c.u += 0.02;
    c.Move(path);
  }
}
BENCHMARK(BM_Nearest);

// Both, as one guided body's timestep does.
void BM_TargetAndNearest(benchmark::State& state) {
  const CardinalSpline path = Path20();
  Chase c;
  c.body = path.Eval(0);
  for (auto _ : state) {
    const TargetUpdate t = AdvanceTranslationTarget(path, c.u, c.body, 0.5);
    double d;
    benchmark::DoNotOptimize(path.Nearest(c.body, &d));
    benchmark::DoNotOptimize(d);
    c.u = t.u;
    c.Move(path);
  }
}
BENCHMARK(BM_TargetAndNearest);

// The whole guidance of one guided body per timestep, as World::Guide does it: sense (eq 8),
// target (section 3.1) with path_dist, actuate (eq 3), compensate, clamp, predict.
void BM_GuidancePerBodyStep(benchmark::State& state) {
  const CardinalSpline path = Path20();
  const double m = 1.0, dt = 0.02, max_force = 40;
  const int n = 10;
  Chase c;
  c.body = path.Eval(0);
  Vec3 v = Vec3::Zero(), ext = Vec3::Zero(), predicted = c.body;
  for (auto _ : state) {
    ext += 0.1 * (EstimateExternalForce(m, c.body, predicted, dt, n) - ext);
    const TargetUpdate t = AdvanceTranslationTarget(path, c.u, c.body, 0.5);
    c.u = t.u;
    const Vec3 target = path.Eval(c.u);
    double d;
    path.Nearest(c.body, &d);
    bool saturated;
    const Vec3 f = ClampNorm(TranslationLaw(m, c.body, v, target, 0.2, dt, n) - ext, max_force,
                             &saturated);
    predicted = PredictPosition(m, c.body, v, f, dt, n);
    benchmark::DoNotOptimize(d);
    const Vec3 before = c.body;
    c.Move(path);
    v = (c.body - before) / dt;
  }
}
BENCHMARK(BM_GuidancePerBodyStep);

}  // namespace

BENCHMARK_MAIN();
