// The classic keyframe drive's timed target (render --compare timed; control/target.h,
// TimedTranslationParam, TimedRotationParam), from closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/target.h"

namespace guidesim {
namespace {

Quat AxisAngle(const Vec3& axis, double deg) {
  return Quat(Eigen::AngleAxisd(DegToRad(deg), axis.normalized()));
}

// A straight path of 2 keys, tension 0: P(u) = p0 + u (p1 - p0). The target is at exactly
// L t / T from the first key, reaches the last key at T and stays there.
TEST(TimedTarget, StraightTwoKeysMovesAtConstantSpeed) {
  const Vec3 p0(1, 2, 3), p1(7, 2, -5);  // L = 10
  const CardinalSpline path({p0, p1}, 0.0, false);
  const double T = 4.0;
  EXPECT_NEAR(PathLength(path, path.MaxParam()), 10.0, 1e-12);
  for (double t : {0.0, 0.3, 1.0, 2.5, 3.99}) {
    const Vec3 x = path.Eval(TimedTranslationParam(path, t, 0, T));
    EXPECT_NEAR((x - p0).norm(), 10.0 * t / T, 1e-9) << "t = " << t;
    EXPECT_NEAR((p1 - x).norm(), 10.0 * (1 - t / T), 1e-9) << "t = " << t;
  }
  for (double t : {4.0, 4.5, 100.0}) {
    EXPECT_EQ(TimedTranslationParam(path, t, 0, T), path.MaxParam()) << "t = " << t;
  }
}

// Three collinear keys, tension 0.5: P is not linear in u (slow at the keys), but the path is
// still the segment p0 p2, so the point at arc length s is p0 + s (p2 - p0) / L.
TEST(TimedTarget, StraightPathWithTensionIsUniformInArcLength) {
  const Vec3 p0(0, 0, 0), p1(3, 4, 0), p2(6, 8, 0);  // L = 10
  const CardinalSpline path({p0, p1, p2}, 0.5, false);
  const Vec3 dir = (p2 - p0).normalized();
  EXPECT_NEAR(PathLength(path, 2), 10.0, 1e-9);
  for (double t : {0.2, 0.9, 1.7, 2.0, 3.3}) {
    const double u = TimedTranslationParam(path, t, 0, 4.0);
    EXPECT_NEAR((path.Eval(u) - (p0 + 10.0 * t / 4.0 * dir)).norm(), 0, 1e-9) << "t = " << t;
  }
  // Halfway in time is the middle key (by symmetry), u = 1.
  EXPECT_NEAR(TimedTranslationParam(path, 2.0, 0, 4.0), 1.0, 1e-10);
}

// Before its spawn time the target is at the first key; the clock starts at t0.
TEST(TimedTarget, StartsAtTheSpawnTime) {
  const CardinalSpline path({Vec3(0, 0, 0), Vec3(2, 0, 0)}, 0.0, false);
  EXPECT_EQ(TimedTranslationParam(path, 0.5, 1.0, 2.0), 0.0);
  EXPECT_EQ(TimedTranslationParam(path, 1.0, 1.0, 2.0), 0.0);
  EXPECT_NEAR(path.Eval(TimedTranslationParam(path, 2.0, 1.0, 2.0)).x(), 1.0, 1e-9);
  EXPECT_EQ(TimedTranslationParam(path, 3.0, 1.0, 2.0), path.MaxParam());
  // T <= 0: at the end as soon as it exists.
  EXPECT_EQ(TimedTranslationParam(path, 1.5, 1.0, 0.0), path.MaxParam());
}

// A circle-like loop: one lap every T, then round again (the parameter keeps growing, as the
// guided one does); the arc length along a lap is linear in time.
TEST(TimedTarget, LoopGoesRoundAtTheLapPace) {
  std::vector<Vec3> keys;
  for (int i = 0; i < 8; ++i) {
    keys.emplace_back(2 * std::cos(2 * kPi * i / 8), 0, 2 * std::sin(2 * kPi * i / 8));
  }
  const CardinalSpline path(keys, 0.0, true);
  const double L = PathLength(path, path.MaxParam());
  const double T = 3.0;
  EXPECT_NEAR(TimedTranslationParam(path, 0.75, 0, T), 2.0, 1e-9);  // a quarter lap: key 2
  EXPECT_NEAR(TimedTranslationParam(path, 3.0, 0, T), 8.0, 1e-9);   // one lap
  EXPECT_NEAR(TimedTranslationParam(path, 3.75, 0, T), 10.0, 1e-9); // and a quarter
  const double u = TimedTranslationParam(path, 1.1, 0, T);
  EXPECT_NEAR(PathLength(path, u), L * 1.1 / T, 1e-9);
}

// The timed target is a function of the time alone: whatever the body does (pushed back,
// blocked), it never waits, unlike the guided one (AdvanceTranslationTarget) which stays put
// while the body is farther than the basic distance.
TEST(TimedTarget, NeverWaitsWhenTheBodyIsPushedBack) {
  const CardinalSpline path({Vec3(0, 0, 0), Vec3(10, 0, 0)}, 0.0, false);
  const Vec3 pushed_back(-5, 3, 0);  // far behind the path's start
  const TargetUpdate guided = AdvanceTranslationTarget(path, 0.2, pushed_back, 0.5);
  EXPECT_TRUE(guided.waited);
  EXPECT_EQ(guided.u, 0.2);
  double before = 0;
  for (int n = 1; n <= 100; ++n) {
    const double u = TimedTranslationParam(path, 0.05 * n, 0, 5.0);
    EXPECT_GT(u, before) << n;
    EXPECT_NEAR(u, 0.05 * n / 5.0, 1e-12) << n;
    before = u;
  }
}

// Rotation: uniform in the parameter; the end at T and after; a loop goes on round.
TEST(TimedTarget, RotationIsUniformInItsParameter) {
  const QuatSpline path({Quat::Identity(), AxisAngle(Vec3::UnitY(), 60),
                         AxisAngle(Vec3::UnitY(), 90)}, false);
  EXPECT_EQ(TimedRotationParam(path, 0.0, 0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(TimedRotationParam(path, 0.5, 0, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(TimedRotationParam(path, 1.0, 0, 2.0), 1.0);
  EXPECT_EQ(TimedRotationParam(path, 2.0, 0, 2.0), 2.0);
  EXPECT_EQ(TimedRotationParam(path, 9.0, 0, 2.0), 2.0);
  const QuatSpline flap({AxisAngle(Vec3::UnitX(), -40), AxisAngle(Vec3::UnitX(), 40)}, true);
  EXPECT_DOUBLE_EQ(TimedRotationParam(flap, 1.5, 0.5, 0.4), 2.0 * 1.0 / 0.4);
}

}  // namespace
}  // namespace guidesim
