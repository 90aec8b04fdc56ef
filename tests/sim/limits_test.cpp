// Physics at the limits (docs/physics.md, "At the limits"): spin bounded per substep, the
// speculative margin bounded, no pass-through up to the speed limit.
//   - a box spinning at 1e6 degrees/s over the floor falls freely until it touches (before:
//     launched at 1900 m/s from 1.8 m up, its margin 153 m);
//   - free flight at 1e5 degrees/s keeps its kinetic energy (before: 0.82x to 3.2x);
//   - a ball thrown or guided at up to World::kMaxNoTunnelSpeed, rigid or deformable, does not
//     pass through a static wall 5, 10 or 20 cm thick (before: guided at 450 m/s it did);
//   - spin below the bound is left alone, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/builders.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::Advance;

constexpr double kDegPerS = kPi / 180;  // 1 degree/s in rad/s

// The kinetic energy of body i in a state (J).
double Kinetic(const World& w, const BodyState& s, size_t i) {
  const RigidInfo& info = w.compiled().info[i];
  const Mat3 R = s.q.toRotationMatrix();
  const Vec3 L = R * info.inertia_body * R.transpose() * s.w;
  return 0.5 * info.mass * s.v.squaredNorm() + 0.5 * s.w.dot(L);
}

// The lowest corner of a box of half-sizes `half` (centred on its centre of mass), at a pose.
double LowestCorner(const Vec3& x, const Quat& q, const Vec3& half) {
  double low = x.y();
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                      (c & 4 ? 1 : -1) * half.z());
    low = std::min(low, (x + q * corner).y());
  }
  return low;
}

// The lowest the box's corners go over one substep, its rotation sampled (it turns at most
// kMaxRotation, so the slerp is the path of a body spinning about a fixed axis).
double LowestOverSubstep(const BodyState& a, const BodyState& b, const Vec3& half) {
  double low = LowestCorner(b.x, b.q, half);
  for (int k = 0; k < 64; ++k) {
    const double t = k / 64.0;
    low = std::min(low, LowestCorner(a.x + t * (b.x - a.x), a.q.slerp(t, b.q), half));
  }
  return low;
}

struct SpinDrop {
  double free_fall_error = 0;   // largest |v - v_free| before the first touch (m/s)
  double lowest_at_touch = 1e9;  // lowest corner over the substep of the first push (m)
  double touch_time = -1;        // s
  double energy_gain = 0;        // largest (E - E1) / E1 after the clamp, E = kinetic + m g y
  double max_spin_h = 0;         // largest |w| h after the first substep (rad)
  size_t contacts_first_step = 0;
};

// A cube of 0.5 m, 1 kg, its centre 1.8 m over the floor, spinning at `deg_per_s` about `axis`.
SpinDrop DropSpinningBox(double deg_per_s, const Vec3& axis, double seconds) {
  Model m = test::EmptyModel(seconds);
  m.bodies.push_back(test::Ground());
  const Vec3 size(0.5, 0.5, 0.5);
  Body box = test::BoxBody("box", size, Vec3(0, 1.8, 0));
  box.mass = 1;
  box.angular_velocity = axis.normalized() * deg_per_s * kDegPerS;
  m.bodies.push_back(box);
  World w(m);
  const double h = m.timestep / m.substeps, g = -m.gravity.y();
  SpinDrop out;
  double e1 = -1;
  bool touched = false;
  auto observe = [&](const std::vector<BodyState>& before, double time, const State& after) {
    const BodyState& a = before[1];
    const BodyState& b = after.bodies[1];
    const double energy = Kinetic(w, b, 1) + g * b.x.y();
    if (e1 < 0) {
      e1 = energy;  // after the first substep's clamp
    } else {
      out.max_spin_h = std::max(out.max_spin_h, b.w.norm() * h);
    }
    out.energy_gain = std::max(out.energy_gain, (energy - e1) / e1);
    if (touched) return;
    const double off = (b.v - (a.v + h * m.gravity)).norm();
    if (off > 1e-9) {
      touched = true;
      out.touch_time = time;
      out.lowest_at_touch = LowestOverSubstep(a, b, 0.5 * size);
    } else {
      out.free_fall_error = std::max(out.free_fall_error, std::abs(b.v.y() + g * after.time));
    }
  };
  w.Step(observe);
  out.contacts_first_step = w.contacts().size();
  while (w.state().time < seconds - 1e-9 && !w.failed()) w.Step(observe);
  EXPECT_FALSE(w.failed()) << w.failure();
  return out;
}

