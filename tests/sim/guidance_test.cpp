// The paper's guidance (sections 3 and 4) inside the world: the actuator laws close exactly
// alpha of the distance, the sensor cancels gravity, targets move forward and wait, power
// limits hold and shape the motion, and collisions deflect a guided body that comes back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/builders.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::EmptyModel;
using test::Ground;
using test::SphereBody;

Body Guided(const std::vector<Vec3>& keys, double max_force, double basic_distance,
            bool compensate = true) {
  Body b = SphereBody("bird", 0.2, keys.front());
  b.mass = 1.0;  // weight 9.81 N
  TranslationActuator t;
  t.max_force = max_force;
  t.basic_distance = basic_distance;
  t.alpha = 0.2;
  t.compensate = compensate;
  t.keys = keys;
  b.translation = t;
  return b;
}

using test::Advance;

// Eq 3 matched to the integrator: in free space, with an unlimited actuator, one timestep
// closes exactly alpha of the distance to the target — also from a moving state.
TEST(guidance, OneStepClosesAlphaOfTheDistance) {
  for (int substeps : {1, 4, 10}) {
    Model m = EmptyModel();
    m.gravity = Vec3::Zero();
    m.substeps = substeps;
    m.bodies.push_back(Guided({Vec3(0, 0, 0), Vec3(10, 2, -3), Vec3(20, 0, 0)}, 1e9, 1.0, false));
    World w(m);
    for (int step = 0; step < 3; ++step) {
      const GuidanceState g = w.state().guidance[0];
      const Vec3 x0 = w.OriginPosition(0);
      const double d0 = (g.target - x0).norm();
      ASSERT_GT(d0, 0.5);
      w.Step();
      const Vec3 x1 = w.OriginPosition(0);
      const Vec3 expect = x0 + 0.2 * (g.target - x0);
      EXPECT_LE((x1 - expect).norm(), 1e-9 * d0) << "substeps " << substeps << " step " << step;
      EXPECT_FALSE(g.force_saturated);
    }
  }
}

Body GuidedRotation(double max_torque, double basic_angle_deg) {
  Body b = SphereBody("ball", 0.3, Vec3::Zero());
  b.mass = 1.0;  // J = 0.036 kg m^2
  RotationActuator r;
  r.max_torque = max_torque;
  r.basic_angle = DegToRad(basic_angle_deg);
  r.alpha = 0.3;
  r.compensate = false;
  r.keys = {Quat::Identity(), Quat(Eigen::AngleAxisd(DegToRad(90), Vec3(0, 1, 0))),
            Quat(Eigen::AngleAxisd(DegToRad(120), Vec3(1, 1, 0).normalized()))};
  b.rotation_actuator = r;
  return b;
}

// Eqs 6-7 likewise for a sphere starting at rest: the first step turns it by exactly alpha
// of the rotation to its target.
TEST(guidance, OneStepTurnsAlphaOfTheAngle) {
  for (int substeps : {1, 4, 10}) {
    Model m = EmptyModel();
    m.gravity = Vec3::Zero();
    m.substeps = substeps;
    m.bodies.push_back(GuidedRotation(1e9, 20));
    World w(m);
    const GuidanceState g = w.state().guidance[0];
    const Quat q0 = w.state().bodies[0].q;
    const Vec3 theta = RotationVectorFromQuat(g.target_q * q0.conjugate());
    ASSERT_GT(theta.norm(), DegToRad(10));
    w.Step();
    const Quat expect = QuatFromRotationVector(0.3 * theta) * q0;
    EXPECT_LE(QuatAngleBetween(w.state().bodies[0].q, expect), 1e-9 * theta.norm())
        << "substeps " << substeps;
  }
}

