// Contacts against analytic answers: restitution, Coulomb friction on flat ground and slopes,
// stacking, tunnelling, momentum and energy, spawn_time, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/builders.h"
#include "sim/telemetry.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::BoxBody;
using test::EmptyModel;
using test::Ground;
using test::SphereBody;

constexpr double kG = 9.81;

using test::Advance;

// A ball dropped from height H onto a plane with restitution e rebounds to e^2 H.
double ReboundHeight(double e, double drop) {
  Model m = EmptyModel();
  m.bodies.push_back(Ground());
  m.bodies[0].restitution = 0;  // the pair uses the larger: the ball's e
  const double r = 0.1;
  m.bodies.push_back(SphereBody("ball", r, Vec3(0, r + drop, 0)));
  m.bodies[1].restitution = e;
  World w(m);
  bool bounced = false;
  double apex = 0;
  Advance(w, 2.0, [&](const World& world) {
    const BodyState& b = world.state().bodies[1];
    if (!bounced && b.v.y() > 0) bounced = true;
    if (bounced) apex = std::max(apex, b.x.y() - r);
  });
  return apex;
}

TEST(Contacts, ReboundHeightIsESquaredOfDrop) {
  for (double e : {0.5, 0.8}) {
    const double drop = 1.0;
    const double h = ReboundHeight(e, drop);
    std::printf("e = %.2f: rebound %.4f m, expected %.4f m\n", e, h, e * e * drop);
    EXPECT_NEAR(h, e * e * drop, 0.05 * e * e * drop) << "e = " << e;
  }
}

TEST(Contacts, NoRestitutionStaysDown) {
  Model m = EmptyModel();
  m.bodies.push_back(Ground());
  m.bodies[0].restitution = 0;
  m.bodies.push_back(SphereBody("ball", 0.1, Vec3(0, 1.1, 0)));
  m.bodies[1].restitution = 0;
  World w(m);
  Advance(w, 0.6);  // lands at about 0.43 s
  double max_y = 0;
  Advance(w, 1.0, [&](const World& world) { max_y = std::max(max_y, world.state().bodies[1].x.y()); });
  EXPECT_LT(max_y - 0.1, 1e-3);  // never leaves the ground by more than 1 mm
  EXPECT_GT(w.state().bodies[1].x.y() - 0.1, -1e-3);  // and does not sink
  EXPECT_LT(w.state().bodies[1].v.norm(), 1e-3);
}

// A box sliding at v0 on a plane with friction mu stops after v0^2 / (2 mu g).
TEST(Contacts, SlidingBoxStopsAtTheFrictionDistance) {
  for (double mu : {0.3, 0.6}) {
    Model m = EmptyModel();
    m.bodies.push_back(Ground());
    m.bodies[0].friction = mu;
    m.bodies.push_back(BoxBody("box", Vec3(0.4, 0.2, 0.4), Vec3(0, 0.1, 0)));
    m.bodies[1].friction = mu;
    m.bodies[1].restitution = 0;
    m.bodies[0].restitution = 0;
    const double v0 = 3.0;
    m.bodies[1].velocity = Vec3(v0, 0, 0);
    World w(m);
    Advance(w, 3.0);
    const double expect = v0 * v0 / (2 * mu * kG);
    const double got = w.state().bodies[1].x.x();
    std::printf("mu = %.1f: slid %.4f m, expected %.4f m\n", mu, got, expect);
    EXPECT_NEAR(got, expect, 0.05 * expect);
    EXPECT_LT(w.state().bodies[1].v.norm(), 1e-3);
    EXPECT_NEAR(w.state().bodies[1].x.y(), 0.1, 1e-3);
  }
}

// A box resting on a slope of angle theta (a tilted plane; the box turned to match).
Model SlopeModel(double theta, double mu) {
  Model m = EmptyModel();
  const Vec3 n(-std::sin(theta), std::cos(theta), 0);  // downhill is +x
  m.bodies.push_back(Ground(n, 0));
  m.bodies[0].friction = mu;
  Body box = BoxBody("box", Vec3(0.4, 0.2, 0.4), 0.1 * n);
  box.rotation = Quat(Eigen::AngleAxisd(theta, Vec3::UnitZ()));
  box.friction = mu;
  box.restitution = 0;
  m.bodies[0].restitution = 0;
  m.bodies.push_back(box);
  return m;
}

