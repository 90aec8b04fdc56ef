// The physics fuzzer (issue 23, point 7): random valid scenes (shapes, sizes, masses, flesh in
// its allowed range, velocities, spin, joints, static boxes and meshes), each simulated and
// held to invariants that hold for every scene:
//   - no blow-up for in-range values (the guard never stops the world);
//   - no energy from nowhere: with no actuator, kinetic plus potential energy never exceeds
//     what the scene started with (flesh stores energy, friction and damping take it; none
//     gives it), within kEnergySlack;
//   - no deep penetration once settled: at the end, no rigid overlap of a settled body (under
//     kSettledSpeed) deeper than kPenetrationFraction of the smaller body's least half-size;
//   - the contacts CSV and the events agree: every `contact` event of a timestep has that pair
//     among the timestep's contact reports.
// The scenes are YAML text through the real reader, so a failing one is saved as a file that
// `guidesim simulate` runs as it is. Every saved failure is kept in tests/sim/physics_fuzz_cases
// and run first, whatever the budget, as a regression (tests/sim/physics_fuzz_open holds the
// ones not fixed yet, which CI does not run).
//   physics_fuzz [--seconds S] [--seed N] [--cases DIR] [--failures DIR] [--count N] [--no-events]
// Prints "physics fuzz: N scenes ran (K kept cases), F failed".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scene/loader.h"
#include "sim/world.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

// The allowances the invariants are held to.
constexpr double kEnergySlack = 0.02;          // of the scene's starting energy ...
constexpr double kEnergySlackJoules = 0.05;    // ... plus this (unit: J)
constexpr double kPenetrationFraction = 0.25;  // of the smaller body's least half-size
constexpr double kSettledSpeed = 0.2;          // a body this slow at the end has settled (m/s)

