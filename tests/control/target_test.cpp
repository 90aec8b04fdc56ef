// Target search on key-frame paths (paper sections 3.1, 3.2, lib/control/target.h).
#include "control/target.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace guidesim {
namespace {

Quat AxisAngle(const Vec3& axis, double deg) {
  return Quat(Eigen::AngleAxisd(DegToRad(deg), axis.normalized()));
}

// The body turns the fraction f of the way to the target, the short way.
Quat TurnToward(const Quat& body, Quat target, double f) {
  if (target.dot(body) < 0) target.coeffs() = -target.coeffs();
  return QuatSpline::Slerp(body, target, f).normalized();
}

CardinalSpline Wiggly(bool loop) {
  return CardinalSpline({Vec3(-6, 2, 0), Vec3(-3, 3, 1), Vec3(0, 3, 0), Vec3(3, 1.5, -1),
                         Vec3(6, 2, 0)},
                        0.0, loop);
}

CardinalSpline Circle(double radius, int keys) {
  std::vector<Vec3> k;
  for (int i = 0; i < keys; ++i) {
    const double a = 2 * kPi * i / keys;
    k.push_back(Vec3(radius * std::cos(a), 1, radius * std::sin(a)));
  }
  return CardinalSpline(k, 0.0, true);
}

TEST(target, FirstUpdateIsAtBasicDistance) {
  const CardinalSpline path = Wiggly(false);
  const Vec3 body = path.Eval(0);
  const TargetUpdate t = AdvanceTranslationTarget(path, 0, body, 0.5);
  EXPECT_FALSE(t.waited);
  EXPECT_FALSE(t.at_end);
  EXPECT_GT(t.u, 0);
  EXPECT_NEAR((path.Eval(t.u) - body).norm(), 0.5, 0.5e-6);
}

TEST(target, WaitsWhenBodyTooFar) {
  const CardinalSpline path = Wiggly(false);
  const Vec3 body = path.Eval(1.3) + Vec3(0, 2, 0);
  const TargetUpdate t = AdvanceTranslationTarget(path, 1.3, body, 0.5);
  EXPECT_TRUE(t.waited);
  EXPECT_FALSE(t.at_end);
  EXPECT_EQ(t.u, 1.3);
}

TEST(target, StaysWhenBodyExactlyAtBasicDistance) {
  std::vector<Vec3> keys;
  for (int i = 0; i < 4; ++i) keys.push_back(Vec3(i, 0, 0));
  CardinalSpline line(keys, 0.0, false);  // linear in u
  const TargetUpdate t = AdvanceTranslationTarget(line, 1.0, Vec3(0.5, 0, 0), 0.5);
  EXPECT_FALSE(t.waited);
  EXPECT_EQ(t.u, 1.0);
}

TEST(target, NeverMovesBackward) {
  std::vector<Vec3> keys;
  for (int i = 0; i < 4; ++i) keys.push_back(Vec3(i, 0, 0));
  CardinalSpline line(keys, 0.0, false);
  // Body ahead of the target: the target jumps ahead of the body, never behind u.
  TargetUpdate t = AdvanceTranslationTarget(line, 1.0, Vec3(1.2, 0, 0), 0.5);
  EXPECT_NEAR(t.u, 1.7, 1e-9);
  // Body pushed back behind the target, within the basic distance: the only forward point at
  // the basic distance is ahead.
  t = AdvanceTranslationTarget(line, 1.7, Vec3(1.4, 0, 0), 0.5);
  EXPECT_NEAR(t.u, 1.9, 1e-9);
  // Pushed farther back: waits.
  t = AdvanceTranslationTarget(line, 1.9, Vec3(1.0, 0, 0), 0.5);
  EXPECT_TRUE(t.waited);
  EXPECT_EQ(t.u, 1.9);
}

// A body chasing its target: each step it closes a fraction of the distance.
TEST(target, FollowsToTheEndOfAnOpenPath) {
  const CardinalSpline path = Wiggly(false);
  const double basic = 0.5;
  Vec3 body = path.Eval(0) + Vec3(0, 0.1, 0);
  double u = 0;
  bool reached = false;
  for (int step = 0; step < 2000 && !reached; ++step) {
    const TargetUpdate t = AdvanceTranslationTarget(path, u, body, basic);
    ASSERT_GE(t.u, u) << step;
    EXPECT_LE(t.u, path.MaxParam());
    if (!t.waited && !t.at_end) {
      EXPECT_NEAR((path.Eval(t.u) - body).norm(), basic, 1e-6 * basic) << step;
    }
    u = t.u;
    reached = t.at_end;
    body += 0.3 * (path.Eval(u) - body);
  }
  EXPECT_TRUE(reached);
  EXPECT_EQ(u, path.MaxParam());
  // Once at the end it stays there.
  for (int step = 0; step < 5; ++step) {
    const TargetUpdate t = AdvanceTranslationTarget(path, u, body, basic);
    EXPECT_EQ(t.u, path.MaxParam());
    EXPECT_TRUE(t.at_end);
    body += 0.3 * (path.Eval(u) - body);
  }
}

TEST(target, WrapsOnALoop) {
  const CardinalSpline path = Circle(3.0, 8);
  const double basic = 0.6;
  Vec3 body = path.Eval(0);
  double u = 0;
  int waits = 0;
  for (int step = 0; step < 1000; ++step) {
    const TargetUpdate t = AdvanceTranslationTarget(path, u, body, basic);
    ASSERT_GE(t.u, u);
    EXPECT_FALSE(t.at_end);
    if (t.waited) {
      ++waits;
    } else {
      EXPECT_NEAR((path.Eval(t.u) - body).norm(), basic, 1e-6 * basic) << step;
    }
    u = t.u;
    body += 0.3 * (path.Eval(u) - body);
  }
  EXPECT_GT(u, 2 * path.MaxParam());
  EXPECT_EQ(waits, 0);
}

TEST(target, LoopInsideBasicDistanceGoesToFarthestPoint) {
  const CardinalSpline path = Circle(0.1, 6);  // whole loop within 0.5 of its centre
  const Vec3 centre(0.05, 1, 0);
  const TargetUpdate t = AdvanceTranslationTarget(path, 0.2, centre, 0.5);
  EXPECT_FALSE(t.waited);
  EXPECT_GT(t.u, 0.2);
  EXPECT_LE(t.u, 0.2 + path.MaxParam());
  // The farthest point from a centre shifted toward +x is near angle pi, u near 3.
  EXPECT_NEAR(t.u, 3.0, 0.06);
}

TEST(target, OpenPathShorterThanBasicDistanceEndsAtOnce) {
  CardinalSpline path({Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.2, 0, 0)}, 0.0, false);
  const TargetUpdate t = AdvanceTranslationTarget(path, 0, Vec3(0, 0, 0), 1.0);
  EXPECT_TRUE(t.at_end);
  EXPECT_FALSE(t.waited);
  EXPECT_EQ(t.u, 2.0);
}

