// Inertia tensors of the primitives against the textbook formulas, and compounds through the
// parallel-axis theorem.
#include <gtest/gtest.h>

#include "sim/mass.h"

namespace guidesim {
namespace {

Shape Sphere(double r) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = r;
  return s;
}
Shape Box(double x, double y, double z) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3(x, y, z);
  return s;
}
Shape Along(ShapeKind kind, double r, double length) {
  Shape s;
  s.kind = kind;
  s.radius = r;
  s.length = length;
  return s;
}

void ExpectMatNear(const Mat3& a, const Mat3& b, double tol) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a(i, j), b(i, j), tol) << "entry " << i << "," << j;
}

TEST(Mass, SphereIsTwoFifthsMR2) {
  const MassProperties p = ShapeMassProperties(Sphere(0.3), 1000);
  const double m = 1000 * 4.0 / 3.0 * kPi * 0.027;
  EXPECT_NEAR(p.mass, m, 1e-12 * m);
  ExpectMatNear(p.inertia, Mat3::Identity() * 0.4 * m * 0.09, 1e-12);
}

TEST(Mass, BoxIsMOver12SumOfSquares) {
  const MassProperties p = ShapeMassProperties(Box(1, 2, 3), 500);
  const double m = 500 * 6.0;
  EXPECT_DOUBLE_EQ(p.mass, m);
  ExpectMatNear(p.inertia, Vec3(m / 12 * 13, m / 12 * 10, m / 12 * 5).asDiagonal(), 1e-9);
}

TEST(Mass, CylinderAlongY) {
  const double r = 0.2, h = 1.5;
  const MassProperties p = ShapeMassProperties(Along(ShapeKind::kCylinder, r, h), 800);
  const double m = 800 * kPi * r * r * h;
  EXPECT_NEAR(p.mass, m, 1e-12 * m);
  const double t = m * (3 * r * r + h * h) / 12;
  ExpectMatNear(p.inertia, Vec3(t, m * r * r / 2, t).asDiagonal(), 1e-12);
}

// A capsule is a cylinder plus a sphere cut in two: mass and axial inertia add exactly.
// The transverse inertia is checked against a numerical integration over a voxel grid.
TEST(Mass, CapsuleMatchesCylinderPlusSphereAndVoxels) {
  const double r = 0.25, L = 1.0, rho = 1000;
  const MassProperties p = ShapeMassProperties(Along(ShapeKind::kCapsule, r, L), rho);
  const MassProperties cyl = ShapeMassProperties(Along(ShapeKind::kCylinder, r, L), rho);
  const MassProperties sph = ShapeMassProperties(Sphere(r), rho);
  EXPECT_NEAR(p.mass, cyl.mass + sph.mass, 1e-9);
  EXPECT_NEAR(p.inertia(1, 1), cyl.inertia(1, 1) + sph.inertia(1, 1), 1e-9);
  // Voxel integration of Ixx = integral of (y^2 + z^2) dm over the capsule.
  const int n = 200;
  const double ext = L / 2 + r;
  const double dx = 2 * r / n, dy = 2 * ext / n, dz = 2 * r / n;
  double mass = 0, ixx = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double x = -r + (i + 0.5) * dx, y = -ext + (j + 0.5) * dy, z = -r + (k + 0.5) * dz;
        const double ay = std::max(0.0, std::abs(y) - L / 2);
        if (x * x + ay * ay + z * z > r * r) continue;
        const double dm = rho * dx * dy * dz;
        mass += dm;
        ixx += dm * (y * y + z * z);
      }
  EXPECT_NEAR(p.mass, mass, 2e-3 * mass);
  EXPECT_NEAR(p.inertia(0, 0), ixx, 2e-3 * ixx);
  EXPECT_DOUBLE_EQ(p.inertia(0, 0), p.inertia(2, 2));
}

// Two unit-density spheres at +-d on X: I_yy = 2 (2/5 m r^2 + m d^2), I_xx = 2 (2/5 m r^2).
TEST(Mass, CompoundUsesParallelAxis) {
  Shape c;
  c.kind = ShapeKind::kCompound;
  c.children.push_back({Sphere(0.1), Vec3(0.5, 0, 0), Quat::Identity()});
  c.children.push_back({Sphere(0.1), Vec3(-0.5, 0, 0), Quat::Identity()});
  const MassProperties p = ShapeMassProperties(c, 1000);
  const MassProperties one = ShapeMassProperties(Sphere(0.1), 1000);
  EXPECT_NEAR(p.mass, 2 * one.mass, 1e-12);
  EXPECT_NEAR(p.com.norm(), 0, 1e-15);
  const double i0 = one.inertia(0, 0);
  ExpectMatNear(p.inertia,
                Vec3(2 * i0, 2 * (i0 + one.mass * 0.25), 2 * (i0 + one.mass * 0.25)).asDiagonal(),
                1e-12);
}

// A box made of two half boxes, one of them rotated by 90 degrees about its long axis,
// equals the whole box; an off-centre compound has its centre of mass where the masses say.
TEST(Mass, CompoundOfHalvesEqualsWholeBox) {
  Shape c;
  c.kind = ShapeKind::kCompound;
  c.children.push_back({Box(1, 0.4, 0.4), Vec3(-0.5, 0, 0), Quat::Identity()});
  c.children.push_back(
      {Box(1, 0.4, 0.4), Vec3(0.5, 0, 0), Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()))});
  const MassProperties whole = ShapeMassProperties(Box(2, 0.4, 0.4), 700);
  const MassProperties p = ShapeMassProperties(c, 700);
  EXPECT_NEAR(p.mass, whole.mass, 1e-12);
  ExpectMatNear(p.inertia, whole.inertia, 1e-9);

  Shape d;
  d.kind = ShapeKind::kCompound;
  d.children.push_back({Box(1, 1, 1), Vec3(0, 0, 0), Quat::Identity()});
  d.children.push_back({Box(1, 1, 1), Vec3(0, 3, 0), Quat::Identity()});
  d.children.push_back({Box(1, 1, 1), Vec3(0, 3, 0), Quat::Identity()});
  const MassProperties q = ShapeMassProperties(d, 1);
  EXPECT_NEAR(q.com.y(), 2.0, 1e-12);
  // About the centre: each box 1/6 plus m d^2 with d = -2, +1, +1 for Ixx.
  EXPECT_NEAR(q.inertia(0, 0), 3.0 / 6 + 4 + 1 + 1, 1e-12);
  EXPECT_NEAR(q.inertia(1, 1), 3.0 / 6, 1e-12);
}

TEST(Mass, GivenMassScalesInertia) {
  Body b;
  b.shape = Box(1, 2, 3);
  b.mass = 3.0;
  const MassProperties p = BodyMassProperties(b);
  EXPECT_DOUBLE_EQ(p.mass, 3.0);
  EXPECT_NEAR(p.inertia(0, 0), 3.0 / 12 * 13, 1e-12);
}

}  // namespace
}  // namespace guidesim