TEST(Limits, SpinningBoxOverTheFloorFallsUntilItTouches) {
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0.3, 0.5, 0.8), Vec3(0, 0, 1)}) {
    const SpinDrop d = DropSpinningBox(1e6, axis, 1.5);
    std::printf("axis (%.1f %.1f %.1f): contacts at t=0 %zu, free fall off by %.2g m/s, first "
                "push at %.4f s with the lowest corner at %.4f m, energy gain %.2g, |w| h %.4f\n",
                axis.x(), axis.y(), axis.z(), d.contacts_first_step, d.free_fall_error,
                d.touch_time, d.lowest_at_touch, d.energy_gain, d.max_spin_h);
    // The margin is bounded: 1.37 m of air under the corners is past it (it was 153 m).
    EXPECT_EQ(d.contacts_first_step, 0u);
    // Free fall, exactly, until the first push; which comes only once a corner is within
    // one substep's turn of the floor: the speculative contact takes the corner's velocity
    // as straight over the substep, so it may push up to kMaxRotation R early (R = 0.433 m,
    // the corners' distance from the centre), never from further.
    EXPECT_LT(d.free_fall_error, 1e-9);
    EXPECT_GT(d.touch_time, 0.4);  // from 1.8 m, corners 0.433 m out: 0.46 s at the earliest
    EXPECT_LT(d.lowest_at_touch, World::kMaxRotation * std::sqrt(3) * 0.25);
    // What the impact does with the spin, it does without adding energy.
    EXPECT_LT(d.energy_gain, 1e-6);
    EXPECT_LE(d.max_spin_h, World::kMaxRotation * (1 + 1e-12));
  }
}

// Zero gravity, a body of unequal moments spinning at 1e5 degrees/s: the clamp takes it to
// kMaxRotation per substep at the first substep; after that its energy and angular momentum
// stay (the splitting cut into pieces, IntegrateAngular).
TEST(Limits, FreeSpinKeepsItsEnergy) {
  struct Case {
    const char* name;
    Vec3 size;
  };
  for (const Case& c : {Case{"box 1 x 0.5 x 0.25", Vec3(1, 0.5, 0.25)},
                        Case{"rod 0.71 x 0.057 x 0.021", Vec3(0.057, 0.71, 0.021)}}) {
    Model m = test::EmptyModel(5);
    m.gravity = Vec3::Zero();
    Body b = test::BoxBody("box", c.size, Vec3::Zero());
    b.mass = 1;
    b.angular_velocity = Vec3(0.6, 0.7, 0.4).normalized() * 1e5 * kDegPerS;
    m.bodies.push_back(b);
    World w(m);
    w.Step();
    const double e1 = w.KineticEnergy(0), l1 = w.AngularMomentum(0).norm();
    double lo = 1, hi = 1, l_err = 0;
    Advance(w, 5.0, [&](const World& world) {
      lo = std::min(lo, world.KineticEnergy(0) / e1);
      hi = std::max(hi, world.KineticEnergy(0) / e1);
      l_err = std::max(l_err, std::abs(world.AngularMomentum(0).norm() / l1 - 1));
    });
    std::printf("%s: energy %.6g J after the clamp, then within [%.6f, %.6f] of it over 5 s; "
                "|L| within %.2g\n", c.name, e1, lo, hi, l_err);
    // Never more; less only where the clamp cuts the peaks of |w| as the body wobbles.
    EXPECT_GT(lo, 0.99) << c.name;
    EXPECT_LT(hi, 1 + 1e-9) << c.name;
    EXPECT_LT(l_err, 0.01) << c.name;
  }
}

