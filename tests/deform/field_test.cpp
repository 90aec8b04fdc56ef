// The implicit deformable model's field (issue 11, groundwork), from the closed forms of
// shared/research/implicit-model.md, section 1.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "deform/field.h"

namespace guidesim::deform {
namespace {

// Composite Simpson over [a, b] with n (even) intervals.
double Simpson(const std::function<double(double)>& f, double a, double b, int n = 4000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

Shape Sphere(double R) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = R;
  return s;
}

TEST(DeformField, CoresAreTheShapesShrunkByTheThickness) {
  Core c;
  ASSERT_TRUE(CoreOf(Sphere(0.2), 0.05, &c));
  EXPECT_EQ(c.kind, Core::Kind::kBall);
  EXPECT_DOUBLE_EQ(c.radius, 0.15);
  ASSERT_TRUE(CoreOf(Sphere(0.2), 0.2, &c));  // T = R: a point core
  EXPECT_EQ(c.radius, 0);
  EXPECT_FALSE(CoreOf(Sphere(0.2), 0.21, &c));
  EXPECT_FALSE(CoreOf(Sphere(0.2), 0, &c));
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size = Vec3(0.4, 0.2, 0.6);
  ASSERT_TRUE(CoreOf(box, 0.05, &c));
  EXPECT_TRUE(c.half_size.isApprox(Vec3(0.15, 0.05, 0.25)));
  EXPECT_FALSE(CoreOf(box, 0.11, &c));  // past the smallest half-size
  Shape cyl;
  cyl.kind = ShapeKind::kCylinder;
  cyl.radius = 0.3;
  cyl.length = 0.2;
  ASSERT_TRUE(CoreOf(cyl, 0.05, &c));
  EXPECT_DOUBLE_EQ(c.radius, 0.25);
  EXPECT_DOUBLE_EQ(c.half_length, 0.05);
  Shape plane;
  plane.kind = ShapeKind::kPlane;
  EXPECT_FALSE(CoreOf(plane, 0.05, &c));
}

// delta is T on the core, 0 on the rest surface, and distance-like in between.
TEST(DeformField, DepthIsDistanceLikeAndZeroOnTheRestSurface) {
  const double T = 0.05;
  Shape capsule;
  capsule.kind = ShapeKind::kCapsule;
  capsule.radius = 0.1;
  capsule.length = 0.4;
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size = Vec3(0.4, 0.2, 0.6);
  Shape cyl;
  cyl.kind = ShapeKind::kCylinder;
  cyl.radius = 0.3;
  cyl.length = 0.2;
  for (const Shape& s : {Sphere(0.2), capsule, box, cyl}) {
    Core c;
    ASSERT_TRUE(CoreOf(s, T, &c));
    // Rest-surface points: a core surface point pushed out by T along its outward normal.
    EXPECT_NEAR(Depth(c, T, Vec3(0, 0, 0)), T, 1e-15);  // the origin is on every core here
    const Vec3 dir = Vec3(1, 2, 3).normalized();
    // Along a ray from the origin, delta falls from T to below 0; where it crosses 0 the
    // point is at distance T from the core, and |grad delta| = 1 in the flesh.
    double lo = 0, hi = 1;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (lo + hi);
      (Depth(c, T, mid * dir) > 0 ? lo : hi) = mid;
    }
    const Vec3 on_surface = lo * dir;
    EXPECT_NEAR(CoreDistance(c, on_surface), T, 1e-12);
    const Vec3 in_flesh = (lo - 0.3 * T) * dir;
    const double e = 1e-6;
    const Vec3 grad((Depth(c, T, in_flesh + Vec3(e, 0, 0)) - Depth(c, T, in_flesh - Vec3(e, 0, 0))) / (2 * e),
                    (Depth(c, T, in_flesh + Vec3(0, e, 0)) - Depth(c, T, in_flesh - Vec3(0, e, 0))) / (2 * e),
                    (Depth(c, T, in_flesh + Vec3(0, 0, e)) - Depth(c, T, in_flesh - Vec3(0, 0, e))) / (2 * e));
    EXPECT_NEAR(grad.norm(), 1, 1e-6);
  }
  // The rest surface of a deformable box is the box with edges rounded by T: its face
  // centres and the corner point along the diagonal.
  Core c;
  ASSERT_TRUE(CoreOf(box, T, &c));
  EXPECT_NEAR(Depth(c, T, Vec3(0.2, 0, 0)), 0, 1e-15);
  EXPECT_NEAR(Depth(c, T, c.half_size + T * Vec3(1, 1, 1).normalized()), 0, 1e-15);
  EXPECT_LT(Depth(c, T, Vec3(0.2, 0.1, 0.3)), 0);  // the box's sharp corner is outside
}

// F = integral of k delta over the flat patch: the closed form pi k d^2 (R - 2d/3), exact
// for any d < T; the patch radius a = sqrt(2Rd - d^2); K = dF/dd; U = integral of F.
TEST(DeformField, SphereOnAPlaneMatchesItsClosedForms) {
  const double R = 0.2, T = 0.1, k = 1e6;
  Core c;
  ASSERT_TRUE(CoreOf(Sphere(R), T, &c));
  for (const double d : {0.001, 0.01, 0.05, 0.099}) {
    const double h = R - d;  // the centre's height over the plane y = 0
    const double a = SpherePlaneContactRadius(R, d);
    EXPECT_NEAR(Depth(c, T, Vec3(a, -h, 0)), 0, 1e-12) << d;  // the patch's rim
    EXPECT_GT(Depth(c, T, Vec3(0.99 * a, -h, 0)), 0) << d;
    const double F = Simpson([&](double rho) {
      return k * std::max(0.0, Depth(c, T, Vec3(rho, -h, 0))) * 2 * kPi * rho;
    }, 0, a);
    EXPECT_NEAR(F, SpherePlaneForce(k, R, d), 1e-9 * SpherePlaneForce(k, R, d)) << d;
    const double e = 1e-7;
    EXPECT_NEAR((SpherePlaneForce(k, R, d + e) - SpherePlaneForce(k, R, d - e)) / (2 * e),
                SpherePlaneStiffness(k, R, d), 1e-6 * SpherePlaneStiffness(k, R, d));
    EXPECT_NEAR(Simpson([&](double x) { return SpherePlaneForce(k, R, x); }, 0, d, 200),
                SpherePlaneEnergy(k, R, d), 1e-12 * SpherePlaneEnergy(k, R, d) + 1e-15);
  }
}

// Gascuel's C1 bulge: its six defining values and its integral w^2 h'(0)/48 + M w/2.
TEST(DeformField, BulgeHasItsDefiningValues) {
  const double w = 0.0179, M = 0.00367;  // the research note's resting ball
  const double e = 1e-9;
  auto dh = [&](double r) { return (Bulge(r + e, w, M) - Bulge(r - e, w, M)) / (2 * e); };
  EXPECT_EQ(Bulge(0, w, M), 0);
  EXPECT_NEAR((Bulge(e, w, M) - Bulge(0, w, M)) / e, 1, 1e-6);   // h'(0) = 1
  EXPECT_NEAR(Bulge(0.5 * w, w, M), M, 1e-15);
  EXPECT_NEAR(dh(0.5 * w), 0, 1e-6);
  EXPECT_NEAR(Bulge(w - 1e-12, w, M), 0, 1e-15);
  EXPECT_NEAR(dh(w - 2 * e), 0, 1e-6);
  EXPECT_EQ(Bulge(2 * w, w, M), 0);
  EXPECT_NEAR(Simpson([&](double r) { return Bulge(r, w, M); }, 0, w),
              w * w / 48 + M * w / 2, 1e-12);
  // Continuous at w/2 from both branches.
  EXPECT_NEAR(Bulge(0.5 * w - 1e-12, w, M), Bulge(0.5 * w + 1e-12, w, M), 1e-12);
}

// The conditions: h <= M everywhere (one hump) exactly when M >= w h'(0)/6; with one hump
// the steepest descent is the outer branch's, min h' = -3M/w, so there is no fold (h' > -1)
// while M < w/3. (With several humps the inner cubic overshoots M, and may fall faster.)
TEST(DeformField, BulgeConditionsMatchTheShape) {
  const double w = 0.02;
  for (const double M : {0.001, 0.003, 0.0034, 0.006, 0.0066, 0.0067, 0.008}) {
    double min_slope = 1e9, max_h = 0;
    const int n = 20000;
    for (int i = 1; i < n; ++i) {
      const double r = w * i / n, e = 1e-9;
      min_slope = std::min(min_slope, (Bulge(r + e, w, M) - Bulge(r - e, w, M)) / (2 * e));
      max_h = std::max(max_h, Bulge(r, w, M));
    }
    EXPECT_EQ(BulgeHasOneHump(w, M), max_h <= M * (1 + 1e-9)) << M;
    if (BulgeHasOneHump(w, M)) {
      EXPECT_NEAR(min_slope, -3 * M / w, 1e-3) << M;
      EXPECT_EQ(BulgeHasNoFold(w, M), min_slope > -1) << M;
    } else {
      EXPECT_LE(min_slope, -3 * M / w + 1e-6) << M;
    }
  }
}

}  // namespace
}  // namespace guidesim::deform