struct Gen {
  std::mt19937_64 rng;
  explicit Gen(std::uint64_t seed) : rng(seed) {}
  double U(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double LogU(double a, double b) { return std::exp(U(std::log(a), std::log(b))); }
  int I(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
  bool Coin(double p) { return U(0, 1) < p; }
};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string Vec(double x, double y, double z) {
  return "[" + Num(x) + ", " + Num(y) + ", " + Num(z) + "]";
}

// One random dynamic body in a cell of side `cell` centred at (cx, cz), `y` its height.
// Its least half-size goes into *half (for the penetration bound).
std::string RandomBody(Gen& g, int k, double cx, double y, double cz, double cell, double* half) {
  const double s = g.U(0.06, 0.45 * cell);  // the body's largest half-size
  std::string shape;
  const int kind = g.I(0, 4);
  bool can_flesh = true;
  switch (kind) {
    case 0:
      shape = "{sphere: {radius: " + Num(s) + "}}";
      *half = s;
      break;
    case 1: {
      const double a = s, b = g.U(0.3, 1) * s, c = g.U(0.3, 1) * s;
      shape = "{box: {size: " + Vec(2 * a, 2 * b, 2 * c) + "}}";
      *half = std::min({a, b, c});
      break;
    }
    case 2: {
      const double r = g.U(0.3, 0.6) * s;
      shape = "{capsule: {radius: " + Num(r) + ", length: " + Num(2 * (s - r)) + "}}";
      *half = r;
      break;
    }
    case 3: {
      const double r = g.U(0.4, 1) * s, h = g.U(0.4, 1) * s;
      shape = "{cylinder: {radius: " + Num(r) + ", length: " + Num(2 * h) + "}}";
      *half = std::min(r, h);
      break;
    }
    default:
      shape = "{mesh: {file: cube.obj, scale: " + Vec(s, s, s) + "}}";  // the unit cube, hull
      *half = 0.5 * s;
      can_flesh = false;
      break;
  }
  std::string b = "  - name: b" + std::to_string(k) + "\n    shape: " + shape + "\n";
  b += "    mass: " + Num(g.LogU(0.1, 20)) + "\n";
  b += "    position: " + Vec(cx, y, cz) + "\n";
  b += "    rotation: {axis: " + Vec(g.U(-1, 1), g.U(-1, 1), g.U(0.1, 1)) +
       ", angle: " + Num(g.U(0, 180)) + "}\n";
  b += "    velocity: " + Vec(g.U(-4, 4), g.U(-6, 3), g.U(-4, 4)) + "\n";
  b += "    angular_velocity: " + Vec(g.U(-360, 360), g.U(-360, 360), g.U(-360, 360)) + "\n";
  b += "    friction: " + Num(g.U(0, 1)) + "\n    restitution: " + Num(g.U(0, 0.9)) + "\n";
  if (can_flesh && g.Coin(0.35)) {
    const double t = g.U(0.1, 0.5) * *half;
    b += "    deformable: {thickness: " + Num(t) + ", stiffness: " + Num(g.LogU(2e4, 1e9)) +
         ", damping: " + Num(g.U(0, 1)) + "}\n";
    *half -= t;  // the core's: what a rigid overlap is measured against
  }
  return b;
}

struct Scene {
  std::string yaml;
  std::map<std::string, double> half;  // body -> its least (core) half-size
};

Scene RandomScene(std::uint64_t seed) {
  Gen g(seed);
  Scene sc;
  const int n = g.I(1, 6);
  const double cell = 0.9;
  std::string y = "# physics fuzz, seed " + std::to_string(seed) + "\nguidesim: 1\nname: fuzz\n";
  y += "duration: 3\nfps: 10\n";
  if (g.Coin(0.3)) y += "timestep: " + Num(g.Coin(0.5) ? 0.005 : 0.01) + "\n";
  y += "bodies:\n  - {name: floor, type: static, shape: {plane: {}}}\n";
  if (g.Coin(0.3)) {
    y += "  - {name: step, type: static, shape: {box: {size: " +
         Vec(g.U(0.3, 1.5), g.U(0.1, 0.5), g.U(0.3, 1.5)) + "}}, position: " +
         Vec(g.U(-1, 1), 0, g.U(-1, 1)) + "}\n";
  } else if (g.Coin(0.3)) {
    y += "  - {name: bumps, type: static, shape: {mesh: {file: floor_bumps.obj, collision: "
         "mesh}}, position: [0, 0.001, 0]}\n";
  }
  for (int k = 0; k < n; ++k) {
    const double cx = (k % 3 - 1) * cell, cz = (k / 3 - 0.5) * cell;
    double half = 0;
    y += RandomBody(g, k, cx, g.U(0.8, 2.5), cz, cell, &half);
    sc.half["b" + std::to_string(k)] = half;
  }
  if (n >= 2 && g.Coin(0.3)) {
    const char* type = g.Coin(0.5) ? "ball" : "hinge";
    y += std::string("joints:\n  - {type: ") + type + ", bodies: [b0, b1], anchor: " +
         Vec(-0.5 * cell, 2.8, -0.5 * cell) + (type[0] == 'h' ? ", axis: [0, 0, 1]" : "") + "}\n";
  }
  // A script whose `contact` event the contacts reports must agree with.
  y += "scripts:\n  - name: watch\n    states:\n      - name: a\n        transitions:\n"
       "          - {when: {contact: [b0, floor]}, to: b}\n"
       "      - name: b\n        transitions:\n          - {when: {after: 0.05}, to: a}\n";
  sc.yaml = y;
  return sc;
}

double Energy(const World& w) {
  double e = 0;
  const Vec3 g = w.model().gravity;
  for (size_t i = 0; i < w.state().bodies.size(); ++i) {
    const RigidInfo& info = w.info(i);
    if (info.is_static || !w.state().bodies[i].active) continue;
    e += w.KineticEnergy(i) - info.mass * g.dot(w.state().bodies[i].x);
  }
  return e;
}

bool g_check_events = true;  // --no-events: the other invariants alone (for a survey)

// The first invariant `yaml` breaks ("" when it holds them all).
std::string Check(const std::string& yaml, const std::map<std::string, double>* half_sizes) {
  const LoadResult r = LoadSceneFromString(yaml, "fuzz.yaml", std::string(GUIDESIM_SOURCE_DIR) + "/assets");
  if (!r.model) return "";  // an invalid scene is the reader's business (tests/fuzz)
  const Model& m = *r.model;
  World w(m);
  const double e0 = Energy(w);
  double e_ref = e0;  // the energy bound: the start's, plus what a spawn brings
  std::vector<World::ContactReport> reports;
  char why[512];
  const int steps = static_cast<int>(std::lround(m.duration / m.timestep));
  const bool driven = std::any_of(m.bodies.begin(), m.bodies.end(), [](const Body& b) {
    return b.translation.has_value() || b.rotation_actuator.has_value();
  });
  for (int s = 0; s < steps; ++s) {
    w.Step();
    if (w.failed()) return "blew up: " + w.failure();
    const double e = Energy(w);
    if (!driven && e > e_ref + kEnergySlack * std::abs(e_ref) + kEnergySlackJoules) {
      std::snprintf(why, sizeof why, "energy from nowhere at t = %.4g s: %.6g J, started with %.6g J",
                    w.state().time, e, e0);
      return why;
    }
    w.ContactReports(&reports);
    for (const ScriptLogEntry& entry : g_check_events ? w.script_log() : std::vector<ScriptLogEntry>{}) {
      const std::string line = w.DescribeTransition(entry);
      if (line.find("(contact ") == std::string::npos) continue;
      const bool reported = std::any_of(reports.begin(), reports.end(), [&](const auto& c) {
        const std::string a = m.bodies[static_cast<size_t>(c.body_a)].name;
        const std::string b = m.bodies[static_cast<size_t>(c.body_b)].name;
        return (a == "b0" && b == "floor") || (a == "floor" && b == "b0");
      });
      if (!reported) return "a contact event with no contact report: " + line;
    }
    if (half_sizes && s + 1 == steps) {
      for (const World::ContactReport& c : reports) {
        if (c.kind != World::ContactReport::Kind::kRigid && c.kind != World::ContactReport::Kind::kCore) continue;
        auto speed = [&](int body) { return w.state().bodies[static_cast<size_t>(body)].v.norm(); };
        if (!(speed(c.body_a) < kSettledSpeed && speed(c.body_b) < kSettledSpeed)) continue;
        double least = 1e9;
        for (int body : {c.body_a, c.body_b}) {
          auto it = half_sizes->find(m.bodies[static_cast<size_t>(body)].name);
          if (it != half_sizes->end()) least = std::min(least, it->second);
        }
        if (least < 1e9 && c.depth_a > kPenetrationFraction * least) {
          std::snprintf(why, sizeof why, "overlap %.4g m of %s and %s at t = %.4g s, over %.2g of %.4g m",
                        c.depth_a, m.bodies[static_cast<size_t>(c.body_a)].name.c_str(),
                        m.bodies[static_cast<size_t>(c.body_b)].name.c_str(), w.state().time,
                        kPenetrationFraction, least);
          return why;
        }
      }
    }
  }
  return "";
}

// The half-sizes a kept case carries in its comment lines ("# half b0 0.12").
std::map<std::string, double> HalfSizesOf(const std::string& yaml) {
  std::map<std::string, double> h;
  std::istringstream in(yaml);
  std::string line;
  while (std::getline(in, line)) {
    char name[64];
    double v = 0;
    if (std::sscanf(line.c_str(), "# half %63s %lf", name, &v) == 2) h[name] = v;
  }
  return h;
}

std::string WithHalfSizes(const Scene& s, const std::string& why) {
  std::string out = "# failed: " + why + "\n";
  for (const auto& [name, v] : s.half) out += "# half " + name + " " + Num(v) + "\n";
  return out + s.yaml;
}

}  // namespace
}  // namespace guidesim

