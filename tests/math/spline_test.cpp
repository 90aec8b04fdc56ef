// CardinalSpline and QuatSpline (paper section 3, lib/math/spline.h).
#include "math/spline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace guidesim {
namespace {

double Before(double u) { return std::nextafter(u, -std::numeric_limits<double>::infinity()); }

std::vector<Vec3> CurvyKeys() {
  return {Vec3(-6, 2, 0), Vec3(-2, 3.5, 1), Vec3(0, 3, -1), Vec3(3, 1, 0.5), Vec3(6, 2, 2),
          Vec3(7, 4, 0)};
}

// The rotation angle of a unit quaternion, in [0, pi].
double AngleOf(const Quat& q) { return QuatAngleBetween(q, Quat::Identity()); }

Quat AxisAngle(const Vec3& axis, double deg) {
  return Quat(Eigen::AngleAxisd(DegToRad(deg), axis.normalized()));
}

// ------------------------------------------------------------------ CardinalSpline

TEST(spline, CardinalPassesThroughKeys) {
  for (bool loop : {false, true}) {
    for (double tension : {0.0, 0.5}) {
      const auto keys = CurvyKeys();
      CardinalSpline s(keys, tension, loop);
      for (size_t i = 0; i < keys.size(); ++i) {
        EXPECT_LT((s.Eval(static_cast<double>(i)) - keys[i]).norm(), 1e-12) << i;
      }
      // The last key reached from the left (u = K - 1 on an open path, u -> K on a loop).
      const double last = static_cast<double>(keys.size() - 1);
      EXPECT_LT((s.Eval(last) - keys.back()).norm(), 1e-12);
      if (loop) {
        EXPECT_LT((s.Eval(Before(s.MaxParam())) - keys[0]).norm(), 1e-12);
      }
    }
  }
}

TEST(spline, CardinalIsC1AtKeys) {
  for (bool loop : {false, true}) {
    for (double tension : {0.0, 0.5}) {
      CardinalSpline s(CurvyKeys(), tension, loop);
      const int k = static_cast<int>(s.keys().size());
      const int last = loop ? k : k - 1;  // on a loop, u = K is the wrap to key 0
      for (int i = 1; i < last; ++i) {
        const Vec3 left = s.Derivative(Before(i));
        const Vec3 right = s.Derivative(i);
        EXPECT_LT((left - right).norm(), 1e-9) << "key " << i << " loop " << loop;
        EXPECT_LT((s.Eval(Before(i)) - s.Eval(i)).norm(), 1e-12);
      }
    }
  }
}

TEST(spline, CardinalDerivativeMatchesFiniteDifferences) {
  CardinalSpline s(CurvyKeys(), 0.3, false);
  const double e = 1e-6;
  for (double u = 0.1; u < 4.95; u += 0.37) {
    const Vec3 fd = (s.Eval(u + e) - s.Eval(u - e)) / (2 * e);
    EXPECT_LT((fd - s.Derivative(u)).norm(), 1e-6) << u;
  }
}

TEST(spline, CardinalTensionZeroIsCatmullRom) {
  const auto keys = CurvyKeys();
  CardinalSpline s(keys, 0.0, false);
  for (int i = 1; i + 2 < static_cast<int>(keys.size()); ++i) {
    for (double t : {0.5, 0.25, 0.8}) {
      const Vec3 &p0 = keys[i - 1], &p1 = keys[i], &p2 = keys[i + 1], &p3 = keys[i + 2];
      const Vec3 cr = 0.5 * (2 * p1 + (p2 - p0) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t * t +
                             (3 * p1 - p0 - 3 * p2 + p3) * t * t * t);
      EXPECT_LT((s.Eval(i + t) - cr).norm(), 1e-12) << i << " " << t;
    }
  }
}

TEST(spline, CardinalStraightLine) {
  std::vector<Vec3> keys;
  const Vec3 origin(1, 2, 3), dir = Vec3(1, -2, 0.5).normalized();
  for (int i = 0; i < 5; ++i) keys.push_back(origin + 1.5 * i * dir);
  // Catmull-Rom with equally spaced keys (and the phantom end rule) is linear in u.
  CardinalSpline cr(keys, 0.0, false);
  for (double u = 0; u <= 4; u += 0.125) {
    EXPECT_LT((cr.Eval(u) - (origin + 1.5 * u * dir)).norm(), 1e-12) << u;
  }
  // Any tension: the points stay on the line, in order.
  CardinalSpline t(keys, 0.6, false);
  double prev = -1;
  for (double u = 0; u <= 4; u += 0.125) {
    const Vec3 d = t.Eval(u) - origin;
    EXPECT_LT((d - d.dot(dir) * dir).norm(), 1e-12) << u;
    EXPECT_GE(d.dot(dir), prev);
    prev = d.dot(dir);
  }
}

TEST(spline, CardinalClampsOpenPath) {
  const auto keys = CurvyKeys();
  CardinalSpline s(keys, 0.0, false);
  EXPECT_DOUBLE_EQ(s.MaxParam(), 5.0);
  EXPECT_LT((s.Eval(-3) - keys.front()).norm(), 1e-12);
  EXPECT_LT((s.Eval(9) - keys.back()).norm(), 1e-12);
}

TEST(spline, CardinalOpenEndTangents) {
  const auto keys = CurvyKeys();
  for (double tension : {0.0, 0.5}) {
    CardinalSpline s(keys, tension, false);
    const Vec3 m0 = (1 - tension) * (keys[1] - keys[0]);
    const Vec3 mk = (1 - tension) * (keys[5] - keys[4]);
    EXPECT_LT((s.Derivative(0) - m0).norm(), 1e-12);
    EXPECT_LT((s.Derivative(5) - mk).norm(), 1e-12);
  }
  // Two keys: a straight segment, linear in u with tension 0.
  CardinalSpline two({Vec3(0, 0, 0), Vec3(2, 0, 0)}, 0.0, false);
  EXPECT_LT((two.Eval(0.3) - Vec3(0.6, 0, 0)).norm(), 1e-12);
}

TEST(spline, CardinalLoopWraps) {
  for (double tension : {0.0, 0.5}) {
    CardinalSpline s(CurvyKeys(), tension, true);
    const double k = s.MaxParam();
    EXPECT_DOUBLE_EQ(k, 6.0);
    for (double u = 0; u < 6; u += 0.173) {
      EXPECT_LT((s.Eval(u + k) - s.Eval(u)).norm(), 1e-12) << u;
      EXPECT_LT((s.Eval(u + 3 * k) - s.Eval(u)).norm(), 1e-11) << u;
      EXPECT_LT((s.Derivative(u + k) - s.Derivative(u)).norm(), 1e-11) << u;
    }
    // C1 across the wrap.
    EXPECT_LT((s.Eval(Before(k)) - s.Eval(0)).norm(), 1e-12);
    EXPECT_LT((s.Derivative(Before(k)) - s.Derivative(0)).norm(), 1e-9);
    // Loop tangent at key 0 uses the last key.
    const auto& keys = s.keys();
    EXPECT_LT((s.Derivative(0) - (1 - tension) * 0.5 * (keys[1] - keys[5])).norm(), 1e-12);
  }
}

TEST(spline, NearestBesideStraightSegment) {
  std::vector<Vec3> keys;
  for (int i = 0; i < 5; ++i) keys.push_back(Vec3(i, 0, 0));
  CardinalSpline s(keys, 0.0, false);
  double d = -1;
  const double u = s.Nearest(Vec3(2.3, 1, 0), &d);
  EXPECT_NEAR(u, 2.3, 1e-9);
  EXPECT_NEAR(d, 1.0, 1e-9);
  EXPECT_LT((s.Eval(u) - Vec3(2.3, 0, 0)).norm(), 1e-9);
  // Beyond the end: the end point.
  EXPECT_NEAR(s.Nearest(Vec3(6, 1, 0), &d), 4.0, 1e-12);
  EXPECT_NEAR(d, std::sqrt(5.0), 1e-12);
  // Null distance allowed.
  EXPECT_NEAR(s.Nearest(Vec3(0.7, -3, 0), nullptr), 0.7, 1e-9);
}

TEST(spline, NearestNearKey) {
  // Symmetric arch: the apex key (0, 1, 0) is nearest to points above it.
  CardinalSpline s({Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0)}, 0.0, false);
  double d;
  const double u = s.Nearest(Vec3(0, 1.5, 0), &d);
  EXPECT_NEAR(u, 1.0, 1e-9);
  EXPECT_NEAR(d, 0.5, 1e-9);
  EXPECT_LT((s.Eval(u) - Vec3(0, 1, 0)).norm(), 1e-9);
}