// The clamp leaves spin below the bound alone: a ball at 0.99 of it keeps its angular
// velocity bit for bit; at 1.5 times it, it is taken to the bound, direction kept.
TEST(Limits, SpinBelowTheBoundIsLeftAlone) {
  for (double f : {0.5, 0.99, 1.5}) {
    Model m = test::EmptyModel(1);
    m.gravity = Vec3::Zero();
    Body ball = test::SphereBody("ball", 0.2, Vec3::Zero());
    const double max_w = World::kMaxRotation / (m.timestep / m.substeps);
    const Vec3 w0 = Vec3(0.3, -0.4, 0.5).normalized() * f * max_w;
    ball.angular_velocity = w0;
    m.bodies.push_back(ball);
    World w(m);
    Advance(w, 1.0);
    const Vec3 w1 = w.state().bodies[0].w;
    if (f < 1) {
      EXPECT_EQ(w1, w0) << f;
    } else {
      EXPECT_NEAR(w1.norm(), max_w, 1e-9 * max_w) << f;
      EXPECT_NEAR(w1.normalized().dot(w0.normalized()), 1, 1e-12) << f;
    }
  }
}

struct Shot {
  double deepest = -1e9;  // the ball centre's furthest x past the wall's near face (m)
  bool failed = false;
};

// A ball of radius 0.1 m, 1 kg, reaching a static wall of `thickness` (its near face at
// x = -thickness / 2) at `speed` after 2.5 timesteps: thrown, or guided at that cruise speed
// along a path through the wall (basic distance speed dt / alpha, an actuator far stronger
// than it needs, compensating: the sensor winds up against the wall).
Shot ShootAtWall(double speed, double thickness, bool deformable, bool guided) {
  Model m = test::EmptyModel(1);
  m.gravity = Vec3::Zero();
  Body wall = test::BoxBody("wall", Vec3(thickness, 4, 4), Vec3::Zero());
  wall.is_static = true;
  m.bodies.push_back(wall);
  const double r = 0.1, near = -0.5 * thickness, dt = m.timestep;
  const Vec3 start(near - r - 2.5 * speed * dt, 0, 0);
  Body ball = test::SphereBody("ball", r, start);
  ball.mass = 1;
  ball.velocity = Vec3(speed, 0, 0);
  if (deformable) {
    Deformable d;
    d.thickness = 0.03;
    d.stiffness = 1e6;
    ball.deformable = d;
  }
  if (guided) {
    TranslationActuator t;
    t.basic_distance = speed * dt / t.alpha;
    t.max_force = 100 * ball.mass.value() * speed / dt;
    t.keys = {start, start + Vec3(10 * t.basic_distance, 0, 0)};
    ball.translation = t;
  }
  m.bodies.push_back(ball);
  World w(m);
  Shot out;
  auto observe = [&](const std::vector<BodyState>&, double, const State& s) {
    out.deepest = std::max(out.deepest, s.bodies[1].x.x() - near);
  };
  for (int k = 0; k < 15 && !w.failed(); ++k) w.Step(observe);
  out.failed = w.failed();
  if (out.failed) std::printf("  %s\n", w.failure().c_str());
  return out;
}

TEST(Limits, NothingPassesThroughAWallUpToTheSpeedLimit) {
  for (bool deformable : {false, true}) {
    for (bool guided : {false, true}) {
      for (double thickness : {0.05, 0.1, 0.2}) {
        for (double speed : {10.0, 100.0, 450.0, 1e3, 1e4, World::kMaxNoTunnelSpeed}) {
          const Shot s = ShootAtWall(speed, thickness, deformable, guided);
          std::printf("%s %s ball at %g m/s, wall %.2f m: centre at most %.4f m past the near "
                      "face\n", deformable ? "deformable" : "rigid", guided ? "guided" : "thrown",
                      speed, thickness, s.deepest);
          EXPECT_FALSE(s.failed);
          // The centre stays out of the wall: the surface (a deformable ball's core, 3 cm
          // inside) stops at the wall, within the contact's max_overlap (3 cm) of it.
          const double core = deformable ? 0.07 : 0.1;
          EXPECT_LT(s.deepest, -core + 0.0301) << speed << " m/s, " << thickness << " m";
        }
      }
    }
  }
}

}  // namespace
}  // namespace guidesim
