// Joints (hinge, ball, fixed) against analytic answers: the physical pendulum's period, hinge
// limits and the ball's cone, momentum in zero gravity, a hanging chain, a fixed joint under
// load, joined bodies that overlap, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>

#include "sim/builders.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::BoxBody;
using test::EmptyModel;
using test::SphereBody;

constexpr double kG = 9.81;

using test::Advance;

Body StaticSphere(const std::string& name, double radius, const Vec3& position) {
  Body b = SphereBody(name, radius, position);
  b.is_static = true;
  return b;
}

Joint MakeJoint(JointType type, int parent, int child, const Vec3& anchor,
                const Vec3& axis = Vec3::UnitZ()) {
  Joint j;
  j.type = type;
  j.bodies = {parent, child};
  j.anchor = anchor;
  if (type == JointType::kHinge) j.axis = axis.normalized();
  return j;
}

// A sphere of radius r hinged (axis Z) to a static body at distance L, released from 5
// degrees: the physical pendulum, T = 2 pi sqrt(I_pivot / (m g L)), I_pivot = 2/5 m r^2 + m L^2,
// with the finite-amplitude factor 1 + theta0^2 / 16.
TEST(joints, HingePendulumPeriodMatchesThePhysicalPendulum) {
  const double L = 1.0, r = 0.05, theta0 = DegToRad(5);
  Model m = EmptyModel(12);
  m.bodies.push_back(StaticSphere("pivot", 0.02, Vec3(0, 0, 0)));
  m.bodies.push_back(SphereBody("bob", r, Vec3(L * std::sin(theta0), -L * std::cos(theta0), 0)));
  m.joints.push_back(MakeJoint(JointType::kHinge, 0, 1, Vec3(0, 0, 0)));
  World w(m);
  const double expected =
      2 * kPi * std::sqrt((0.4 * r * r + L * L) / (kG * L)) * (1 + theta0 * theta0 / 16);
  // Crossings of the vertical, interpolated linearly within the timestep.
  std::vector<double> crossings;
  double prev_angle = theta0, prev_time = 0;
  Advance(w, 12, [&](const World& world) {
    const Vec3& x = world.state().bodies[1].x;
    const double angle = std::atan2(x.x(), -x.y());
    const double t = world.state().time;
    if ((prev_angle > 0) != (angle > 0)) {
      crossings.push_back(prev_time + (t - prev_time) * prev_angle / (prev_angle - angle));
    }
    prev_angle = angle;
    prev_time = t;
  });
  ASSERT_GE(crossings.size(), 9u);
  // Half periods between crossings; the period over all of them.
  const double period = 2 * (crossings.back() - crossings.front()) /
                        static_cast<double>(crossings.size() - 1);
  std::printf("pendulum period %.5f s, expected %.5f s (error %.3f%%)\n", period, expected,
              100 * (period - expected) / expected);
  EXPECT_NEAR(period, expected, 0.02 * expected);
  // The amplitude barely decays (the solver is nearly conservative for one joint).
  double max_sep = 0;
  Advance(w, 1, [&](const World& world) {
    max_sep = std::max(max_sep, world.JointAnchorSeparation(0));
  });
  std::printf("pendulum anchor separation %.4f mm\n", 1e3 * max_sep);
  EXPECT_LT(max_sep, 1e-3);
}

// A 1 m rod hinged at one end to a static body (axis Z, horizontal at t = 0), limits
// [-0.5, 0.5] rad, thrown at the limits by an initial spin, then held by gravity.
double LimitOvershoot(double spin) {
  Model m = EmptyModel(4);
  m.bodies.push_back(StaticSphere("pivot", 0.02, Vec3(0, 0, 0)));
  Body rod = BoxBody("rod", Vec3(1, 0.1, 0.1), Vec3(0.5, 0, 0));
  rod.angular_velocity = Vec3(0, 0, spin);
  rod.velocity = rod.angular_velocity.cross(Vec3(0.5, 0, 0));
  m.bodies.push_back(rod);
  Joint j = MakeJoint(JointType::kHinge, 0, 1, Vec3(0, 0, 0));
  j.limits = std::array<double, 2>{-0.5, 0.5};
  m.joints.push_back(j);
  World w(m);
  double overshoot = -1, lo = 0, hi = 0;
  Advance(w, 4, [&](const World& world) {
    const double a = world.JointHingeAngle(0);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
    overshoot = std::max({overshoot, -0.5 - a, a - 0.5});
  });
  std::printf("spin %+.0f rad/s: angle in [%.4f, %.4f] rad, overshoot %.4f deg\n", spin, lo, hi,
              RadToDeg(overshoot));
  EXPECT_LT(lo, -0.49);  // it reached the lower limit (gravity holds it there)
  return overshoot;
}

