// A sensor that leaves supports alone (World::Sense, control/actuator.h SenseExternalForce;
// docs/guidance.md, "On a support"): a guided body travelling on the floor keeps its weight on
// the floor, a path below the floor presses no harder than the alpha law asks for the gap,
// and a body in the air, hit or landing, is guided as before.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "control/actuator.h"
#include "scene_text.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::LoadModel;

constexpr double kMass = 5, kMu = 0.3, kAlpha = 0.1;

// /work/shared/repro/sensor_windup_floor.yaml: a 5 kg box (0.8 x 0.3 x 0.5 m, friction 0.3 on
// a floor of 0.3) guided 40 s along a straight path at height `path_y` (0.15: its resting
// height), cruise 1 m/s. `extra` adds bodies.
std::string Cart(double path_y, const std::string& extra = "") {
  const std::string y = std::to_string(path_y);
  return R"(guidesim: 1
duration: 40
bodies:
  - {name: floor, type: static, shape: {plane: {}}, friction: 0.3}
  - name: cart
    shape: {box: {size: [0.8, 0.3, 0.5]}}
    mass: 5
    friction: 0.3
    position: [0, )" + y + R"(, 0]
    actuators:
      translation:
        max_force: 80
        alpha: 0.1
        basic_distance: 0.2
        keys: [[0, )" + y + ", 0], [20, " + y + ", 0], [40, " + y + ", 0]]\n" + extra;
}

// The floor's force on body 1 (the cart) in the last substep: normal (up) and friction.
struct FloorForce {
  double normal = 0, friction = 0;
};
FloorForce OnCart(const World& w) {
  std::vector<World::ContactReport> reports;
  w.ContactReports(&reports);
  FloorForce f;
  for (const World::ContactReport& r : reports) {
    if (r.body_a != 0 || r.body_b != 1) continue;
    const Vec3 on_cart = -r.force;  // the report's force is on body_a, the floor
    f.normal = on_cart.y();
    f.friction = std::hypot(on_cart.x(), on_cart.z());
  }
  return f;
}

struct Travel {
  double worst_normal = 0;    // largest |N - N_expected| / (m g) after the first second
  double worst_friction = 0;  // largest |friction - mu N_expected| / (mu m g)
  double worst_lift = 0;      // largest |actuator's vertical force - expected| / (m g)
  bool saturated = false;     // after the first second
  double normal_end = 0, friction_end = 0, lift_end = 0;
};

// Runs the cart (and whatever `extra` adds) for its 40 s; the expected floor force is
// m g + `press` (unit: N), `press` computed each step from the state (the alpha law).
template <class Press>
Travel RunCart(const Model& m, Press press, double skip_from = 1e9, double skip_to = -1) {
  World w(m);
  const double mg = kMass * 9.81;
  Travel t;
  test::Advance(w, m.duration, [&](const World& world) {
    const double time = world.state().time;
    if (time < 1.0 || (time >= skip_from && time < skip_to)) return;
    const GuidanceState& g = world.state().guidance[1];
    const FloorForce f = OnCart(world);
    const double n = mg + press(world);
    t.worst_normal = std::max(t.worst_normal, std::abs(f.normal - n) / mg);
    t.worst_friction = std::max(t.worst_friction, std::abs(f.friction - kMu * n) / (kMu * mg));
    t.worst_lift = std::max(t.worst_lift, std::abs(g.force.y() + press(world)) / mg);
    t.saturated = t.saturated || g.force_saturated;
    t.normal_end = f.normal;
    t.friction_end = f.friction;
    t.lift_end = g.force.y();
  });
  return t;
}

// The box at its resting height keeps its weight on the floor for the whole travel (before:
// its actuator carried 41 of its 49 N at the end, friction fell from 14.7 to 2.4 N).
TEST(Support, TravelOnTheFloorKeepsTheWeightOnIt) {
  const Travel t = RunCart(LoadModel(Cart(0.15)), [](const World&) { return 0.0; });
  std::printf("travel at the resting height: at 40 s floor %.2f N, friction %.2f N, actuator "
              "up %.3f N; worst after 1 s: floor %.2f%%, friction %.2f%% off\n",
              t.normal_end, t.friction_end, t.lift_end, 100 * t.worst_normal,
              100 * t.worst_friction);
  EXPECT_LT(t.worst_normal, 0.03);
  EXPECT_LT(t.worst_friction, 0.03);
  EXPECT_LT(t.worst_lift, 0.03);
  EXPECT_FALSE(t.saturated);
}