TEST(target, RotationFollowsToTheEnd) {
  const Vec3 y(0, 1, 0), x(1, 0, 0);
  QuatSpline path({AxisAngle(y, 0), AxisAngle(y, 60), AxisAngle(x, 40) * AxisAngle(y, 90),
                   AxisAngle(x, 80)},
                  false);
  const double basic = DegToRad(10);
  Quat body = path.Eval(0);
  double u = 0;
  bool reached = false;
  int moves = 0;
  for (int step = 0; step < 2000 && !reached; ++step) {
    const TargetUpdate t = AdvanceRotationTarget(path, u, Quat::Identity(), body, basic);
    ASSERT_GE(t.u, u);
    if (!t.waited && !t.at_end) {
      ++moves;
      EXPECT_NEAR(QuatAngleBetween(path.Eval(t.u), body), basic, 1e-6 * basic) << step;
    }
    u = t.u;
    reached = t.at_end;
    body = TurnToward(body, path.Eval(u), 0.3);
  }
  EXPECT_GT(moves, 10);
  EXPECT_TRUE(reached);
  EXPECT_EQ(u, path.MaxParam());
}

TEST(target, RotationWaitsAndUsesFrame) {
  const Vec3 z(0, 0, 1);
  QuatSpline path({AxisAngle(z, 0), AxisAngle(z, 90), AxisAngle(z, 180)}, false);
  const Quat frame = AxisAngle(Vec3(1, 1, 0), 50);
  const double basic = DegToRad(15);
  // Body at the frame's key 0: the target moves to 15 degrees from it.
  TargetUpdate t = AdvanceRotationTarget(path, 0, frame, frame, basic);
  EXPECT_FALSE(t.waited);
  EXPECT_NEAR(QuatAngleBetween(frame * path.Eval(t.u), frame), basic, 1e-6 * basic);
  EXPECT_NEAR(t.u, 15.0 / 90.0, 1e-6);  // equally spaced keys on one axis: linear in angle
  // Without the frame the same body is 50 degrees away: the target waits.
  const TargetUpdate w = AdvanceRotationTarget(path, t.u, Quat::Identity(), frame, basic);
  EXPECT_TRUE(w.waited);
  EXPECT_EQ(w.u, t.u);
}

TEST(target, RotationWrapsOnALoop) {
  const Vec3 z(0, 0, 1);
  QuatSpline path({AxisAngle(z, 0), AxisAngle(z, 120), AxisAngle(z, 240)}, true);
  const double basic = DegToRad(20);
  Quat body = Quat::Identity();
  double u = 0;
  for (int step = 0; step < 400; ++step) {
    const TargetUpdate t = AdvanceRotationTarget(path, u, Quat::Identity(), body, basic);
    ASSERT_GE(t.u, u);
    EXPECT_FALSE(t.at_end);
    if (!t.waited) {
      EXPECT_NEAR(QuatAngleBetween(path.Eval(t.u), body), basic, 1e-6 * basic) << step;
    }
    u = t.u;
    body = TurnToward(body, path.Eval(u), 0.3);
  }
  EXPECT_GT(u, path.MaxParam());
}

}  // namespace
}  // namespace guidesim