TEST(spline, NearestMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> box(-8, 8);
  for (bool loop : {false, true}) {
    CardinalSpline s(CurvyKeys(), 0.2, loop);
    const double umax = s.MaxParam();
    for (int trial = 0; trial < 40; ++trial) {
      const Vec3 p(box(rng), box(rng) * 0.5 + 2, box(rng) * 0.5);
      double d;
      const double u = s.Nearest(p, &d);
      EXPECT_GE(u, 0);
      EXPECT_LE(u, umax);
      EXPECT_NEAR((s.Eval(u) - p).norm(), d, 1e-12);
      double brute = std::numeric_limits<double>::infinity();
      const int n = 200000;
      for (int i = 0; i <= n; ++i) brute = std::min(brute, (s.Eval(umax * i / n) - p).norm());
      EXPECT_LE(d, brute + 1e-12) << trial;
      EXPECT_GE(d, brute - 1e-6) << trial;  // the brute force's own sampling error
    }
  }
}

TEST(spline, NearestIsDeterministic) {
  CardinalSpline s(CurvyKeys(), 0.0, true);
  double d1, d2;
  const double u1 = s.Nearest(Vec3(1, 2, 3), &d1);
  const double u2 = s.Nearest(Vec3(1, 2, 3), &d2);
  EXPECT_EQ(u1, u2);
  EXPECT_EQ(d1, d2);
}