TEST(joints, HingeAngleNeverPassesItsLimits) {
  EXPECT_LT(LimitOvershoot(-20), DegToRad(0.5));  // down onto the lower limit
  EXPECT_LT(LimitOvershoot(+20), DegToRad(0.5));  // up to the upper, then down to the lower
}

// A rod hanging from a ball joint with a 20 degree cone, thrown sideways: its swing (the angle
// of anchor -> centre of mass from the vertical) stays inside the cone.
TEST(joints, BallSwingStaysInsideItsCone) {
  Model m = EmptyModel(3);
  m.bodies.push_back(StaticSphere("pivot", 0.02, Vec3(0, 0, 0)));
  Body rod = BoxBody("rod", Vec3(0.1, 1, 0.1), Vec3(0, -0.5, 0));
  rod.angular_velocity = Vec3(8, 0, 5);  // swings out and twists
  rod.angular_velocity += Vec3(0, 3, 0);
  rod.velocity = rod.angular_velocity.cross(Vec3(0, -0.5, 0));
  m.bodies.push_back(rod);
  Joint j = MakeJoint(JointType::kBall, 0, 1, Vec3(0, 0, 0));
  j.cone = DegToRad(20);
  m.joints.push_back(j);
  World w(m);
  double max_swing = 0;
  Advance(w, 3, [&](const World& world) {
    const BodyState& b = world.state().bodies[1];
    const Vec3 axis = b.q * Vec3(0, -1, 0);  // the rod's own axis (its swing axis at t = 0)
    max_swing = std::max(max_swing, std::acos(std::clamp(axis.y() * -1.0, -1.0, 1.0)));
  });
  std::printf("ball cone 20 deg: max swing %.3f deg\n", RadToDeg(max_swing));
  EXPECT_GT(max_swing, DegToRad(19));
  EXPECT_LT(max_swing, DegToRad(20.5));
}

// A small ball (radius 5 cm) on a ball joint 1 m from a static anchor, thrown at 3 m/s across
// the tether against a 100 degree cone, in zero gravity and in gravity (20 cm out, to reach
// the cone): the swing (the angle of anchor -> ball from its direction at t = 0) stops at
// the cone. Its inertia about its own centre is 1/1000 of m L^2: the cone row solved as a
// bare couple let it swing to 104.6 degrees (issue 23.6).
double BallOnATether(double length, double gravity) {
  Model m = EmptyModel(3);
  m.gravity = Vec3(0, -gravity, 0);
  m.bodies.push_back(StaticSphere("pivot", 0.05, Vec3(0, 0, 0)));
  Body bob = SphereBody("bob", 0.05, Vec3(0, -length, 0));
  bob.velocity = Vec3(3, 0, 0);
  m.bodies.push_back(bob);
  Joint j = MakeJoint(JointType::kBall, 0, 1, Vec3(0, 0, 0));
  j.cone = DegToRad(100);
  m.joints.push_back(j);
  World w(m);
  double max_swing = 0, max_sep = 0;
  Advance(w, 3, [&](const World& world) {
    const Vec3 to_bob = world.state().bodies[1].x.normalized();  // anchor -> ball
    max_swing = std::max(max_swing, std::acos(std::clamp(-to_bob.y(), -1.0, 1.0)));
    max_sep = std::max(max_sep, world.JointAnchorSeparation(0));
  });
  std::printf("ball on a %.1f m tether at 3 m/s, g %.2f, cone 100 deg: max swing %.3f deg, "
              "anchors %.2f mm apart at most\n", length, gravity, RadToDeg(max_swing), 1e3 * max_sep);
  EXPECT_LT(max_sep, 1e-3);
  return max_swing;
}