// The path 1 mm below the resting height: the floor carries m g plus the alpha law's pull
// towards the gap d between the path and the box at rest on the floor (v_y = 0, eq 3 matched):
//     N = m g + m alpha d / (c dt^2),   c = (n + 1) / 2n = 0.55,
// 2.27 N per mm here (before: the actuator wound down until saturated, 120 N).
TEST(Support, PathBelowTheFloorPressesAsTheLawAsks) {
  const Model m = LoadModel(Cart(0.149));
  const double c = IntegratorFactor(m.substeps), dt = m.timestep;
  double gap_min = 1, gap_max = 0;
  auto press = [&](const World& w) {
    const GuidanceState& g = w.state().guidance[1];
    const BodyState& b = w.state().bodies[1];
    const double gap = b.x.y() - g.target.y();  // the box above its path (m)
    gap_min = std::min(gap_min, gap);
    gap_max = std::max(gap_max, gap);
    return kMass * (kAlpha * gap + b.v.y() * dt) / (c * dt * dt);
  };
  const Travel t = RunCart(m, press);
  std::printf("path 1 mm low: gap %.3f-%.3f mm, at 40 s floor %.2f N (m g + %.2f N), actuator "
              "%.3f N; worst off the closed form: floor %.3f%%, friction %.3f%%\n",
              1e3 * gap_min, 1e3 * gap_max, t.normal_end, t.normal_end - kMass * 9.81,
              t.lift_end, 100 * t.worst_normal, 100 * t.worst_friction);
  EXPECT_GT(gap_min, 0.8e-3);  // the box rests about 1 mm above its path
  EXPECT_LT(gap_max, 1.0e-3);
  EXPECT_LT(t.worst_normal, 0.005);  // within 0.25 N of the closed form
  EXPECT_LT(t.worst_friction, 0.005);
  EXPECT_LT(t.worst_lift, 0.005);
  EXPECT_FALSE(t.saturated);
}

// A body guided along a path in the air touches nothing: its sensor still learns gravity
// exactly and cancels it.
TEST(Support, HoveringBodyStillCompensatesGravity) {
  const Model m = LoadModel(Cart(1.0));
  World w(m);
  test::Advance(w, 10.0);
  const GuidanceState& g = w.state().guidance[1];
  EXPECT_NEAR(g.external_force.y(), -kMass * 9.81, 1e-6);
  EXPECT_NEAR(g.force.y(), kMass * 9.81, 1e-6);
  EXPECT_LT(std::abs(w.state().bodies[1].x.y() - 1.0), 1e-6);
  EXPECT_EQ(OnCart(w).normal, 0);
}

// Hit from the side at t = 10 s by a 4 kg ball: the box is deflected and comes back to its
// path, and the floor carries its weight again.
TEST(Support, HitBodyDeflectsAndRecovers) {
  const std::string ball = R"(  - name: ball
    shape: {sphere: {radius: 0.2}}
    mass: 4
    position: [9.9, 0.2, 3]
    velocity: [0, 0, -6]
    spawn_time: 9.5
)";
  const Model m = LoadModel(Cart(0.15, ball));
  World w(m);
  double peak = 0, late = 0;
  test::Advance(w, m.duration, [&](const World& world) {
    const GuidanceState& g = world.state().guidance[1];
    if (world.state().time > 9.5) peak = std::max(peak, g.path_dist);
    if (world.state().time > 30.0) late = std::max(late, g.path_dist);
  });
  const FloorForce f = OnCart(w);
  std::printf("hit: peak path_dist %.3f m, after 30 s %.2g m, floor at the end %.2f N\n", peak,
              late, f.normal);
  EXPECT_GT(peak, 0.1);   // deflected
  EXPECT_LT(late, 0.01);  // and back on its path
  EXPECT_NEAR(f.normal, kMass * 9.81, 0.03 * kMass * 9.81);
}

// Guided down from the air onto the floor, a body that has learned its weight leaves it to
// the floor as it lands (the sensor's estimate keeps only what the floor cannot balance).
TEST(Support, LandingBodyGivesItsWeightToTheFloor) {
  const Model m = LoadModel(R"(guidesim: 1
duration: 14
bodies:
  - {name: floor, type: static, shape: {plane: {}}, friction: 0.3}
  - name: cart
    shape: {box: {size: [0.8, 0.3, 0.5]}}
    mass: 5
    friction: 0.3
    position: [0, 1.5, 0]
    actuators:
      translation:
        max_force: 80
        alpha: 0.1
        basic_distance: 0.2
        keys: [[0, 1.5, 0], [2, 1.5, 0], [5, 0.15, 0], [7, 0.15, 0], [9, 0.15, 0], [14, 0.15, 0]]
)");
  World w(m);
  test::Advance(w, 2.0);
  EXPECT_NEAR(w.state().guidance[1].external_force.y(), -kMass * 9.81, 0.05);  // in the air
  test::Advance(w, 10.0);  // on the floor, on the flat of the path (the Catmull-Rom path dips
                           // below its keys just after the descent: there the law presses)
  ASSERT_GT(w.state().guidance[1].target.x(), 9.5);
  const FloorForce f = OnCart(w);
  const GuidanceState& g = w.state().guidance[1];
  std::printf("landed: floor %.2f N, friction %.2f N, actuator up %.3f N\n", f.normal,
              f.friction, g.force.y());
  EXPECT_NEAR(f.normal, kMass * 9.81, 0.03 * kMass * 9.81);
  EXPECT_NEAR(f.friction, kMu * kMass * 9.81, 0.03 * kMu * kMass * 9.81);
  EXPECT_LT(std::abs(g.external_force.y()), 1e-9);
}

}  // namespace
}  // namespace guidesim
