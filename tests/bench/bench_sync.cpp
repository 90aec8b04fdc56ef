// The per-timestep cost of sync groups and scripts (issue 14, "Measure and report"; goal: under
// 1 us per group member and per script). The honest figure is the difference of World::Step's
// time with and without the feature on the same scene, so each benchmark steps two Worlds in
// turn, one with the feature and its baseline without, and times every Step on its own
// (manual time: the benchmark's time is the featured World's Step). Interleaving them, in
// alternating order, keeps a busy machine's slow drifts out of the difference. Counters (ns):
//   step_ns        World::Step with the feature, mean per timestep
//   base_ns        World::Step of the same scene without it, mean per timestep
//   extra_ns       the median over timesteps of (featured Step - baseline Step)
//   per_member_ns  extra_ns / members (sync groups); per_script_ns: extra_ns / scripts
//   guide_ns       the guide phase (World::RunScripts + Guide, which calls ApplySyncGroups) of
//                  the featured World, median over kProfiled more timesteps (StepProfile)
//   guide_extra_ns its median paired difference with the baseline's guide phase
//   guide_share    guide_extra_ns / step_ns: the share of Step that the feature's phase costs
// Run (Release; about 4 min on 2 cores): build-bench/tests/bench/bench_sync
//      --benchmark_min_time=1 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/profile.h"
#include "scene/model.h"
#include "sim/builders.h"
#include "sim/world.h"

namespace {

using namespace guidesim;
using Clock = std::chrono::steady_clock;

constexpr double kSpacing = 40;  // m between the balls' paths: never a contact
constexpr int kWarmup = 100;     // timesteps before timing (2 s): the groups bind by then
constexpr int kProfiled = 200;   // timesteps with a StepProfile after timing

// A guided 1 kg ball of radius 0.2 m on its own straight path of `length` m along x from
// `start`, there and back: a loop of two keys (a Cardinal loop of two keys has zero tangents
// at both, so it is the straight segment each way). A loop never ends, so the members stay
// in their group however long the benchmark runs (a member at the end of an open path would
// drop out of it and cost less).
Body GuidedBall(const std::string& name, const Vec3& start, double length, double max_force) {
  Body b = test::SphereBody(name, 0.2, start);
  b.mass = 1.0;
  TranslationActuator t;
  t.max_force = max_force;
  t.alpha = 0.2;
  t.basic_distance = 0.5;
  t.loop = true;
  t.keys = {start, start + Vec3(length, 0, 0)};
  b.translation = t;
  return b;
}

Vec3 GridPoint(int i) { return Vec3(kSpacing * (i % 32), 1, kSpacing * (i / 32)); }

// --- Sync groups --------------------------------------------------------------------------

// N balls in zero gravity, far apart, paths of 8 to 11 m (so their targets' parameters
// advance at different paces, key units per second), ball 1 much weaker (max_force 3 N
// against 100 N): in a group, the slow ones hold the others back every timestep.
Model SyncScene(int n) {
  Model m = test::EmptyModel(1e9);
  m.gravity = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    m.bodies.push_back(GuidedBall("ball" + std::to_string(i), GridPoint(i), 8.0 + i % 4,
                                  i == 1 ? 3.0 : 100.0));
  }
  return m;
}

SyncGroup Group(const std::string& name, std::vector<int> bodies, double tolerance) {
  SyncGroup g;
  g.name = name;
  g.tolerance = tolerance;
  for (int b : bodies) {
    SyncMember member;
    member.actuator.body = b;
    g.members.push_back(member);
  }
  return g;
}

enum SyncVariant : int64_t {
  kOneGroup = 0,       // B: one group of all N, tolerance 0.05 key units (binds)
  kOneGroupLoose = 1,  // B': the same group with a tolerance of 1e6 (never binds)
  kPairs = 2,          // C: N/2 groups of two (balls 2k, 2k+1), tolerance 0.05
};

const char* SyncLabel(int64_t v) {
  switch (v) {
    case kOneGroup: return "one_group";
    case kOneGroupLoose: return "one_group_loose";
    default: return "pairs";
  }
}

Model WithGroups(Model m, int64_t variant) {
  const int n = static_cast<int>(m.bodies.size());
  if (variant == kPairs) {
    for (int k = 0; k + 1 < n; k += 2) {
      m.sync_groups.push_back(Group("pair" + std::to_string(k), {k, k + 1}, 0.05));
    }
  } else {
    std::vector<int> all(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) all[static_cast<size_t>(i)] = i;
    m.sync_groups.push_back(Group("all", all, variant == kOneGroup ? 0.05 : 1e6));
  }
  return m;
}