TEST(joints, BallConeHoldsAFastSwing) {
  for (const auto& [length, gravity] : {std::pair{1.0, 0.0}, std::pair{0.2, kG}}) {
    const double swing = BallOnATether(length, gravity);
    EXPECT_GT(swing, DegToRad(98)) << length;  // it reached the cone
    EXPECT_LT(swing, DegToRad(100.5)) << length;
  }
}

// The hinge's limits seen by a small ball (radius 5 cm) 1 m from the hinge, thrown at 3 m/s
// about the axis against a 50 degree limit in zero gravity: the angle stops at the limit.
// Solved as a bare couple (the ball's inertia about its own centre, 1/1000 of m L^2), the
// limit row let it turn to 59.3 degrees; solved through the joint's point, as the cone is.
double HingeBallOvershoot(double speed, double length = 1, double max_stretch = 1e-3) {
  Model m = EmptyModel(3);
  m.gravity = Vec3::Zero();
  m.bodies.push_back(StaticSphere("pivot", 0.05, Vec3(0, 0, 0)));
  Body bob = SphereBody("bob", 0.05, Vec3(0, -length, 0));
  bob.velocity = Vec3(speed, 0, 0);
  m.bodies.push_back(bob);
  Joint j = MakeJoint(JointType::kHinge, 0, 1, Vec3(0, 0, 0));
  j.limits = std::array<double, 2>{DegToRad(-50), DegToRad(50)};
  m.joints.push_back(j);
  World w(m);
  double hi = 0, lo = 0, max_sep = 0;
  Advance(w, 3, [&](const World& world) {
    hi = std::max(hi, world.JointHingeAngle(0));
    lo = std::min(lo, world.JointHingeAngle(0));
    max_sep = std::max(max_sep, world.JointAnchorSeparation(0));
  });
  std::printf("ball %.1f m out on a hinge at %.0f m/s, limits +-50 deg: angle in [%.3f, %.3f] "
              "deg, anchors %.2f mm apart at most\n", length, speed, RadToDeg(lo), RadToDeg(hi),
              1e3 * max_sep);
  EXPECT_LT(max_sep, max_stretch);
  return std::max(hi, -lo);
}

TEST(joints, HingeLimitHoldsAFastSwing) {
  for (const double speed : {1.0, 3.0}) {
    const double angle = HingeBallOvershoot(speed);
    EXPECT_GT(angle, DegToRad(49)) << speed;  // it reached the limit
    EXPECT_LT(angle, DegToRad(50.5)) << speed;
  }
}

// Between the two: levers from 0.2 to 2 m (the ball's own inertia from 1/40 to 1/4000 of
// m L^2) and speeds from 1 to 6 m/s (up to 30 rad/s at 0.2 m, where the ball pulls on the
// joint with 180 g: its soft correction lets it stretch 1.3 mm there, 0.6 mm at 0.5 m).
TEST(joints, HingeLimitHoldsOverLeversAndSpeeds) {
  for (const double length : {0.2, 0.5, 2.0}) {
    for (const double speed : {1.0, 2.0, 6.0}) {
      const double angle = HingeBallOvershoot(speed, length, 2e-3);
      EXPECT_GT(angle, DegToRad(49)) << length << " m, " << speed << " m/s";
      EXPECT_LT(angle, DegToRad(50.5)) << length << " m, " << speed << " m/s";
    }
  }
}