// Section 3: the target never moves backward and sits at the basic distance from the body,
// unless it waits (the body is farther) or has reached the end.
TEST(guidance, TargetMovesForwardAtTheBasicDistance) {
  Model m = EmptyModel(8);
  m.gravity = Vec3::Zero();
  const double D = 0.5;
  m.bodies.push_back(Guided({Vec3(-4, 2, 0), Vec3(-1, 3, 1), Vec3(2, 2, -1), Vec3(4, 3, 0)}, 40, D));
  World w(m);
  double last_u = 0;
  int at_distance = 0;
  Advance(w, 8.0, [&](const World& world) {
    const GuidanceState& g = world.state().guidance[0];
    EXPECT_GE(g.target_u, last_u);
    const double d = (g.target - world.OriginPosition(0)).norm();
    const bool at_end = g.target_u >= 3.0 - 1e-12;
    if (!at_end && g.target_u > last_u) {
      EXPECT_NEAR(d, D, 1e-6 * D) << "t=" << world.state().time;
      ++at_distance;
    }
    last_u = g.target_u;
  });
  EXPECT_GT(at_distance, 50);
  EXPECT_NEAR(last_u, 3.0, 1e-12);  // reached the end of the path
  EXPECT_LT((w.OriginPosition(0) - Vec3(4, 3, 0)).norm(), 0.01);  // and settled on the last key
}

double SteadySag(bool compensate) {
  Model m = EmptyModel(6);
  m.bodies.push_back(Guided({Vec3(0, 2, 0), Vec3(0.2, 2, 0)}, 1000, 0.5, compensate));
  World w(m);
  Advance(w, 5.0);
  double worst = 0;
  Advance(w, 1.0, [&](const World& world) {
    worst = std::max(worst, world.state().guidance[0].path_dist);
  });
  return worst;
}

// Section 4.2: hovering under gravity, the sensor's compensation keeps the body on its path;
// without it the body sags by about c g dt^2 / alpha (10.8 mm here).
TEST(guidance, CompensationCancelsGravity) {
  const double with = SteadySag(true), without = SteadySag(false);
  std::printf("hover: path_dist %.3g m with compensation, %.3g m without\n", with, without);
  EXPECT_LE(with, 0.01 * 0.5);
  EXPECT_GT(without, 0.005);
  EXPECT_GT(without, 10 * with);
}

// A too-weak actuator cannot hold the body up; every row respects the power limits.
TEST(guidance, WeakActuatorSinksAndLimitsHold) {
  Model m = EmptyModel(3);
  Body b = Guided({Vec3(0, 2, 0), Vec3(3, 3, 0)}, 1.0, 0.5);
  b.rotation_actuator = GuidedRotation(0.05, 10).rotation_actuator;
  m.bodies.push_back(b);
  World w(m);
  const double weight = w.info(0).mass * 9.81;
  ASSERT_LT(1.0, weight);
  Advance(w, 3.0, [&](const World& world) {
    const GuidanceState& g = world.state().guidance[0];
    EXPECT_LE(g.force.norm(), 1.0 * (1 + 1e-12));
    EXPECT_LE(g.torque.norm(), 0.05 * (1 + 1e-12));
  });
  EXPECT_LT(w.OriginPosition(0).y(), 2 - 0.5 * 9.81 * 2.0);  // fell (close to free fall)
  EXPECT_TRUE(w.state().guidance[0].force_saturated);
}

// On a curvy path with no disturbance the body stays within the basic distance of it.
TEST(guidance, CurvyPathStaysWithinTheBasicDistance) {
  Model m = EmptyModel(12);
  const double D = 0.4;
  std::vector<Vec3> keys;
  for (int k = 0; k <= 8; ++k) {
    const double a = k * kPi / 4;
    keys.push_back(Vec3(3 * std::sin(a), 2 + 0.5 * std::sin(2 * a), 1.5 * std::sin(2 * a)));
  }
  m.bodies.push_back(Guided(keys, 60, D));
  World w(m);
  double worst = 0;
  Advance(w, 12.0, [&](const World& world) {
    worst = std::max(worst, world.state().guidance[0].path_dist);
  });
  std::printf("curvy path: worst path_dist %.3f m (basic distance %.2f m)\n", worst, D);
  EXPECT_LE(worst, D);
  EXPECT_GT(w.state().guidance[0].target_u, 7.9);
}