int main(int argc, char** argv) {
  using namespace guidesim;
  double seconds = 30;
  std::uint64_t seed = 1;
  long count = -1;
  fs::path cases = fs::path(GUIDESIM_SOURCE_DIR) / "tests/sim/physics_fuzz_cases";
  fs::path failures = "physics_fuzz_failures";
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--no-events") {
      g_check_events = false;
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "physics_fuzz: %s needs a value\n", a.c_str());
      return 2;
    }
    if (a == "--seconds") seconds = std::atof(argv[i + 1]);
    else if (a == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (a == "--count") count = std::atol(argv[i + 1]);
    else if (a == "--cases") cases = argv[i + 1];
    else if (a == "--failures") failures = argv[i + 1];
    else {
      std::fprintf(stderr, "physics_fuzz: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  int failed = 0, kept = 0;
  // The kept cases first: each failure found once is a regression test for ever.
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(cases, ec)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    const std::map<std::string, double> half = HalfSizesOf(text.str());
    const std::string why = Check(text.str(), &half);
    ++kept;
    if (!why.empty()) {
      std::printf("physics fuzz: kept case %s fails: %s\n", f.filename().c_str(), why.c_str());
      ++failed;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  long ran = 0;
  for (std::uint64_t s = seed;; ++s) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (count >= 0 ? ran >= count : elapsed >= seconds) break;
    const Scene scene = RandomScene(s);
    const std::string why = Check(scene.yaml, &scene.half);
    ++ran;
    if (why.empty()) continue;
    ++failed;
    fs::create_directories(failures, ec);
    const fs::path out = failures / ("seed_" + std::to_string(s) + ".yaml");
    std::ofstream(out) << WithHalfSizes(scene, why);
    std::printf("physics fuzz: seed %llu fails: %s (saved as %s; keep it in %s)\n",
                static_cast<unsigned long long>(s), why.c_str(), out.c_str(), cases.c_str());
  }
  std::printf("physics fuzz: %ld scenes ran (%d kept cases), %d failed\n", ran, kept, failed);
  return failed == 0 ? 0 : 1;
}