// ------------------------------------------------------------------ QuatSpline

std::vector<Quat> RandomKeys(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1, 1);
  std::vector<Quat> keys;
  Quat q = Quat::Identity();
  for (int i = 0; i < n; ++i) {
    // Steps of up to ~70 degrees about random axes.
    const Vec3 axis = Vec3(uni(rng), uni(rng), uni(rng)).normalized();
    q = Quat(Eigen::AngleAxisd(0.3 + 0.9 * std::abs(uni(rng)), axis)) * q;
    keys.push_back((i % 2) ? Quat(-q.coeffs()) : q);  // mixed signs on purpose
  }
  return keys;
}

// World angular velocity by a second-order one-sided difference (h > 0: right, h < 0: left).
Vec3 AngularVelocity(const QuatSpline& s, double u, double h) {
  const Quat q0 = s.Eval(u);
  const Vec3 r1 = RotationVectorFromQuat(s.Eval(u + h) * q0.conjugate());
  const Vec3 r2 = RotationVectorFromQuat(s.Eval(u + 2 * h) * q0.conjugate());
  return (4 * r1 - r2) / (2 * h);
}

TEST(spline, QuatSlerpExtrapolates) {
  const Quat a = AxisAngle(Vec3(0, 0, 1), 10), b = AxisAngle(Vec3(0, 0, 1), 40);
  EXPECT_LT(QuatAngleBetween(QuatSpline::Slerp(a, b, 2), AxisAngle(Vec3(0, 0, 1), 70)), 1e-12);
  EXPECT_LT(QuatAngleBetween(QuatSpline::Slerp(a, b, -1), AxisAngle(Vec3(0, 0, 1), -20)),
            1e-12);
  EXPECT_LT(QuatAngleBetween(QuatSpline::Slerp(a, a, 0.7), a), 1e-12);
}

TEST(spline, QuatPassesThroughKeys) {
  for (bool loop : {false, true}) {
    const auto keys = RandomKeys(7, 3);
    QuatSpline s(keys, loop);
    for (size_t i = 0; i < keys.size(); ++i) {
      EXPECT_LT(QuatAngleBetween(s.Eval(static_cast<double>(i)), keys[i]), 1e-9) << i;
    }
    EXPECT_LT(QuatAngleBetween(s.Eval(6.0), keys[6]), 1e-9);
    if (loop) {
      EXPECT_LT(QuatAngleBetween(s.Eval(Before(7.0)), keys[0]), 1e-9);
    }
  }
}

TEST(spline, QuatStaysUnit) {
  for (bool loop : {false, true}) {
    QuatSpline s(RandomKeys(6, 11), loop);
    for (double u = -0.5; u < s.MaxParam() + 0.5; u += 0.0137) {
      EXPECT_NEAR(s.Eval(u).norm(), 1.0, 1e-12) << u;
    }
  }
}