double TimedStep(World& w) {
  const Clock::time_point t0 = Clock::now();
  w.Step();
  const Clock::time_point t1 = Clock::now();
  benchmark::DoNotOptimize(w.state().bodies.back().x);
  return std::chrono::duration<double>(t1 - t0).count();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Both Worlds stepped in turn (alternating which goes first); the counters of the header.
// `units`: members or scripts, named by `per`. The differences are medians of the timesteps'
// differences: a timestep preempted by other work on the machine spoils one pair, not the
// mean (step_ns and base_ns are means).
template <typename Check>
void Paired(benchmark::State& state, World& feature, World& base, double units, const char* per,
            Check check) {
  for (int k = 0; k < kWarmup; ++k) {
    feature.Step();
    base.Step();
  }
  double t_feature = 0, t_base = 0;
  std::vector<double> diffs;
  diffs.reserve(1 << 16);
  bool odd = false;
  for (auto _ : state) {
    double f, b;
    if (odd) {
      b = TimedStep(base);
      f = TimedStep(feature);
    } else {
      f = TimedStep(feature);
      b = TimedStep(base);
    }
    odd = !odd;
    t_feature += f;
    t_base += b;
    diffs.push_back(f - b);
    check();
    state.SetIterationTime(f);
  }
  if (feature.failed() || base.failed()) {
    state.SkipWithError((feature.failure() + base.failure()).c_str());
    return;
  }
  const double steps = static_cast<double>(state.iterations());
  const double step_ns = 1e9 * t_feature / steps, base_ns = 1e9 * t_base / steps;
  const double extra_ns = 1e9 * Median(std::move(diffs));
  // The guide phase (RunScripts + Guide) of kProfiled more timesteps, paired the same way.
  StepProfile pf, pb;
  feature.SetProfile(&pf);
  base.SetProfile(&pb);
  constexpr int kGuide = static_cast<int>(Phase::kGuide);
  std::vector<double> guide_f, guide_diffs;
  for (int k = 0; k < kProfiled; ++k) {
    const std::int64_t f0 = pf.ns[kGuide], b0 = pb.ns[kGuide];
    feature.Step();
    base.Step();
    const double gf = static_cast<double>(pf.ns[kGuide] - f0);
    const double gb = static_cast<double>(pb.ns[kGuide] - b0);
    guide_f.push_back(gf);
    guide_diffs.push_back(gf - gb);
  }
  feature.SetProfile(nullptr);
  base.SetProfile(nullptr);
  const double guide_extra = Median(guide_diffs);
  state.counters["step_ns"] = step_ns;
  state.counters["base_ns"] = base_ns;
  state.counters["extra_ns"] = extra_ns;
  state.counters[per] = extra_ns / units;
  state.counters["guide_ns"] = Median(guide_f);
  state.counters["guide_extra_ns"] = guide_extra;
  state.counters["guide_share"] = guide_extra / step_ns;
}

// The largest spread of the members' target parameters over the groups of `groups`, in `s`.
double MaxSpread(const Model& groups, const State& s) {
  double spread = 0;
  for (const SyncGroup& g : groups.sync_groups) {
    double lo = 1e300, hi = -1e300;
    for (const SyncMember& m : g.members) {
      const double u = s.guidance[static_cast<size_t>(m.actuator.body)].target_u;
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
    spread = std::max(spread, hi - lo);
  }
  return spread;
}

// Args: {N, variant}. Also: spread, the groups' largest spread of target parameters at the
// end (<= tolerance when binding), and free_spread, the same balls' spread without groups.
void BM_SyncGroups(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int64_t variant = state.range(1);
  const Model free = SyncScene(n);
  const Model grouped = WithGroups(free, variant);
  World feature(grouped), base(free);
  Paired(state, feature, base, n, "per_member_ns", [] {});
  state.SetLabel(SyncLabel(variant));
  state.counters["spread"] = MaxSpread(grouped, feature.state());
  state.counters["free_spread"] = MaxSpread(grouped, base.state());
}
BENCHMARK(BM_SyncGroups)
    ->ArgNames({"N", "variant"})
    ->ArgsProduct({{8, 64, 512}, {kOneGroup, kOneGroupLoose, kPairs}})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// --- Scripts ------------------------------------------------------------------------------

// A few balls, zero gravity, far apart: three guided on their loops, one "parked" (its
// actuator disabled, an open path: its target stays at key 0 for good), and "switch", the
// actuator the firing scripts turn on and off, on a body that never appears (spawn_time:
// script, never spawned). So the actions cost what they cost, and no more: a guided body
// disabled every other timestep would make the featured World's guidance cheaper than the
// baseline's (about 0.4 us per step less, measured), which is not the scripts' cost.
Model ScriptScene() {
  Model m = test::EmptyModel(1e9);
  m.gravity = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    m.bodies.push_back(GuidedBall("ball" + std::to_string(i), GridPoint(i), 8.0 + i, 100.0));
  }
  Body parked = GuidedBall("parked", GridPoint(3), 10.0, 100.0);
  parked.translation->loop = false;
  parked.translation->enabled = false;
  m.bodies.push_back(parked);
  Body sw = GuidedBall("switch", GridPoint(4), 10.0, 100.0);
  sw.spawn_by_script = true;
  m.bodies.push_back(sw);
  return m;
}
constexpr int kParked = 3, kSwitch = 4;

ScriptTransition To(int to, ScriptEvent e) {
  ScriptTransition t;
  t.when = e;
  t.to = to;
  return t;
}

ScriptEvent Event(ScriptEvent::Kind kind) {
  ScriptEvent e;
  e.kind = kind;
  return e;
}

// Three states, each with five transitions of every kind to the next, none of which holds:
// time 1e9 s; after 1e9 s; key_reached key 1 of the parked ball; a contact between two balls
// 40 m apart; path_dist of a guided ball above 1000 m. Every timestep tries all five of the
// current state, and the path_dist memory looks at the three states' path_dist events.
Script IdleScript(int s) {
  Script script;
  script.name = "idle" + std::to_string(s);
  for (int st = 0; st < 3; ++st) {
    ScriptStateDef def;
    def.name = "s" + std::to_string(st);
    const int next = (st + 1) % 3;
    ScriptEvent time = Event(ScriptEvent::Kind::kTime);
    time.seconds = 1e9;
    ScriptEvent after = Event(ScriptEvent::Kind::kAfter);
    after.seconds = 1e9;
    ScriptEvent key = Event(ScriptEvent::Kind::kKeyReached);
    key.actuator.body = kParked;
    key.key = 1;
    ScriptEvent contact = Event(ScriptEvent::Kind::kContact);
    contact.bodies = {s % 3, kParked};
    ScriptEvent dist = Event(ScriptEvent::Kind::kPathDist);
    dist.actuator.body = s % 3;
    dist.above = 1000;
    dist.seconds = 0.5;
    def.transitions = {To(next, time), To(next, after), To(next, key), To(next, contact),
                       To(next, dist)};
    script.states.push_back(def);
  }
  return script;
}

// Two states, on and off, each entering with enable / disable of the switch ball's actuator
// and leaving after 0.02 s: one transition (and one action) every timestep.
Script FiringScript(int s) {
  Script script;
  script.name = "firing" + std::to_string(s);
  for (int st = 0; st < 2; ++st) {
    ScriptStateDef def;
    def.name = st == 0 ? "on" : "off";
    ScriptAction a;
    a.kind = st == 0 ? ScriptAction::Kind::kEnable : ScriptAction::Kind::kDisable;
    a.actuator.body = kSwitch;
    def.enter = {a};
    ScriptEvent after = Event(ScriptEvent::Kind::kAfter);
    after.seconds = 0.02;
    def.transitions = {To(1 - st, after)};
    script.states.push_back(def);
  }
  return script;
}

enum ScriptVariant : int64_t { kIdle = 0, kFiring = 1 };

// Args: {M, variant}. Also: fired, transitions per timestep (0 idle, M firing).
void BM_Scripts(benchmark::State& state) {
  const int scripts = static_cast<int>(state.range(0));
  const int64_t variant = state.range(1);
  const Model plain = ScriptScene();
  Model scripted = plain;
  for (int s = 0; s < scripts; ++s) {
    scripted.scripts.push_back(variant == kIdle ? IdleScript(s) : FiringScript(s));
  }
  World feature(scripted), base(plain);
  double fired = 0;
  Paired(state, feature, base, scripts, "per_script_ns",
         [&] { fired += static_cast<double>(feature.script_log().size()); });
  state.SetLabel(variant == kIdle ? "idle" : "firing");
  state.counters["fired"] = fired / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Scripts)
    ->ArgNames({"M", "variant"})
    ->ArgsProduct({{1, 16, 256}, {kIdle, kFiring}})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