// Zero gravity: three bodies joined by a limited hinge and a ball joint with a cone, spinning
// and tumbling: total momentum and angular momentum about the centre of mass stay put.
TEST(joints, JointsConserveMomentumInZeroGravity) {
  Model m = EmptyModel(2);
  m.gravity = Vec3::Zero();
  Body a = BoxBody("a", Vec3(0.4, 0.2, 0.3), Vec3(0, 0, 0));
  a.velocity = Vec3(0.3, 0.1, -0.2);
  a.angular_velocity = Vec3(1, 2, 0.5);
  Body b = BoxBody("b", Vec3(0.3, 0.3, 0.5), Vec3(0.6, 0, 0));
  b.velocity = Vec3(-0.2, 0.4, 0.1);
  b.angular_velocity = Vec3(-1, 0.5, 3);
  Body c = SphereBody("c", 0.12, Vec3(0.6, 0.8, 0));
  c.velocity = Vec3(0, 0, 1);
  c.angular_velocity = Vec3(0, 5, 0);
  m.bodies = {a, b, c};
  Joint hinge = MakeJoint(JointType::kHinge, 0, 1, Vec3(0.3, 0, 0), Vec3(0.3, 1, 0.2));
  hinge.limits = std::array<double, 2>{-0.4, 0.3};
  m.joints.push_back(hinge);
  Joint ball = MakeJoint(JointType::kBall, 1, 2, Vec3(0.6, 0.4, 0));
  ball.cone = 0.3;
  m.joints.push_back(ball);
  World w(m);
  auto momenta = [](const World& world, Vec3* P, Vec3* L) {
    double M = 0;
    Vec3 mx = Vec3::Zero();
    *P = Vec3::Zero();
    for (size_t i = 0; i < world.state().bodies.size(); ++i) {
      const double mi = world.info(i).mass;
      M += mi;
      mx += mi * world.state().bodies[i].x;
      *P += mi * world.state().bodies[i].v;
    }
    const Vec3 xc = mx / M, vc = *P / M;
    *L = Vec3::Zero();
    for (size_t i = 0; i < world.state().bodies.size(); ++i) {
      const BodyState& s = world.state().bodies[i];
      *L += world.info(i).mass * (s.x - xc).cross(s.v - vc) + world.AngularMomentum(i);
    }
  };
  Vec3 P0, L0;
  momenta(w, &P0, &L0);
  double dp = 0, dl = 0, max_sep = 0;
  double hinge_lo = 0, hinge_hi = 0;
  Advance(w, 2, [&](const World& world) {
    Vec3 P, L;
    momenta(world, &P, &L);
    dp = std::max(dp, (P - P0).norm() / P0.norm());
    dl = std::max(dl, (L - L0).norm() / L0.norm());
    max_sep = std::max({max_sep, world.JointAnchorSeparation(0), world.JointAnchorSeparation(1)});
    hinge_lo = std::min(hinge_lo, world.JointHingeAngle(0));
    hinge_hi = std::max(hinge_hi, world.JointHingeAngle(0));
  });
  std::printf("zero g: momentum drift %.2e, angular momentum drift %.2e (relative), "
              "max separation %.3f mm, hinge in [%.3f, %.3f]\n",
              dp, dl, 1e3 * max_sep, hinge_lo, hinge_hi);
  EXPECT_EQ(w.state().contacts_max, 0);  // only the joints act
  EXPECT_LT(dp, 1e-6);
  EXPECT_LT(dl, 1e-6);
  // The joints did work: the hinge reached a limit.
  EXPECT_TRUE(hinge_lo < -0.39 || hinge_hi > 0.29);
}

// A chain of n capsule links (length 0.2 between caps, radius 0.03: 0.26 m each) along +X from
// a static anchor at the origin, hinged about Z at their ends.
Model Chain(int n, double duration) { return test::HingedChain(n, duration); }

// Released from horizontal, the chain whips (its tip passes 11 m/s, its links hit each
// other) and stays connected. The joints are frictionless, so it does not come to rest in
// 10 s (docs/physics.md, Joints): the test asserts that it loses energy, never gains it.
double ChainEnergy(const World& w) {
  double e = 0;
  for (size_t i = 1; i < w.state().bodies.size(); ++i) {
    e += w.KineticEnergy(i) + w.info(i).mass * kG * w.state().bodies[i].x.y();
  }
  return e;
}

