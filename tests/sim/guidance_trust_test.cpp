// Guidance in the cases a first user met: a body whose frame origin is off its centre of mass,
// knocked into a spin, and a body resting on a support at the end of its path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/loader.h"
#include "scene_text.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::LoadModel;

// A 2 kg "hammer" (a ball on a bar) guided along a straight 12 m path, hit at t = 1.4 s by a
// 14 kg ball thrown across its path, which sets it spinning at about 14 rad/s. `sphere_x`
// places the ball of the hammer on the body's X axis (the bar 0.5 m behind it) and `aim_x`
// where the thrown ball crosses the path.
std::string Hammer(double sphere_x, double aim_x) {
  return R"(guidesim: 1
duration: 10
bodies:
  - name: hammer
    shape:
      compound:
        - {shape: {sphere: {radius: 0.2}}, position: [)" + std::to_string(sphere_x) + R"(, 0, 0]}
        - {shape: {box: {size: [0.5, 0.1, 0.1]}}, position: [)" + std::to_string(sphere_x - 0.5) +
         R"(, 0, 0]}
    mass: 2
    position: [-6, 2, 0]
    actuators:
      translation: {max_force: 60, basic_distance: 0.5, keys: [[-6, 2, 0], [0, 2, 0], [6, 2, 0]]}
  - name: ball
    shape: {sphere: {radius: 0.15}}
    density: 1000
    position: [)" + std::to_string(aim_x) + R"(, 2.1, 4]
    velocity: [0, 1.962, -10]
    spawn_time: 1.0
)";
}

struct HitFigures {
  double com_offset = 0;     // |centre of mass - frame origin| (m)
  double spin = 0;           // |w| at the end (rad/s)
  double peak = 0;           // largest path_dist after the hit (m)
  double saturated = 0;      // fraction of timesteps with the force clamped
  double late = 0;           // largest path_dist after t = 6 s (m)
  double end_gap = 0;        // guided point to the last key at the end (m)
};

HitFigures RunHammer(double sphere_x, double aim_x) {
  const Model m = LoadModel(Hammer(sphere_x, aim_x));
  World w(m);
  HitFigures f;
  f.com_offset = w.info(0).com_local.norm();
  int steps = 0, saturated = 0;
  test::Advance(w, 10.0, [&](const World& world) {
    const GuidanceState& g = world.state().guidance[0];
    ++steps;
    saturated += g.force_saturated ? 1 : 0;
    if (world.state().time > 1.3) f.peak = std::max(f.peak, g.path_dist);
    if (world.state().time > 6.0) f.late = std::max(f.late, g.path_dist);
  });
  f.saturated = static_cast<double>(saturated) / steps;
  f.spin = w.state().bodies[0].w.norm();
  f.end_gap = (w.state().guidance[0].target - Vec3(6, 2, 0)).norm() +
              w.state().guidance[0].path_dist;
  return f;
}

// Both hammers are hit hard enough to spin; the one whose frame origin is 0.235 m off its
// centre of mass comes back to its path and arrives like the centred one (before: its force
// was clamped 88% of the time and it stayed 0.42 m off the path, since it guided the swinging
// origin with a force at the centre).
TEST(guidance_trust, OffCentreBodyComesBackLikeACentredOne) {
  const HitFigures centred = RunHammer(0.065, 0.63);
  const HitFigures off = RunHammer(0.3, 0.86);
  for (const auto& [name, f] : {std::pair{"centred", centred}, std::pair{"off-centre", off}}) {
    std::printf("%s: com offset %.3f m, spin %.1f rad/s, peak path_dist %.2f m, force clamped "
                "%.0f%%, path_dist after 6 s %.2g m\n",
                name, f.com_offset, f.spin, f.peak, 100 * f.saturated, f.late);
    EXPECT_GT(f.spin, 5.0) << name;      // the hit set it spinning
    EXPECT_GT(f.peak, 1.0) << name;      // and knocked it well off its path
    EXPECT_LT(f.saturated, 0.3) << name;
    EXPECT_LT(f.late, 0.05 * 0.5) << name;  // back on the path
    EXPECT_LT(f.end_gap, 0.01) << name;     // at the last key
  }
  EXPECT_LT(centred.com_offset, 1e-3);
  EXPECT_GT(off.com_offset, 0.2);
  EXPECT_NEAR(off.saturated, centred.saturated, 0.1);
}