namespace guidesim::deform {
namespace {

// The patch quadrature against the closed forms: force pi k d^2 (R - 2d/3) along the normal,
// area pi a^2, centre of pressure under the centre, no torque; a uniform approach speed v
// scales it by 1 + beta v (Hunt-Crossley); on any plane orientation.
TEST(DeformPatch, BallAtRestOnAPlaneGivesTheClosedForm) {
  const double r0 = 0.1, T = 0.1, R = 0.2, k = 1e6;
  const Vec3 n = Vec3(0.3, 1, -0.2).normalized();
  const double offset = 0.5;
  for (const double d : {0.002, 0.03, 0.09}) {
    const Vec3 centre = (offset + R - d) * n + Vec3(0.2, 0, 0.1) - Vec3(0.2, 0, 0.1).dot(n) * n;
    const PatchForce f = BallOnPlane(centre, Vec3::Zero(), Vec3::Zero(), r0, T, k, 0, n, offset);
    const double F = SpherePlaneForce(k, R, d);
    EXPECT_NEAR(f.force.dot(n), F, 1e-12 * F) << d;
    EXPECT_NEAR((f.force - f.force.dot(n) * n).norm(), 0, 1e-12 * F) << d;
    EXPECT_NEAR(f.area, kPi * std::pow(SpherePlaneContactRadius(R, d), 2), 1e-15) << d;
    EXPECT_NEAR((f.centre_of_pressure - (centre - (R - d) * n)).norm(), 0, 1e-12) << d;
    EXPECT_NEAR(f.torque.norm(), 0, 1e-12 * F * R) << d;
    EXPECT_NEAR(f.depth, d, 1e-15) << d;
    const double v = 0.4, beta = 1.5;  // approaching the plane at 0.4 m/s
    const PatchForce g = BallOnPlane(centre, -v * n, Vec3::Zero(), r0, T, k, beta, n, offset);
    EXPECT_NEAR(g.force.dot(n), F * (1 + beta * v), 1e-12 * F) << d;
  }
  // Apart: nothing.
  const PatchForce none = BallOnPlane(Vec3(0, 0.3, 0), Vec3::Zero(), Vec3::Zero(), r0, T, k, 0,
                                      Vec3::UnitY(), 0);
  EXPECT_EQ(none.force, Vec3::Zero());
  EXPECT_EQ(none.area, 0);
}

// Damping while rolling: the front half of the patch approaches, the back half recedes, so
// the pressure shifts forward and resists the rolling (the research note's rolling
// resistance): the torque opposes the spin, and the centre of pressure moves ahead.
TEST(DeformPatch, DampedRollingShiftsThePressureForward) {
  const double r0 = 0.1, T = 0.1, R = 0.2, k = 1e6, beta = 2, d = 0.01;
  const Vec3 centre(0, R - d, 0);
  const double vx = 1.0;
  const Vec3 w(0, 0, -vx / (R - d));  // rolling to +x about the core-to-floor radius
  const PatchForce f = BallOnPlane(centre, Vec3(vx, 0, 0), w, r0, T, k, beta, Vec3::UnitY(), 0);
  EXPECT_GT(f.centre_of_pressure.x(), 1e-5);
  EXPECT_GT(f.torque.z(), 0);  // against the spin (w.z < 0)
  // Without damping, rolling changes nothing.
  const PatchForce g = BallOnPlane(centre, Vec3(vx, 0, 0), w, r0, T, k, 0, Vec3::UnitY(), 0);
  EXPECT_NEAR(g.force.y(), SpherePlaneForce(k, R, d), 1e-12 * g.force.y());
  EXPECT_NEAR(g.centre_of_pressure.x(), 0, 1e-12);
}

}  // namespace
}  // namespace guidesim::deform