TEST(joints, HangingChainStaysConnectedAndDoesNotGainEnergy) {
  const Model m = Chain(10, 10);
  World w(m);
  const double e0 = ChainEnergy(w);
  double max_sep = 0, late_sep = 0, max_gain = -1e9;
  Advance(w, 10, [&](const World& world) {
    for (size_t j = 0; j < world.model().joints.size(); ++j) {
      const double s = world.JointAnchorSeparation(j);
      max_sep = std::max(max_sep, s);
      if (world.state().time > 8) late_sep = std::max(late_sep, s);
    }
    max_gain = std::max(max_gain, ChainEnergy(world) - e0);
  });
  double max_speed = 0;
  for (size_t i = 1; i < w.state().bodies.size(); ++i) {
    const BodyState& b = w.state().bodies[i];
    max_speed = std::max(max_speed, b.v.norm() + b.w.norm() * 0.13);  // at the link's ends
  }
  // At rest, hanging straight down, the energy would be sum m g y_i.
  double e_rest = 0;
  for (size_t i = 1; i < w.state().bodies.size(); ++i) {
    e_rest -= w.info(i).mass * kG * (static_cast<double>(i) - 0.5) * 0.26;
  }
  std::printf("chain of 10: max separation %.3f mm (whipping), %.3f mm (t > 8 s); energy "
              "%.2f J -> %.2f J (at rest: %.2f J), most gained %.3f J; fastest point after "
              "10 s %.3f m/s\n",
              1e3 * max_sep, 1e3 * late_sep, e0, ChainEnergy(w), e_rest, max_gain, max_speed);
  EXPECT_LT(max_sep, 8e-3);
  EXPECT_LT(late_sep, 2e-3);
  EXPECT_LT(max_gain, 0.01 * std::abs(e_rest));  // gravity's work plus round-off, no more
  EXPECT_LT(ChainEnergy(w), e0 - 0.2 * std::abs(e_rest));  // the solver dissipates
}

// The same chain with a little air drag (body `damping`, 1/s) stays connected and comes to
// rest hanging straight down: every point slower than 1 cm/s after 10 s.
TEST(joints, HangingChainWithDampingComesToRest) {
  Model m = Chain(10, 10);
  for (size_t i = 1; i < m.bodies.size(); ++i) m.bodies[i].damping = 1.5;
  World w(m);
  double max_sep = 0;
  Advance(w, 10, [&](const World& world) {
    for (size_t j = 0; j < world.model().joints.size(); ++j) {
      max_sep = std::max(max_sep, world.JointAnchorSeparation(j));
    }
  });
  double max_speed = 0;
  for (size_t i = 1; i < w.state().bodies.size(); ++i) {
    const BodyState& b = w.state().bodies[i];
    max_speed = std::max(max_speed, b.v.norm() + b.w.norm() * 0.13);
  }
  const Vec3 tip = w.OriginPosition(w.state().bodies.size() - 1);
  std::printf("damped chain of 10: max separation %.3f mm, fastest point after 10 s %.4f m/s, "
              "last link at (%.3f, %.3f)\n",
              1e3 * max_sep, max_speed, tip.x(), tip.y());
  EXPECT_LT(max_sep, 8e-3);
  EXPECT_LT(max_speed, 0.01);
  EXPECT_NEAR(tip.x(), 0, 0.02);  // hanging straight down
  EXPECT_NEAR(tip.y(), -9.5 * 0.26, 0.02);
}