TEST(spline, QuatTakesShortWay) {
  const Vec3 z(0, 0, 1);
  QuatSpline s({AxisAngle(z, 170), AxisAngle(z, -170)}, false);
  for (double u = 0; u <= 1; u += 0.01) {
    EXPECT_GE(AngleOf(s.Eval(u)), DegToRad(170) - 1e-9) << u;
  }
  EXPECT_NEAR(AngleOf(s.Eval(0.5)), kPi, 1e-9);
  // The rotation stays about z.
  const Vec3 r = RotationVectorFromQuat(s.Eval(0.3));
  EXPECT_LT(r.head<2>().norm(), 1e-9);
}

TEST(spline, QuatKeySignsDoNotMatter) {
  for (bool loop : {false, true}) {
    auto keys = RandomKeys(6, 5);
    QuatSpline a(keys, loop);
    for (size_t i = 0; i < keys.size(); i += 2) keys[i].coeffs() = -keys[i].coeffs();
    QuatSpline b(keys, loop);
    for (double u = 0; u < a.MaxParam(); u += 0.05) {
      EXPECT_LT(QuatAngleBetween(a.Eval(u), b.Eval(u)), 1e-12) << u;
    }
  }
}

TEST(spline, QuatIsC1AtKeys) {
  const double e = 1e-5;
  for (bool loop : {false, true}) {
    QuatSpline s(RandomKeys(8, 21), loop);
    const int k = static_cast<int>(s.keys().size());
    const int last = loop ? k : k - 1;  // on a loop, include the wrap at u = K
    for (int i = 1; i < last; ++i) {
      const Vec3 left = AngularVelocity(s, i, -e);
      const Vec3 right = AngularVelocity(s, i, e);
      EXPECT_LT((left - right).norm(), 1e-4 * std::max(1.0, right.norm()))
          << "key " << i << " loop " << loop << " left " << left.transpose() << " right "
          << right.transpose();
    }
    if (loop) {
      const Vec3 left = AngularVelocity(s, k, -e);
      const Vec3 right = AngularVelocity(s, 0, e);
      EXPECT_LT((left - right).norm(), 1e-4 * std::max(1.0, right.norm()));
    }
  }
}

TEST(spline, QuatPiecewiseSlerpIsNotC1) {
  // The C1 check above can fail: a corner (piecewise slerp) shows a jump in the same measure.
  const Vec3 x(1, 0, 0), y(0, 1, 0);
  const Quat k0 = Quat::Identity(), k1 = AxisAngle(x, 60), k2 = AxisAngle(y, 60) * k1;
  auto corner = [&](double u) {
    return u < 1 ? QuatSpline::Slerp(k0, k1, u) : QuatSpline::Slerp(k1, k2, u - 1);
  };
  const double e = 1e-5;
  const Vec3 left = RotationVectorFromQuat(k1 * corner(1 - e).conjugate()) / e;
  const Vec3 right = RotationVectorFromQuat(corner(1 + e) * k1.conjugate()) / e;
  EXPECT_GT((left - right).norm(), 0.1);
}

TEST(spline, QuatTwoKeys) {
  const Vec3 axis = Vec3(1, 2, -1).normalized();
  const Quat a = AxisAngle(axis, 0), b = AxisAngle(axis, 90);
  QuatSpline s({a, b}, false);
  EXPECT_DOUBLE_EQ(s.MaxParam(), 1.0);
  // Equally spaced keys on one axis (with the reflected phantoms): linear in angle.
  for (double u = 0; u <= 1; u += 0.1) {
    EXPECT_LT(QuatAngleBetween(s.Eval(u), AxisAngle(axis, 90 * u)), 1e-9) << u;
  }
  EXPECT_LT(QuatAngleBetween(s.Eval(-1), a), 1e-12);
  EXPECT_LT(QuatAngleBetween(s.Eval(3), b), 1e-12);
  // A two-key loop goes there and back.
  QuatSpline l({a, b}, true);
  EXPECT_DOUBLE_EQ(l.MaxParam(), 2.0);
  EXPECT_LT(QuatAngleBetween(l.Eval(1), b), 1e-9);
  EXPECT_LT(QuatAngleBetween(l.Eval(2), a), 1e-9);
  EXPECT_NEAR(l.Eval(0.5).norm(), 1.0, 1e-12);
}