TEST(Contacts, GentleSlopeHoldsTheBox) {
  const double mu = 0.5, theta = 0.8 * std::atan(mu);
  Model m = SlopeModel(theta, mu);
  World w(m);
  const Vec3 x0 = w.state().bodies[1].x;
  Advance(w, 5.0);
  const double moved = (w.state().bodies[1].x - x0).norm();
  std::printf("slope %.1f deg (atan mu = %.1f deg): moved %.3g m in 5 s\n", RadToDeg(theta),
              RadToDeg(std::atan(mu)), moved);
  EXPECT_LT(moved, 1e-3);
}

TEST(Contacts, SteepSlopeAcceleratesAtGSinMinusMuCos) {
  const double mu = 0.3, theta = DegToRad(35);
  Model m = SlopeModel(theta, mu);
  World w(m);
  Advance(w, 0.2);  // settle the first contact
  const Vec3 d(std::cos(theta), std::sin(theta), 0);  // uphill along the slope
  const double v1 = -w.state().bodies[1].v.dot(d);
  Advance(w, 1.0);
  const double v2 = -w.state().bodies[1].v.dot(d);
  const double a = (v2 - v1) / 1.0;
  const double expect = kG * (std::sin(theta) - mu * std::cos(theta));
  std::printf("steep slope: a = %.4f m/s^2, expected %.4f\n", a, expect);
  EXPECT_NEAR(a, expect, 0.05 * expect);
}

TEST(Contacts, StackOfEightBoxesStands) {
  Model m = EmptyModel(10);
  m.bodies.push_back(Ground());
  const double s = 0.5;
  for (int i = 0; i < 8; ++i) {
    m.bodies.push_back(BoxBody("box" + std::to_string(i), Vec3(s, s, s), Vec3(0, s / 2 + i * s, 0)));
  }
  World w(m);
  const Vec3 top0 = w.state().bodies[8].x;
  Advance(w, 10.0);
  const Vec3 top = w.state().bodies[8].x;
  const double drift = (top - top0).norm();
  std::printf("stack of 8: top drifted %.3g m in 10 s\n", drift);
  EXPECT_LT(drift, 0.01);
  for (size_t i = 1; i < m.bodies.size(); ++i) EXPECT_LT(w.state().bodies[i].v.norm(), 0.01);
}

TEST(Contacts, PyramidOfTwentyBoxesStands) {
  Model m = EmptyModel(10);
  m.bodies.push_back(Ground());
  const double s = 0.5, gap = 0.02;
  // Rows of 6, 5, 4, 3, 2 = 20 boxes, each row centred on the one below.
  std::vector<Vec3> start;
  for (int row = 0; row < 5; ++row) {
    const int count = 6 - row;
    for (int k = 0; k < count; ++k) {
      const double x = (k - (count - 1) / 2.0) * (s + gap);
      m.bodies.push_back(BoxBody("b" + std::to_string(row) + "_" + std::to_string(k), Vec3(s, s, s),
                                 Vec3(x, s / 2 + row * s, 0)));
      start.push_back(m.bodies.back().position);
    }
  }
  ASSERT_EQ(start.size(), 20u);
  World w(m);
  Advance(w, 10.0);
  double worst = 0;
  for (size_t i = 0; i < start.size(); ++i) {
    worst = std::max(worst, (w.state().bodies[i + 1].x - start[i]).norm());
  }
  std::printf("pyramid of 20: worst drift %.3g m in 10 s\n", worst);
  EXPECT_LT(worst, 0.01);
}

// Speculative contacts: a 5 cm sphere at 20 m/s (0.4 m per timestep, eight times its
// diameter... four times the wall) does not pass through a 10 cm static box.
TEST(Contacts, FastSphereDoesNotTunnel) {
  Model m = EmptyModel(1);
  m.gravity = Vec3::Zero();
  Body wall = BoxBody("wall", Vec3(0.1, 1, 1), Vec3(0, 0, 0));
  wall.is_static = true;
  m.bodies.push_back(wall);
  m.bodies.push_back(SphereBody("bullet", 0.025, Vec3(-1.0, 0.1, 0.05)));
  m.bodies[1].velocity = Vec3(20, 0, 0);
  m.bodies[1].restitution = 0.5;
  World w(m);
  double max_x = -1e9;
  Advance(w, 0.5, [&](const World& world) { max_x = std::max(max_x, world.state().bodies[1].x.x()); });
  EXPECT_LT(max_x, -0.05 - 0.025 + 1e-3);  // never past the wall's near face
  EXPECT_LT(w.state().bodies[1].v.x(), 0);  // bounced back
}