// A box hinged to a static body swings, carrying a second box held by a fixed joint off to
// its side (a bending load): their relative pose stays as at t = 0.
TEST(joints, FixedJointHoldsTwoBodiesAsOne) {
  Model m = EmptyModel(3);
  m.bodies.push_back(StaticSphere("pivot", 0.02, Vec3(0, 0, 0)));
  const Vec3 axis = Vec3(0.2, 0.1, 1).normalized();
  Body a = BoxBody("a", Vec3(0.1, 0.6, 0.1), Vec3(0, -0.3, 0));
  a.angular_velocity = 2 * axis;
  a.velocity = a.angular_velocity.cross(Vec3(0, -0.3, 0));
  m.bodies.push_back(a);
  Body b = BoxBody("b", Vec3(0.5, 0.2, 0.2), Vec3(0.3, -0.6, 0.1));
  b.rotation = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()));
  b.angular_velocity = a.angular_velocity;
  b.velocity = a.angular_velocity.cross(b.position);
  m.bodies.push_back(b);
  m.joints.push_back(MakeJoint(JointType::kHinge, 0, 1, Vec3(0, 0, 0), axis));
  Joint fixed;
  fixed.type = JointType::kFixed;
  fixed.bodies = {1, 2};
  fixed.anchor = Vec3(0.05, -0.55, 0.05);
  m.joints.push_back(fixed);
  World w(m);
  auto relative = [](const World& world, Vec3* dx, Quat* dq) {
    const BodyState& pa = world.state().bodies[1];
    const BodyState& pb = world.state().bodies[2];
    *dx = pa.q.conjugate() * (pb.x - pa.x);
    *dq = pa.q.conjugate() * pb.q;
  };
  Vec3 x0;
  Quat q0;
  relative(w, &x0, &q0);
  double max_dx = 0, max_da = 0, max_sep = 0;
  Advance(w, 3, [&](const World& world) {
    max_sep = std::max(max_sep, world.JointAnchorSeparation(1));
    Vec3 dx;
    Quat dq;
    relative(world, &dx, &dq);
    max_dx = std::max(max_dx, (dx - x0).norm());
    max_da = std::max(max_da, QuatAngleBetween(dq, q0));
  });
  std::printf("fixed joint: anchors apart %.4f mm, relative orientation %.4f deg, child's "
              "centre of mass (0.26 m from the anchor) moves %.4f mm\n",
              1e3 * max_sep, RadToDeg(max_da), 1e3 * max_dx);
  EXPECT_LT(max_sep, 1e-3);
  EXPECT_LT(max_dx, 2e-3);
  EXPECT_LT(max_da, DegToRad(0.5));
}

// Two overlapping boxes joined by a fixed joint without an anchor, in zero gravity, at rest:
// joined bodies never collide, so nothing pushes them apart.
TEST(joints, JoinedBodiesDoNotCollide) {
  Model m = EmptyModel(1);
  m.gravity = Vec3::Zero();
  m.bodies.push_back(BoxBody("a", Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 0)));
  m.bodies.push_back(BoxBody("b", Vec3(0.5, 0.5, 0.5), Vec3(0.3, 0.1, 0)));  // 20 cm deep
  Joint fixed;
  fixed.type = JointType::kFixed;
  fixed.bodies = {0, 1};
  m.joints.push_back(fixed);
  World w(m);
  Advance(w, 1);
  const double moved = (w.state().bodies[1].x - Vec3(0.3, 0.1, 0)).norm() +
                       w.state().bodies[0].x.norm();
  std::printf("overlapping joined boxes: moved %.3g m, contacts %d\n", moved,
              w.state().contacts_max);
  EXPECT_EQ(w.state().contacts_max, 0);
  EXPECT_LT(moved, 1e-9);
  EXPECT_LT(w.state().bodies[1].v.norm() + w.state().bodies[1].w.norm(), 1e-9);
}

TEST(joints, TwoRunsGiveIdenticalStates) {
  const Model m = Chain(6, 2);
  World w1(m), w2(m);
  Advance(w1, 2);
  Advance(w2, 2);
  ASSERT_EQ(w1.state().bodies.size(), w2.state().bodies.size());
  for (size_t i = 0; i < w1.state().bodies.size(); ++i) {
    const BodyState& a = w1.state().bodies[i];
    const BodyState& b = w2.state().bodies[i];
    EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * 3), 0) << i;
    EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), sizeof(double) * 3), 0) << i;
    EXPECT_EQ(std::memcmp(a.w.data(), b.w.data(), sizeof(double) * 3), 0) << i;
    EXPECT_EQ(std::memcmp(a.q.coeffs().data(), b.q.coeffs().data(), sizeof(double) * 4), 0) << i;
  }
  // And the chain moved.
  EXPECT_GT((w1.state().bodies.back().x - m.bodies.back().position).norm(), 0.1);
}

}  // namespace
}  // namespace guidesim