TEST(spline, QuatLoopWraps) {
  QuatSpline s(RandomKeys(5, 9), true);
  const double k = s.MaxParam();
  EXPECT_DOUBLE_EQ(k, 5.0);
  for (double u = 0; u < k; u += 0.0931) {
    EXPECT_LT(QuatAngleBetween(s.Eval(u + k), s.Eval(u)), 1e-9) << u;
    EXPECT_LT(QuatAngleBetween(s.Eval(u + 4 * k), s.Eval(u)), 1e-9) << u;
  }
  EXPECT_LT(QuatAngleBetween(s.Eval(Before(k)), s.Eval(0)), 1e-9);
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// The signed angle the spline turns about `axis` from u = 0 to its end, summed over small
// steps (each the short way between neighbouring samples).
double TurnedAbout(const QuatSpline& s, const Vec3& axis, int steps = 4000) {
  double total = 0;
  Quat prev = s.Eval(0);
  for (int k = 1; k <= steps; ++k) {
    const Quat q = s.Eval(s.MaxParam() * k / steps);
    const Vec3 r = RotationVectorFromQuat(q * prev.conjugate());
    total += r.dot(axis);
    prev = q;
  }
  return total;
}

// Keys about one axis turn as written (issue 23.6): 0 then 237 degrees turns 237 (the short
// way is 123 the other way round), 0 then 720 turns twice, each about the same axis, with the
// parameter in the file's key units (key 1 at u = 1) and the keys themselves on the path.
TEST(QuatSplineTurns, KeysAboutOneAxisTurnAsWritten) {
  const Vec3 z = Vec3::UnitZ();
  for (const double deg : {237.0, 720.0, -400.0, 180.0}) {
    const std::vector<Quat> keys = {AxisAngle(z, 0), AxisAngle(z, deg)};
    const QuatSpline s(keys, false, {z * DegToRad(deg)});
    EXPECT_EQ(s.MaxParam(), 1.0);
    EXPECT_EQ(s.Pieces(0), deg == 237 ? 2 : deg == 720 ? 6 : deg == -400 ? 4 : 2) << deg;
    EXPECT_NEAR(RadToDeg(TurnedAbout(s, z)), deg, 1e-6) << deg;
    EXPECT_LT(QuatAngleBetween(s.Eval(1), keys[1]), 1e-12) << deg;
    // Even pieces, evenly spread: half way is half the turn.
    EXPECT_LT(QuatAngleBetween(s.Eval(0.5), AxisAngle(z, deg / 2)), 1e-9) << deg;
    // It never leaves the axis.
    for (int k = 0; k <= 100; ++k) {
      const Vec3 r = RotationVectorFromQuat(s.Eval(k / 100.0));
      EXPECT_LT(r.cross(z).norm(), 1e-9) << deg << " at " << k;
    }
  }
  // Three keys, 0, 237, 300: 237 then 63 more, 300 in all, key 1 at u = 1.
  const std::vector<Quat> keys = {AxisAngle(z, 0), AxisAngle(z, 237), AxisAngle(z, 300)};
  const QuatSpline s(keys, false, {z * DegToRad(237), z * DegToRad(63)});
  EXPECT_NEAR(RadToDeg(TurnedAbout(s, z)), 300, 1e-6);
  EXPECT_LT(QuatAngleBetween(s.Eval(1), keys[1]), 1e-12);
  EXPECT_EQ(s.Pieces(1), 1);
}

// No turn past 180 degrees (or none given): the plain spline, bit for bit, the short way.
TEST(QuatSplineTurns, OtherwiseTheShortWay) {
  const std::vector<Quat> keys = {AxisAngle(Vec3(1, 0, 0), 10), AxisAngle(Vec3(0, 1, 0), 300),
                                  AxisAngle(Vec3(0, 1, 1), 45)};
  const QuatSpline plain(keys, false), zero(keys, false, {Vec3::Zero(), Vec3::Zero()});
  for (int k = 0; k <= 40; ++k) {
    const Quat a = plain.Eval(k / 20.0), b = zero.Eval(k / 20.0);
    EXPECT_EQ(a.coeffs(), b.coeffs()) << k;
  }
  // About one axis, 0 then 237 without the turn: 123 degrees the other way.
  const Vec3 z = Vec3::UnitZ();
  const QuatSpline short_way({AxisAngle(z, 0), AxisAngle(z, 237)}, false);
  EXPECT_NEAR(RadToDeg(TurnedAbout(short_way, z)), -123, 1e-6);
}

}  // namespace
}  // namespace guidesim