// The guided point of a body with an off-centre origin is its frame origin whenever it has its
// reference orientation: unhit, the off-centre hammer's origin moves exactly as the centred
// hammer's does (same mass, same path, no torque).
TEST(guidance_trust, UnhitOffCentreBodyKeepsItsOriginOnThePath) {
  Model off = LoadModel(Hammer(0.3, 0.86)), centred = LoadModel(Hammer(0.065, 0.63));
  off.bodies.pop_back();  // no ball
  centred.bodies.pop_back();
  World a(off), b(centred);
  double worst = 0;
  for (int step = 0; step < 500; ++step) {
    a.Step();
    b.Step();
    worst = std::max(worst, (a.OriginPosition(0) - b.OriginPosition(0)).norm());
  }
  EXPECT_GT(a.info(0).com_local.norm(), 0.2);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT((a.OriginPosition(0) - Vec3(6, 2, 0)).norm(), 1e-3);
}

// A 3 kg crate guided down onto the floor at its last key, watched for a minute at rest. The
// sensor holds its estimate while the crate rests there (World::Sense): the actuator force
// stays what it was on arrival, instead of climbing as the sensor "learned" the floor's support
// (before: the upward force went from 8 N to 28.5 N of the 29.4 N weight in 60 s).
TEST(guidance_trust, BodyRestingAtItsLastKeyKeepsItsForce) {
  const Model m = LoadModel(R"(guidesim: 1
duration: 62
bodies:
  - name: floor
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: 0}}
  - name: crate
    shape: {box: {size: [0.3, 0.3, 0.3]}}
    mass: 3
    position: [-2, 1.5, 0]
    actuators:
      translation:
        max_force: 80
        basic_distance: 0.4
        keys: [[-2, 1.5, 0], [0, 1.0, 0], [2, 0.15, 0]]
)");
  World w(m);
  test::Advance(w, 5.0);
  const GuidanceState arrived = w.state().guidance[1];
  const Vec3 at = w.OriginPosition(1);
  ASSERT_TRUE(arrived.translation_settled);
  double drift = 0, moved = 0;
  test::Advance(w, 55.0, [&](const World& world) {
    drift = std::max(drift, (world.state().guidance[1].force - arrived.force).norm());
    moved = std::max(moved, (world.OriginPosition(1) - at).norm());
  });
  const GuidanceState& g = w.state().guidance[1];
  std::printf("resting at the last key: force (%.2f, %.2f, %.2f) N on arrival, drift %.3g N, "
              "moved %.3g mm in 55 s, %.1f mm from the key\n",
              arrived.force.x(), arrived.force.y(), arrived.force.z(), drift, 1e3 * moved,
              1e3 * (at - Vec3(2, 0.15, 0)).norm());
  EXPECT_LT(drift, 0.1);
  EXPECT_LT(moved, 1e-4);
  EXPECT_LT(g.force.y(), 0.5 * 3 * 9.81);  // the floor carries most of the weight
  EXPECT_LT((at - Vec3(2, 0.15, 0)).norm(), 0.1 * 0.4);
}

// Hovering at its last key, a body touches nothing: its sensor goes on learning, so a steady
// push that starts after it has arrived is still learned and cancelled.
TEST(guidance_trust, HoveringAtItsLastKeyStillLearns) {
  const Model m = LoadModel(R"(guidesim: 1
duration: 10
bodies:
  - name: drone
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [0, 2, 0]
    actuators:
      translation: {max_force: 100, basic_distance: 0.5, keys: [[0, 2, 0], [1, 2, 0]]}
)");
  World w(m);
  test::Advance(w, 4.0);
  EXPECT_FALSE(w.state().guidance[0].translation_settled);
  EXPECT_NEAR(w.state().guidance[0].external_force.y(), -9.81, 1e-6);
  EXPECT_LT(w.state().guidance[0].path_dist, 1e-6);
}

}  // namespace
}  // namespace guidesim
