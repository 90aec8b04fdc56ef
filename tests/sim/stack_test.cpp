// Tall stacks (issue 23, point 2): a resting column of 30 cubes, a pyramid of 20 rows and a
// small pile dropped in columns (the benchmark pile of scripts/make-pile.py, cut down) stand and
// settle; the floor carries the weight. The 2000- and 4000-box piles are measured by
// scripts/bench-pile.sh (docs/physics.md, "Tall stacks").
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
using test::BoxBody;
using test::EmptyModel;
using test::Ground;

constexpr double kG = 9.81;

// A cube of side s and 1 kg (the scripts' scenes' mass) with the given friction, restitution 0.
Body Cube(const std::string& name, double s, const Vec3& position, double friction) {
  Body b = BoxBody(name, Vec3(s, s, s), position);
  b.mass = 1.0;
  b.friction = friction;
  b.restitution = 0;
  return b;
}

// The tilt of a cube (rad): the angle of its axis nearest to vertical from vertical.
double Tilt(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  const double up = R.row(1).cwiseAbs().maxCoeff();
  return std::acos(std::min(1.0, up));
}

// The lowest corner of a cube of side s (m).
double LowestCorner(const BodyState& b, double s) {
  const Mat3 R = b.q.toRotationMatrix();
  return b.x.y() - 0.5 * s * R.row(1).cwiseAbs().sum();
}

// The floor's normal force over the weight of the dynamic bodies, at the last substep.
double FloorShare(const World& w, double total_mass) {
  std::vector<World::ContactReport> reports;
  w.ContactReports(&reports);
  double fn = 0;
  for (const World::ContactReport& r : reports) {
    if (r.body_a == 0) fn -= r.force.y();  // body 0 is the floor; the force is on body_a
  }
  return fn / (total_mass * kG);
}

Model Column(int n, double s, double friction, double duration) {
  Model m = EmptyModel(duration);
  m.bodies.push_back(Ground());
  m.bodies[0].friction = friction;
  for (int i = 0; i < n; ++i) {
    m.bodies.push_back(Cube("box" + std::to_string(i), s, Vec3(0, s / 2 + i * s, 0), friction));
  }
  return m;
}

// A resting column of n cubes of 0.4 m, 1 kg, friction 0.6 (scripts/make-stack.py column n),
// over 8 s: how far its boxes drift and sink, their tilt, the lowest corner, the floor's share.
void CheckColumn(int n, double bound) {
  const double s = 0.4;
  Model m = Column(n, s, 0.6, 8);
  World w(m);
  std::vector<Vec3> start;
  for (int i = 1; i <= n; ++i) start.push_back(w.state().bodies[static_cast<size_t>(i)].x);
  double tilt = 0, lowest = 1;
  Advance(w, 8.0, [&](const World& world) {
    for (int i = 1; i <= n; ++i) {
      const BodyState& b = world.state().bodies[static_cast<size_t>(i)];
      tilt = std::max(tilt, Tilt(b.q));
      lowest = std::min(lowest, LowestCorner(b, s));
    }
  });
  double drift = 0, sink = 0;
  for (int i = 1; i <= n; ++i) {
    const Vec3 d = w.state().bodies[static_cast<size_t>(i)].x - start[static_cast<size_t>(i - 1)];
    drift = std::max(drift, std::hypot(d.x(), d.z()));
    sink = std::max(sink, -d.y());
  }
  const double share = FloorShare(w, n);
  std::printf("column of %d: drift %.4f m, sink %.4f m, tilt %.3f deg, lowest corner %.5f m, "
              "floor carries %.4f of the weight\n",
              n, drift, sink, tilt * 180 / kPi, lowest, share);
  EXPECT_LT(drift, bound);
  EXPECT_LT(sink, bound);
  EXPECT_NEAR(share, 1.0, 0.01);
}

// 20 boxes: 8 m tall (on main it toppled within 8 s; 15 sank 15 mm).
TEST(Stacks, ColumnOfTwentyStands) { CheckColumn(20, 0.01); }