// Speed emerges from power: a stronger actuator reaches the end of the path sooner.
TEST(guidance, StrongerActuatorArrivesSooner) {
  auto arrival = [](double max_force) {
    Model m = EmptyModel(20);
    m.bodies.push_back(Guided({Vec3(0, 2, 0), Vec3(4, 2, 0), Vec3(8, 3, 0)}, max_force, 1.0));
    World w(m);
    double t = -1;
    Advance(w, 20.0, [&](const World& world) {
      if (t < 0 && (world.OriginPosition(0) - Vec3(8, 3, 0)).norm() < 0.05) t = world.state().time;
    });
    return t;
  };
  const double weak = arrival(12), strong = arrival(40);  // weight 9.81 N
  std::printf("arrival: %.2f s with 12 N, %.2f s with 40 N\n", weak, strong);
  ASSERT_GT(strong, 0);
  ASSERT_GT(weak, 0);
  EXPECT_LT(strong, weak);
}

TEST(guidance, RotationTargetIsReachedWithinTheBasicAngle) {
  Model m = EmptyModel(6);
  m.gravity = Vec3::Zero();
  m.bodies.push_back(GuidedRotation(5, 15));
  World w(m);
  double worst = 0;
  Advance(w, 6.0, [&](const World& world) {
    worst = std::max(worst, world.state().guidance[0].rot_err);
  });
  EXPECT_LE(worst, DegToRad(15) * (1 + 1e-6));
  EXPECT_LT(QuatAngleBetween(w.state().bodies[0].q, m.bodies[0].rotation_actuator->keys.back()),
            DegToRad(1));
}

// A thrown ball hits a guided body: the body is knocked off its path (path_dist peaks), its
// target waits for several steps, and within 3 s it is back under 10% of the basic distance.
TEST(guidance, KnockedBodyComesBack) {
  Model m = EmptyModel(8);
  const double D = 0.5;
  m.bodies.push_back(Guided({Vec3(-6, 2, 0), Vec3(0, 2, 0), Vec3(6, 2, 0)}, 60, D));
  m.bodies[0].mass = 2.0;
  // Aim: where the undisturbed body is at t = 1.4 s, found by a dry run.
  Vec3 hit;
  {
    World dry(m);
    Advance(dry, 1.4);
    hit = dry.OriginPosition(0);
  }
  // Thrown at t = 1.0 s from 4 m away across the path, arriving at t = 1.4 s at that point.
  Body ball = SphereBody("ball", 0.15, hit + Vec3(0, 0, 4.0));
  ball.density = 1000;
  ball.velocity = Vec3(0, 9.81 * 0.2, -10);
  ball.spawn_time = 1.0;
  m.bodies.push_back(ball);
  World w(m);
  double peak = 0, peak_time = 0, last_u = -1;
  int waiting = 0, max_waiting = 0;
  std::vector<std::pair<double, double>> dist;
  Advance(w, 8.0, [&](const World& world) {
    const GuidanceState& g = world.state().guidance[0];
    if (g.path_dist > peak) {
      peak = g.path_dist;
      peak_time = world.state().time;
    }
    waiting = g.target_u == last_u && g.target_u < 2.0 ? waiting + 1 : 0;  // not at the end
    if (world.state().time > 1.0) max_waiting = std::max(max_waiting, waiting);
    last_u = g.target_u;
    dist.emplace_back(world.state().time, g.path_dist);
  });
  std::printf("knocked: peak path_dist %.3f m at %.2f s, target waited %d steps\n", peak, peak_time,
              max_waiting);
  EXPECT_GT(peak, 0.3 * D);  // clearly knocked off
  EXPECT_GE(max_waiting, 3);
  double after = 0;
  for (const auto& [t, d] : dist) {
    if (t > peak_time + 3.0) after = std::max(after, d);
  }
  EXPECT_LT(after, 0.1 * D);
}

}  // namespace
}  // namespace guidesim
