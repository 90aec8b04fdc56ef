// The World driven by the timed target (render --compare timed; the actuators'
// timed_arrival, lib/scene/model.h): the target at step n is the closed form of
// control/target.h at t = n dt, whatever the body does; unset, nothing changes.
#include <gtest/gtest.h>

#include <cmath>

#include "control/target.h"
#include "sim/builders.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::BoxBody;
using test::EmptyModel;
using test::SphereBody;

Model StraightShot(bool wall) {
  Model m = EmptyModel(4);
  m.gravity = Vec3::Zero();
  Body b = SphereBody("ball", 0.2, Vec3(0, 1, 0));
  b.mass = 1.0;
  TranslationActuator t;
  t.max_force = 50;
  t.alpha = 0.2;
  t.basic_distance = 0.5;
  t.keys = {Vec3(0, 1, 0), Vec3(8, 1, 0)};  // 8 m, straight: u = x / 8
  b.translation = t;
  RotationActuator r;
  r.max_torque = 5;
  r.alpha = 0.2;
  r.basic_angle = DegToRad(10);
  r.keys = {Quat::Identity(), Quat(Eigen::AngleAxisd(DegToRad(90), Vec3::UnitY()))};
  b.rotation_actuator = r;
  m.bodies.push_back(b);
  if (wall) {  // a static wall across the path at x = 3: the ball is held back
    Body w = BoxBody("wall", Vec3(0.2, 4, 4), Vec3(3, 1, 0));
    w.is_static = true;
    m.bodies.push_back(w);
  }
  return m;
}

TEST(TimedTargetWorld, TargetAtStepNIsTheClosedForm) {
  for (bool wall : {false, true}) {
    Model m = StraightShot(wall);
    const double T = 2.5;
    m.bodies[0].translation->timed_arrival = T;
    m.bodies[0].rotation_actuator->timed_arrival = 2.0;
    World w(m);
    const CardinalSpline& path = *w.path(0);
    for (int n = 0; n <= 200; ++n) {
      const double t = n * m.timestep;
      const GuidanceState& g = w.state().guidance[0];
      ASSERT_EQ(g.target_u, TimedTranslationParam(path, t, 0, T)) << "step " << n;
      // The straight path: at x = 8 min(1, t / T) from the first key.
      EXPECT_NEAR(g.target.x(), 8 * std::min(1.0, t / T), 1e-9) << "step " << n;
      EXPECT_NEAR(g.target_ru, std::min(1.0, t / 2.0), 1e-12) << "step " << n;
      w.Step();
    }
    if (wall) {
      // Held back by the wall (its near face at x = 2.9), the ball is far behind its target.
      EXPECT_LT(w.OriginPosition(0).x(), 2.8);
      EXPECT_EQ(w.state().guidance[0].target_u, 1.0);
    }
  }
}

// The guided target, for the same blocked ball, waits: it stays within the basic distance
// of where the ball is held, never reaching the end.
TEST(TimedTargetWorld, GuidedTargetWaitsWhereTheTimedOneGoesOn) {
  Model m = StraightShot(true);
  World w(m);
  for (int n = 0; n < 200; ++n) w.Step();
  const GuidanceState& g = w.state().guidance[0];
  EXPECT_LT(g.target.x(), 2.8 + 0.5 + 0.2);
  EXPECT_LT(g.target_u, 0.5);
}

}  // namespace
}  // namespace guidesim