// 30 boxes, 12 m, within 2 cm (Bullet 3.24: 17 cm of drift). A column of soft contacts is an
// elastic column under its own weight, and buckles past Greenhill's height (q L^3 = 7.84 EI);
// with one sweep at 125 Hz (0.4 m boxes stood up to about 11.6 m) it drifted 13.7 cm. Three
// sweeps at 200 Hz stand about 1.37 times taller (docs/physics.md, "Tall stacks").
TEST(Stacks, ColumnOfThirtyStands) { CheckColumn(30, 0.02); }

// A 2D pyramid of 20 rows (210 cubes of 0.5 m, 1 cm apart in a row), resting, 5 s.
TEST(Stacks, PyramidOfTwentyRowsStands) {
  const int rows = 20;
  const double s = 0.5, gap = 0.01;
  Model m = EmptyModel(5);
  m.bodies.push_back(Ground());
  m.bodies[0].friction = 0.6;
  for (int row = 0; row < rows; ++row) {
    const int count = rows - row;
    for (int k = 0; k < count; ++k) {
      const double x = (k - (count - 1) / 2.0) * (s + gap);
      m.bodies.push_back(
          Cube("b" + std::to_string(row) + "_" + std::to_string(k), s, Vec3(x, s / 2 + row * s, 0), 0.6));
    }
  }
  const size_t n = m.bodies.size() - 1;
  ASSERT_EQ(n, 210u);
  World w(m);
  std::vector<Vec3> start;
  for (size_t i = 1; i <= n; ++i) start.push_back(w.state().bodies[i].x);
  Advance(w, 5.0);
  double worst = 0, speed = 0;
  for (size_t i = 1; i <= n; ++i) {
    worst = std::max(worst, (w.state().bodies[i].x - start[i - 1]).norm());
    speed = std::max(speed, w.state().bodies[i].v.norm());
  }
  const double share = FloorShare(w, static_cast<double>(n));
  std::printf("pyramid of %d rows: worst box moved %.4f m, fastest %.4f m/s, floor carries %.4f "
              "of the weight\n", rows, worst, speed, share);
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(speed, 0.01);
  EXPECT_NEAR(share, 1.0, 0.01);
}

// The benchmark pile cut down: 3 x 3 columns of 10 cubes of 0.5 m (friction 0.5), centres
// 0.6 m apart, the lowest layer 1 m up, dropped; 2 s.
TEST(Stacks, SmallPileSettles) {
  const int side = 3, layers = 10;
  const double s = 0.5;
  Model m = EmptyModel(2);
  m.bodies.push_back(Ground());
  m.bodies[0].friction = 0.5;
  m.bodies[0].restitution = 0;
  for (int layer = 0; layer < layers; ++layer) {
    for (int row = 0; row < side; ++row) {
      for (int col = 0; col < side; ++col) {
        m.bodies.push_back(
            Cube("box", s, Vec3(0.6 * col, 1.0 + s / 2 + 0.6 * layer, 0.6 * row), 0.5));
      }
    }
  }
  const size_t n = m.bodies.size() - 1;
  World w(m);
  double tilt = 0, lowest = 1;
  Advance(w, 2.0, [&](const World& world) {
    for (size_t i = 1; i <= n; ++i) {
      const BodyState& b = world.state().bodies[i];
      tilt = std::max(tilt, Tilt(b.q));
      lowest = std::min(lowest, LowestCorner(b, s));
    }
  });
  double speed = 0;
  for (size_t i = 1; i <= n; ++i) speed = std::max(speed, w.state().bodies[i].v.norm());
  const double share = FloorShare(w, static_cast<double>(n));
  std::printf("pile of %zu: fastest %.4f m/s at 2 s, tilt %.3f deg, lowest corner %.5f m, floor "
              "carries %.4f of the weight\n", n, speed, tilt * 180 / kPi, lowest, share);
  EXPECT_LT(speed, 0.25);
  EXPECT_LT(tilt, 10 * kPi / 180);
  EXPECT_GT(lowest, -0.002);
  EXPECT_NEAR(share, 1.0, 0.02);
}

}  // namespace
}  // namespace guidesim