// Head-on collision of two balls in zero gravity: momentum is conserved (1e-6 relative) and
// the kinetic energy does not grow.
TEST(Contacts, HeadOnCollisionConservesMomentum) {
  for (double e : {0.0, 0.5, 1.0}) {
    Model m = EmptyModel(1);
    m.gravity = Vec3::Zero();
    m.bodies.push_back(SphereBody("a", 0.2, Vec3(-1, 0, 0)));
    m.bodies.push_back(SphereBody("b", 0.3, Vec3(1, 0, 0)));
    m.bodies[0].velocity = Vec3(3, 0, 0);
    m.bodies[1].velocity = Vec3(-1, 0, 0);
    m.bodies[0].restitution = m.bodies[1].restitution = e;
    World w(m);
    auto momentum = [&]() {
      return w.info(0).mass * w.state().bodies[0].v + w.info(1).mass * w.state().bodies[1].v;
    };
    auto energy = [&]() { return w.KineticEnergy(0) + w.KineticEnergy(1); };
    const Vec3 p0 = momentum();
    const double e0 = energy();
    double max_e = e0;
    Advance(w, 1.0, [&](const World&) { max_e = std::max(max_e, energy()); });
    EXPECT_LE((momentum() - p0).norm(), 1e-6 * p0.norm()) << "e = " << e;
    EXPECT_LE(max_e, e0 * (1 + 1e-9)) << "e = " << e;
    // They did collide, with the pair's restitution: the relative velocity went from -4 m/s
    // to +4 e m/s.
    const double vrel = w.state().bodies[1].v.x() - w.state().bodies[0].v.x();
    EXPECT_NEAR(vrel, 4 * e, 0.02) << "e = " << e;
  }
}

TEST(Contacts, SpawnTimeHidesTheBodyUntilThen) {
  Model m = EmptyModel(1);
  m.bodies.push_back(Ground());
  m.bodies.push_back(SphereBody("early", 0.1, Vec3(0, 0.1, 0)));
  Body late = SphereBody("late", 0.1, Vec3(0.05, 0.1, 0));  // would overlap "early"
  late.spawn_time = 0.5;
  late.velocity = Vec3(1, 0, 0);
  m.bodies.push_back(late);
  World w(m);
  std::string rows;
  AppendTelemetryRows(w, &rows);
  EXPECT_EQ(rows.find(",late,"), std::string::npos);
  bool seen_early_absent = true;
  Advance(w, 1.0, [&](const World& world) {
    std::string r;
    AppendTelemetryRows(world, &r);
    const bool present = r.find(",late,") != std::string::npos;
    if (world.state().time < 0.5 - 1e-9 && present) seen_early_absent = false;
    if (world.state().time >= 0.5 - 1e-9) {
      EXPECT_TRUE(present) << world.state().time;
    }
    // Before spawning, "late" does not push "early" away.
    if (world.state().time < 0.5 - 1e-9) {
      EXPECT_LT(world.state().bodies[1].v.norm(), 1e-6);
    }
  });
  EXPECT_TRUE(seen_early_absent);
  // After spawning at the same place, the two separate.
  EXPECT_GT((w.state().bodies[2].x - w.state().bodies[1].x).norm(), 0.19);
}

TEST(Contacts, SameSceneTwiceGivesIdenticalTelemetry) {
  auto run = []() {
    Model m = EmptyModel(2);
    m.bodies.push_back(Ground());
    for (int i = 0; i < 6; ++i) {
      m.bodies.push_back(BoxBody("b" + std::to_string(i), Vec3(0.3, 0.2, 0.25),
                                 Vec3(0.05 * i, 0.3 + 0.25 * i, 0.02 * i)));
      m.bodies.back().angular_velocity = Vec3(0.3 * i, 1, 0.5);
    }
    World w(m);
    std::string rows;
    Advance(w, 2.0, [&](const World& world) { AppendTelemetryRows(world, &rows); });
    return rows;
  };
  const std::string a = run();
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, run());
}

}  // namespace
}  // namespace guidesim
