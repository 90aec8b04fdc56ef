// The deformable contact quadrature (lib/deform/contact.cpp, PairPatch) against the closed forms
// of shared/research/implicit-model.md, section 1 (ball, capsule, box and cylinder cores on a
// plane), the research note's box-edge case (section 3), Hunt-Crossley damping, deformable
// pairs (equal pressures on S, action = reaction, symmetry) and degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "deform/contact.h"
#include "deform/quadrature_probe.h"
#include "deform/builders.h"

namespace guidesim::deform {
namespace {

using namespace guidesim::deform::test;

Patch OnPieces(const Flesh& a, const Motion& ma, const std::vector<SurfacePiece>& pieces,
               const Vec3& hint, const Motion& mb = Motion()) {
  Partner p;
  p.pieces = &pieces;
  p.motion = mb;
  return PairPatch(a, ma, p, hint);
}

Patch WithFlesh(const Flesh& a, const Motion& ma, const Flesh& b, const Motion& mb,
                const Vec3& hint) {
  Partner p;
  p.flesh = &b;
  p.motion = mb;
  return PairPatch(a, ma, p, hint);
}

double Rel(double got, double want) { return std::abs(got - want) / std::abs(want); }

bool AllFinite(const Patch& p) {
  return p.force.allFinite() && p.torque_a.allFinite() && p.torque_b.allFinite() &&
         p.normal.allFinite() && std::isfinite(p.normal_force) && std::isfinite(p.area) &&
         p.centre_of_pressure.allFinite() && std::isfinite(p.depth_a) &&
         std::isfinite(p.depth_b) && std::isfinite(p.stiffness);
}

// Composite Simpson over [a, b] with n (even) intervals.
double Simpson(const std::function<double(double)>& f, double a, double b, int n = 2000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

// I1 = int_0^a (T - sqrt(h^2 + e^2)) de, a = sqrt(T^2 - h^2): the edge strip's integral.
double EdgeStrip(double T, double h) {
  const double a = std::sqrt(T * T - h * h);
  return 0.5 * a * T - 0.5 * h * h * std::log((a + T) / h);
}

constexpr double kR = 0.2, kT = 0.1, kK = 1e5;

TEST(DeformContact, BallOnAPlaneMatchesTheClosedForms) {
  // A tilted plane through an arbitrary point, the ball off the origin.
  const Vec3 n = Vec3(0.2, 1, -0.3).normalized();
  const Vec3 foot(0.3, -0.1, 0.7);
  const std::vector<SurfacePiece> floor = {Plane(n, n.dot(foot))};
  for (double ratio : {0.02, 0.1, 0.18, 0.45}) {
    const double d = ratio * kR;
    ASSERT_LT(d, kT);
    const Flesh ball = Ball(kR, kT, kK);
    const Motion m = At(foot + (kR - d) * n);
    const Patch p = OnPieces(ball, m, floor, n);
    SCOPED_TRACE(ratio);
    ASSERT_TRUE(p.touching);
    EXPECT_LT(Rel(p.normal_force, SpherePlaneForce(kK, kR, d)), 1e-12);
    EXPECT_LT(Rel(p.area, kPi * (2 * kR * d - d * d)), 1e-12);
    EXPECT_LT((p.centre_of_pressure - foot).norm(), 1e-12 * kR);
    EXPECT_LT((p.normal - n).norm(), 1e-12);
    EXPECT_LT((p.force - p.normal_force * n).norm(), 1e-12 * p.normal_force);
    EXPECT_LT(p.torque_a.norm(), 1e-12 * p.normal_force * kR);
    EXPECT_LT(Rel(p.depth_a, d), 1e-12);
    EXPECT_EQ(p.depth_b, 0);
    EXPECT_LT(Rel(p.stiffness, SpherePlaneStiffness(kK, kR, d)), 1e-12);
  }
}

TEST(DeformContact, BallOnABigPolygonIsThePlane) {
  const std::vector<SurfacePiece> box = BoxFaces(Vec3(0, -0.5, 0), Vec3(1, 0.5, 1));
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  const Flesh ball = Ball(kR, kT, kK);
  const Motion m = At(Vec3(0.1, kR - 0.02, -0.2));
  const Patch on_box = OnPieces(ball, m, box, Vec3::UnitY());
  const Patch on_plane = OnPieces(ball, m, floor, Vec3::UnitY());
  ASSERT_TRUE(on_box.touching);
  EXPECT_LT(Rel(on_box.normal_force, on_plane.normal_force), 1e-14);
  EXPECT_LT(Rel(on_box.normal_force, SpherePlaneForce(kK, kR, 0.02)), 1e-12);
  EXPECT_LT((on_box.centre_of_pressure - on_plane.centre_of_pressure).norm(), 1e-14);
  EXPECT_LT(Rel(on_box.stiffness, on_plane.stiffness), 1e-14);
}

TEST(DeformContact, BallOverABoxEdgeAt45DegreesPushesAlongTheBisector) {
  // The box [-0.5, 0.5]^3; its edge x = y = 0.5. The ball's centre on the bisector.
  const std::vector<SurfacePiece> box = BoxFaces(Vec3::Zero(), Vec3(0.5, 0.5, 0.5));
  const Vec3 bis = Vec3(1, 1, 0).normalized();
  const Vec3 edge(0.5, 0.5, 0.1);
  const double d = 0.04;  // compression of the edge point
  const Flesh ball = Ball(kR, kT, kK);
  const Motion m = At(edge + (kR - d) * bis);
  const Patch p = OnPieces(ball, m, box, bis);
  ASSERT_TRUE(p.touching);
  const double angle = std::atan2(p.normal.cross(bis).norm(), p.normal.dot(bis));
  EXPECT_LT(angle, 1e-9) << angle;
  // Each face's sliver: the plane's patch at that face's height h = (R - d)/sqrt(2) - r0,
  // cut at the edge: the integral over x <= 0.5 of k delta on the face, by Simpson (the foot
  // is at distance s = (R - d)/sqrt(2) beyond the edge line).
  const double H = (kR - d) / std::sqrt(2.0);  // centre's height over each face
  const double s = H;                          // the foot's distance past the edge
  const double a = std::sqrt(kR * kR - H * H);
  // Over the face: points at distance x >= s from the foot along the face normal of the edge,
  // |y| <= sqrt(a^2 - x^2): F_face = k int_s^a int (R - sqrt(H^2 + x^2 + y^2)) dy dx.
  const double face = Simpson(
      [&](double x) {
        const double ymax = std::sqrt(std::max(0.0, a * a - x * x));
        return Simpson([&](double y) { return kR - std::sqrt(H * H + x * x + y * y); }, -ymax,
                       ymax, 400);
      },
      s, a, 400);
  const double want = kK * face * std::sqrt(2.0);  // two faces at 45 degrees
  EXPECT_LT(Rel(p.normal_force, want), 2e-5) << p.normal_force << " vs " << want;
}

TEST(DeformContact, CapsuleLyingOnAPlaneMatchesTheClosedForm) {
  const double hl = 0.15;
  // The capsule's axis (body Y) turned onto world X.
  const Mat3 rot = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  for (double d : {0.004, 0.02, 0.06, 0.09}) {
    const Flesh cap = Capsule(kR, hl, kT, kK);
    const Patch p = OnPieces(cap, At(Vec3(0.2, kR - d, 0.1), rot), floor, Vec3::UnitY());
    const double h = kR - d, a = std::sqrt(kR * kR - h * h);
    const double want = SpherePlaneForce(kK, kR, d) +
                        kK * 2 * hl * (a * kR - h * h * std::log((a + kR) / h));
    SCOPED_TRACE(d);
    ASSERT_TRUE(p.touching);
    EXPECT_LT(Rel(p.normal_force, want), 2e-6) << Rel(p.normal_force, want);
    EXPECT_LT(Rel(p.area, kPi * a * a + 2 * hl * 2 * a), 1e-12);
    EXPECT_LT((p.centre_of_pressure - Vec3(0.2, 0, 0.1)).norm(), 1e-12);
    EXPECT_LT(p.torque_a.norm(), 1e-12 * p.normal_force * kR);
    // K = dF/dd: the ball's plus 2 hl k d/dd [a R - h^2 ln((a+R)/h)] = 2 hl k 2 h ln((a+R)/h).
    const double K = SpherePlaneStiffness(kK, kR, d) +
                     kK * 2 * hl * 2 * h * std::log((a + kR) / h);
    EXPECT_LT(Rel(p.stiffness, K), 2e-6) << Rel(p.stiffness, K);
  }
}

TEST(DeformContact, BoxFaceDownOnAPlaneMatchesTheClosedForm) {
  // The core's face W x L, flesh T; the face at h = T - d over the plane. delta is d over the
  // rectangle, T - sqrt(h^2 + e^2) over the 4 edge strips, T - sqrt(h^2 + r^2) over the 4
  // quarter discs of the corners:
  //   F = k [d W L + 2 (W + L) I1 + pi d^2 (T - 2d/3)],  I1 = a T/2 - (h^2/2) ln((a + T)/h)
  //   K = k [W L + 2 (W + L) h ln((a + T)/h) + 2 pi d (T - d)],  a = sqrt(T^2 - h^2).
  const Vec3 half(0.3, 0.2, 0.15);  // core: W = 0.6 (x), L = 0.3 (z)
  const double W = 2 * half.x(), L = 2 * half.z();
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  for (double d : {0.002, 0.02, 0.05, 0.09}) {
    const double h = kT - d, a = std::sqrt(kT * kT - h * h);
    const double F = kK * (d * W * L + 2 * (W + L) * EdgeStrip(kT, h) +
                           kPi * d * d * (kT - 2 * d / 3));
    const double K = kK * (W * L + 2 * (W + L) * h * std::log((a + kT) / h) +
                           2 * kPi * d * (kT - d));
    const Patch p = OnPieces(BoxFlesh(half, kT, kK), At(Vec3(1, half.y() + h, 2)), floor,
                             Vec3::UnitY());
    SCOPED_TRACE(d);
    ASSERT_TRUE(p.touching);
    // Reached: F 2e-12 .. 2e-5, area 1e-14, K 2e-13 .. 8.5e-4 (the worst at d = 0.9 T).
    EXPECT_LT(Rel(p.normal_force, F), 5e-5) << Rel(p.normal_force, F);
    EXPECT_LT(Rel(p.area, W * L + 2 * (W + L) * a + kPi * a * a), 1e-12);
    EXPECT_LT(Rel(p.stiffness, K), 1.5e-3) << Rel(p.stiffness, K);
    EXPECT_LT((p.centre_of_pressure - Vec3(1, 0, 2)).norm(), 1e-9);
    EXPECT_LT(Rel(p.depth_a, d), 1e-12);
    EXPECT_LT(p.torque_a.norm(), 1e-9 * p.normal_force);
  }
}

TEST(DeformContact, CylinderCoreUprightOnAPlaneMatchesTheClosedForm) {
  // The core's base disc (radius rc) at h = T - d over the plane: delta = d on the disc and
  // T - sqrt(h^2 + e^2) at e past its rim:
  //   F = k [pi rc^2 d + 2 pi rc I1 + pi d^2 (T - 2d/3)].
  const double rc = 0.25, hl = 0.3;
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  for (double d : {0.005, 0.03, 0.08}) {
    const double h = kT - d;
    const double F = kK * (kPi * rc * rc * d + 2 * kPi * rc * EdgeStrip(kT, h) +
                           kPi * d * d * (kT - 2 * d / 3));
    const Patch p = OnPieces(CylinderFlesh(rc, hl, kT, kK), At(Vec3(0, hl + h, 0)), floor,
                             Vec3::UnitY());
    SCOPED_TRACE(d);
    ASSERT_TRUE(p.touching);
    EXPECT_LT(Rel(p.normal_force, F), 1e-3) << Rel(p.normal_force, F);
  }
}

TEST(DeformContact, WheelOnItsSideMatchesA2DReference) {
  // A cylinder core lying on its side (axis along world Z): beside the core the strip of a
  // capsule, past its ends the rim, integrated here by 2-D Simpson of k delta over the plane.
  const double rc = 0.25, hl = 0.1, d = 0.03;
  const Mat3 rot = Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();
  const Flesh wheel = CylinderFlesh(rc, hl, kT, kK);
  const double H = rc + kT - d;  // axis height
  const Motion m = At(Vec3(0, H, 0), rot);
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  const Patch p = OnPieces(wheel, m, floor, Vec3::UnitY());
  const double xmax = std::sqrt((rc + kT) * (rc + kT) - H * H);
  const double zmax = hl + kT;
  const double want = kK * Simpson(
      [&](double x) {
        return Simpson(
            [&](double z) {
              return std::max(0.0, kT - CoreDistance(wheel.core, m.ToBody(Vec3(x, 0, z))));
            },
            -zmax, zmax, 1200);
      },
      -xmax, xmax, 1200);
  ASSERT_TRUE(p.touching);
  EXPECT_LT(Rel(p.normal_force, want), 1e-3) << p.normal_force << " vs " << want;
}

TEST(DeformContact, TiltedCoresOnAPlaneMatchA2DReference) {
  // General poses (every kink plane oblique to the floor): the force against 2-D Simpson of
  // k delta over the floor.
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  const Mat3 tilt = (Eigen::AngleAxisd(0.3, Vec3::UnitX()) * Eigen::AngleAxisd(0.5, Vec3::UnitZ()))
                        .toRotationMatrix();
  const Flesh shapes[] = {BoxFlesh(Vec3(0.2, 0.1, 0.15), kT, kK), Capsule(kR, 0.15, kT, kK),
                          CylinderFlesh(0.2, 0.1, kT, kK)};
  for (const Flesh& f : shapes) {
    // Place the body so that its core's lowest point is 0.05 over the floor.
    Motion m = At(Vec3(0.1, 0, -0.2), tilt);
    const Core& c = f.core;
    double lowest = 1e9;
    if (c.kind == Core::Kind::kBox) {
      for (int i = 0; i < 8; ++i) {
        const Vec3 corner((i & 1 ? 1 : -1) * c.half_size.x(), (i & 2 ? 1 : -1) * c.half_size.y(),
                          (i & 4 ? 1 : -1) * c.half_size.z());
        lowest = std::min(lowest, m.ToWorld(corner).y());
      }
    } else {
      const Vec3 axis = tilt.col(1);
      const double spread = c.kind == Core::Kind::kCapsule ? 0 : std::sqrt(1 - axis.y() * axis.y());
      const double round = c.kind == Core::Kind::kCapsule ? c.radius : 0;
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const double y = m.ToWorld(Vec3(0, sgn * c.half_length, 0)).y();
        lowest = std::min(lowest, y - round - c.radius * spread * (c.kind == Core::Kind::kCylinder));
      }
    }
    m = At(Vec3(0.1, 0.05 - lowest, -0.2), tilt);
    const Patch p = OnPieces(f, m, floor, Vec3::UnitY());
    const double reach = 0.6;
    const double want = kK * Simpson(
        [&](double x) {
          return Simpson(
              [&](double z) {
                return std::max(0.0, kT - CoreDistance(f.core, m.ToBody(Vec3(x, 0, z))));
              },
              m.origin.z() - reach, m.origin.z() + reach, 1600);
        },
        m.origin.x() - reach, m.origin.x() + reach, 1600);
    SCOPED_TRACE(static_cast<int>(f.core.kind));
    ASSERT_TRUE(p.touching);
    EXPECT_LT(Rel(p.normal_force, want), 2e-4) << p.normal_force << " vs " << want;
  }
}

TEST(DeformContact, AFloorOfTrianglesIsThePlane) {
  // Two triangles whose shared edge runs through the patch, and a fan of 6 around it.
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  auto tri = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    SurfacePiece s;
    s.kind = SurfacePiece::Kind::kPolygon;
    s.normal = Vec3::UnitY();
    s.offset = 0;
    s.polygon = {a, b, c};  // counter-clockwise seen from +y
    return s;
  };
  std::vector<SurfacePiece> two = {tri(Vec3(-1, 0, -1), Vec3(1, 0, 1), Vec3(1, 0, -1)),
                                   tri(Vec3(-1, 0, -1), Vec3(-1, 0, 1), Vec3(1, 0, 1))};
  std::vector<SurfacePiece> fan;
  const Vec3 hub(0.03, 0, -0.01);
  for (int i = 0; i < 6; ++i) {
    const double a0 = 2 * kPi * i / 6, a1 = 2 * kPi * (i + 1) / 6;
    fan.push_back(tri(hub, hub + Vec3(std::cos(a0), 0, -std::sin(a0)),
                      hub + Vec3(std::cos(a1), 0, -std::sin(a1))));
  }
  for (const Flesh& f : {Ball(kR, kT, kK), BoxFlesh(Vec3(0.1, 0.1, 0.05), kT, kK)}) {
    const Motion m = At(Vec3(0.01, (f.core.kind == Core::Kind::kBall ? kR : 0.1 + kT) - 0.03, 0));
    const Patch ref = OnPieces(f, m, floor, Vec3::UnitY());
    for (const auto* pieces : {&two, &fan}) {
      const Patch p = OnPieces(f, m, *pieces, Vec3::UnitY());
      ASSERT_TRUE(p.touching);
      EXPECT_LT(Rel(p.normal_force, ref.normal_force), 1e-5) << Rel(p.normal_force, ref.normal_force);
      EXPECT_LT(Rel(p.area, ref.area), 1e-8) << Rel(p.area, ref.area);
      EXPECT_LT((p.centre_of_pressure - ref.centre_of_pressure).norm(), 1e-6)
          << (p.centre_of_pressure - ref.centre_of_pressure).norm();
    }
  }
}

TEST(DeformContact, HuntCrossleyScalesTheStaticForceAndVanishesWhenReceding) {
  const double beta = 0.8, d = 0.02;
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  const Flesh ball = Ball(kR, kT, kK, beta);
  Motion m = At(Vec3(0, kR - d, 0));
  const double F0 = SpherePlaneForce(kK, kR, d);
  m.v = Vec3(0.3, -0.5, 0.1);  // approaching at 0.5 m/s (the tangential part does not count)
  Patch p = OnPieces(ball, m, floor, Vec3::UnitY());
  EXPECT_LT(Rel(p.normal_force, F0 * (1 + beta * 0.5)), 1e-12);
  m.v = Vec3(0, 0.6, 0);  // receding: 1 - 0.48
  p = OnPieces(ball, m, floor, Vec3::UnitY());
  EXPECT_LT(Rel(p.normal_force, F0 * (1 - beta * 0.6)), 1e-12);
  m.v = Vec3(0, 2, 0);  // receding fast: no pull
  p = OnPieces(ball, m, floor, Vec3::UnitY());
  EXPECT_TRUE(p.touching);
  EXPECT_EQ(p.normal_force, 0);
  EXPECT_EQ(p.force, Vec3::Zero());
  EXPECT_EQ(p.normal, Vec3::UnitY());
  EXPECT_LT((p.centre_of_pressure - Vec3::Zero()).norm(), 1e-12);  // the deepest point
  EXPECT_TRUE(AllFinite(p));
  // A moving floor counts as much as a moving ball.
  Motion floor_motion;
  floor_motion.v = Vec3(0, 0.5, 0);
  m.v = Vec3::Zero();
  p = OnPieces(ball, m, floor, Vec3::UnitY(), floor_motion);
  EXPECT_LT(Rel(p.normal_force, F0 * (1 + beta * 0.5)), 1e-12);
}

TEST(DeformContact, ASpinningSlidingBallsTorqueMatchesAReference) {
  // Damping, a velocity and a spin: the pressure is uneven, so there is a torque and the centre
  // of pressure moves.
  const double beta = 1.5, d = 0.03;
  const Vec3 n = Vec3(0.1, 1, 0.2).normalized();
  const std::vector<SurfacePiece> floor = {Plane(n, 0.05)};
  Motion m = At(Vec3(0.2, 0, 0.1));
  m.origin += (0.05 + kR - d - n.dot(m.origin)) * n;
  m.com = m.origin;
  m.v = Vec3(0.4, -0.3, 0.2);
  m.w = Vec3(2, -1, 3);
  const Patch p = OnPieces(Ball(kR, kT, kK, beta), m, floor, n);
  // The reference: Simpson in polar coordinates about the foot (a smooth integrand here).
  const Vec3 foot = m.origin - (kR - d) * n;
  const Vec3 t1 = n.cross(Vec3::UnitX()).normalized(), t2 = n.cross(t1);
  const double a = std::sqrt(2 * kR * d - d * d), H = kR - d;
  Vec3 F = Vec3::Zero(), tau = Vec3::Zero();
  auto pressure = [&](const Vec3& P) {
    const double delta = kR - (P - m.origin).norm();
    const double vn = -(m.VelocityAt(P)).dot(n);
    return kK * std::max(0.0, delta) * std::max(0.0, 1 + beta * vn);
  };
  const int N = 400;
  for (int i = 0; i <= N; ++i) {
    const double rho = a * i / N;
    const double wr = (i == 0 || i == N ? 1 : (i % 2 ? 4 : 2)) * a / N / 3;
    for (int j = 0; j < N; ++j) {
      const double th = 2 * kPi * j / N;
      const Vec3 P = foot + rho * (std::cos(th) * t1 + std::sin(th) * t2);
      const Vec3 f = pressure(P) * rho * wr * (2 * kPi / N) * n;
      F += f;
      tau += (P - m.com).cross(f);
    }
  }
  (void)H;
  ASSERT_TRUE(p.touching);
  EXPECT_LT((p.force - F).norm(), 1e-9 * F.norm()) << (p.force - F).norm() / F.norm();
  EXPECT_LT((p.torque_a - tau).norm(), 1e-9 * F.norm() * kR)
      << (p.torque_a - tau).norm() / (F.norm() * kR);
  EXPECT_GT(tau.norm(), 1e-3 * F.norm() * kR);  // the case has a torque
  // field.h's BallOnPlane agrees on the force.
  const PatchForce ref = BallOnPlane(m.origin, m.v, m.w, kR - kT, kT, kK, beta, n, 0.05);
  EXPECT_LT((p.force - ref.force).norm(), 1e-12 * ref.force.norm());
  // b's torque about its own centre of mass: -force at the same points.
  Motion floor_motion;
  floor_motion.com = Vec3(1, -2, 3);
  const Patch q = OnPieces(Ball(kR, kT, kK, beta), m, floor, n, floor_motion);
  const Vec3 balance = q.torque_a + q.torque_b + (m.com - floor_motion.com).cross(q.force);
  EXPECT_LT(balance.norm(), 1e-12 * q.force.norm());
}

TEST(DeformContact, TwoEqualBallsPressOnTheirBisectingPlane) {
  // Equal k: S is the bisecting plane, each ball's delta there is a ball on a plane at
  // d = R - D/2.
  for (double d : {0.004, 0.02, 0.05, 0.09}) {
    const Vec3 xa(0.1, 0.3 + kR - d, -0.2), xb(0.1, 0.3 - (kR - d), -0.2);
    const Flesh f = Ball(kR, kT, kK);
    const Patch p = WithFlesh(f, At(xa), f, At(xb), Vec3::UnitY());
    SCOPED_TRACE(d);
    ASSERT_TRUE(p.touching);
    EXPECT_LT(Rel(p.normal_force, SpherePlaneForce(kK, kR, d)), 1e-12)
        << Rel(p.normal_force, SpherePlaneForce(kK, kR, d));
    EXPECT_LT(Rel(p.area, kPi * (2 * kR * d - d * d)), 1e-12);
    EXPECT_LT((p.normal - Vec3::UnitY()).norm(), 1e-12);
    EXPECT_LT((p.centre_of_pressure - Vec3(0.1, 0.3, -0.2)).norm(), 1e-9);
    EXPECT_LT(Rel(p.depth_a, d), 1e-9);
    EXPECT_LT(Rel(p.depth_b, d), 1e-9);
    // Springs in series: half the ball-on-plane stiffness per unit of the pair's approach.
    EXPECT_LT(Rel(p.stiffness, 0.5 * SpherePlaneStiffness(kK, kR, d)), 1e-12)
        << Rel(p.stiffness, 0.5 * SpherePlaneStiffness(kK, kR, d));
  }
}

TEST(DeformContact, UnequalBallsHaveEqualPressuresOnSAndActionEqualsReaction) {
  const double Ra = 0.2, Rb = 0.3, ka = kK, kb = 4 * kK;
  const Flesh fa = Ball(Ra, 0.1, ka, 0.5), fb = Ball(Rb, 0.12, kb, 2.0);
  const double overlap = 0.02;
  const Vec3 dir = Vec3(0.3, 1, 0.2).normalized();
  Motion ma = At(Vec3(0.5, 1, 0) + (Ra + Rb - overlap) * dir), mb = At(Vec3(0.5, 1, 0));
  ma.com = ma.origin + Vec3(0.01, 0, 0);  // a centre of mass off the core's centre
  ma.v = -0.1 * dir + Vec3(0.05, 0, 0);
  ma.w = Vec3(0, 0, 3);
  mb.w = Vec3(1, 0, 0);
  std::vector<PatchSample> samples;
  RecordPatchSamples(&samples);
  const Patch p = WithFlesh(fa, ma, fb, mb, dir);
  RecordPatchSamples(nullptr);
  ASSERT_TRUE(p.touching);
  ASSERT_GE(samples.size(), 100u);
  double worst = 0;
  for (const PatchSample& s : samples)
    worst = std::max(worst, std::abs(ka * s.depth_a - kb * s.depth_b) / (ka * fa.thickness));
  EXPECT_LT(worst, 1e-9);
  // b's force is -force at the same points: its torque about its centre plus a's balance.
  const Vec3 balance = p.torque_a + p.torque_b + (ma.com - mb.com).cross(p.force);
  EXPECT_LT(balance.norm(), 1e-12 * p.force.norm() * (Ra + Rb));
  // Small compression: F ~ pi k* R* overlap^2 (the note: 3-3.5 % high at this size).
  const double kstar = ka * kb / (ka + kb), Rstar = Ra * Rb / (Ra + Rb);
  const Patch still = WithFlesh(Ball(Ra, 0.1, ka), At(ma.origin), Ball(Rb, 0.12, kb),
                                At(mb.origin), dir);
  EXPECT_NEAR(still.normal_force / (kPi * kstar * Rstar * overlap * overlap), 1.0, 0.06);
  EXPECT_LT((still.normal - dir).norm(), 1e-9);
  // Swapping a and b flips the force.
  const Patch swapped = WithFlesh(Ball(Rb, 0.12, kb), At(mb.origin), Ball(Ra, 0.1, ka),
                                  At(ma.origin), -dir);
  EXPECT_LT((swapped.force + still.force).norm(), 1e-9 * still.force.norm());
  EXPECT_LT((swapped.centre_of_pressure - still.centre_of_pressure).norm(), 1e-9);
}

TEST(DeformContact, RigidCurvedPartnersTendToThePlane) {
  const double d = 0.02;
  const Flesh ball = Ball(kR, kT, kK);
  const Motion m = At(Vec3(0, kR - d, 0));
  const double F = SpherePlaneForce(kK, kR, d);
  // A big sphere whose top is at y = 0.
  SurfacePiece sphere;
  sphere.kind = SurfacePiece::Kind::kSphere;
  sphere.radius = 100;
  sphere.centre = Vec3(0, -100, 0);
  Patch p = OnPieces(ball, m, {sphere}, Vec3::UnitY());
  ASSERT_TRUE(p.touching);
  EXPECT_LT(Rel(p.normal_force, F), 5e-3) << Rel(p.normal_force, F);
  EXPECT_LT((p.normal - Vec3::UnitY()).norm(), 1e-9);
  sphere.radius = 1e4;
  sphere.centre = Vec3(0, -1e4, 0);
  p = OnPieces(ball, m, {sphere}, Vec3::UnitY());
  EXPECT_LT(Rel(p.normal_force, F), 1e-4) << Rel(p.normal_force, F);
  // A big capsule lying along X, its top at y = 0.
  SurfacePiece capsule = sphere;
  capsule.kind = SurfacePiece::Kind::kCapsule;
  capsule.radius = 100;
  capsule.half_length = 2;
  capsule.centre = Vec3(0, -100, 0);
  capsule.rotation = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  p = OnPieces(ball, m, {capsule}, Vec3::UnitY());
  ASSERT_TRUE(p.touching);
  EXPECT_LT(Rel(p.normal_force, F), 5e-3) << Rel(p.normal_force, F);
  // An upright cylinder: its flat top is a plane.
  SurfacePiece cylinder = sphere;
  cylinder.kind = SurfacePiece::Kind::kCylinder;
  cylinder.radius = 2;
  cylinder.half_length = 1;
  cylinder.centre = Vec3(0, -1, 0);
  p = OnPieces(ball, m, {cylinder}, Vec3::UnitY());
  ASSERT_TRUE(p.touching);
  EXPECT_LT(Rel(p.normal_force, F), 1e-6) << Rel(p.normal_force, F);
  EXPECT_LT(Rel(p.area, kPi * (2 * kR * d - d * d)), 1e-6);
  EXPECT_LT(Rel(p.stiffness, SpherePlaneStiffness(kK, kR, d)), 1e-5);
  // A cylinder lying on its side (axis along Z): its top generator is y = 0.
  cylinder.radius = 100;
  cylinder.centre = Vec3(0, -100, 0);
  cylinder.rotation = Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();
  p = OnPieces(ball, m, {cylinder}, Vec3::UnitY());
  ASSERT_TRUE(p.touching);
  EXPECT_LT(Rel(p.normal_force, F), 5e-3) << Rel(p.normal_force, F);
}

TEST(DeformContact, RigidBoxAsSixPolygonsIsThePlaneForABallOnItsTopFace) {
  const std::vector<SurfacePiece> box = BoxFaces(Vec3(0, 0.25, 0), Vec3(0.5, 0.25, 0.5));
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0.5)};
  const Flesh ball = Ball(kR, kT, kK);
  const Motion m = At(Vec3(0.05, 0.5 + kR - 0.03, 0.1));
  const Patch on_box = OnPieces(ball, m, box, Vec3::UnitY());
  const Patch on_plane = OnPieces(ball, m, floor, Vec3::UnitY());
  EXPECT_LT(Rel(on_box.normal_force, on_plane.normal_force), 1e-14);
  EXPECT_LT(Rel(on_box.normal_force, SpherePlaneForce(kK, kR, 0.03)), 1e-12);
  EXPECT_LT((on_box.force - on_plane.force).norm(), 1e-12 * on_plane.normal_force);
}

TEST(DeformContact, BallNearAFaceEdgeIsCutExactly) {
  // The ball's patch (radius a) half over the top face of a box: the plane's integral over
  // x <= 0 (the face ends at x = 0), by Simpson in the test.
  const std::vector<SurfacePiece> face = {BoxFaces(Vec3(-1, -0.5, 0), Vec3(1, 0.5, 1))[3]};
  ASSERT_EQ(face[0].normal, Vec3::UnitY());
  const double d = 0.03, H = kR - d, a = std::sqrt(kR * kR - H * H);
  for (double x0 : {-0.5 * a, 0.0, 0.3 * a, 0.9 * a}) {
    const Patch p = OnPieces(Ball(kR, kT, kK), At(Vec3(x0, H, 0)), face, Vec3::UnitY());
    const double want = kK * Simpson(
        [&](double x) {
          const double u = x - x0;
          const double ymax = std::sqrt(std::max(0.0, a * a - u * u));
          return Simpson([&](double y) { return kR - std::sqrt(H * H + u * u + y * y); }, -ymax,
                         ymax, 400);
        },
        x0 - a, std::min(0.0, x0 + a), 800);
    SCOPED_TRACE(x0);
    ASSERT_TRUE(p.touching);
    EXPECT_LT(Rel(p.normal_force, want), 1e-5) << Rel(p.normal_force, want);
  }
}

TEST(DeformContact, TwoBoxesFaceToFaceAreSymmetricAndTheHalfPlaneProblem) {
  // Equal k, aligned cores: S is the mid-plane, each box a box on a plane at h = gap/2.
  const Vec3 half(0.3, 0.2, 0.15);
  const double W = 2 * half.x(), L = 2 * half.z();
  const Flesh f = BoxFlesh(half, kT, kK);
  for (double d : {0.005, 0.03, 0.08}) {
    const double h = kT - d;
    const Vec3 xb(0.4, 1.0, -0.3), xa = xb + Vec3(0, 2 * (half.y() + h), 0);
    const Patch p = WithFlesh(f, At(xa), f, At(xb), Vec3::UnitY());
    const double F = kK * (d * W * L + 2 * (W + L) * EdgeStrip(kT, h) +
                           kPi * d * d * (kT - 2 * d / 3));
    SCOPED_TRACE(d);
    ASSERT_TRUE(p.touching);
    // Reached: 0.26 % .. 0.51 % (32 equal angles about a rounded rectangle; the planar
    // pieces' cells are not done for pairs yet).
    EXPECT_LT(Rel(p.normal_force, F), 1e-2) << Rel(p.normal_force, F);
    EXPECT_LT((p.normal - Vec3::UnitY()).norm(), 1e-9);
    EXPECT_LT(std::abs(p.centre_of_pressure.y() - (xb.y() + half.y() + h)), 1e-9);
    EXPECT_LT(Rel(p.depth_a, d), 1e-9);
    EXPECT_LT(Rel(p.depth_b, d), 1e-9);
    const Vec3 balance = p.torque_a + p.torque_b + (xa - xb).cross(p.force);
    EXPECT_LT(balance.norm(), 1e-12 * p.force.norm());
    const Patch swapped = WithFlesh(f, At(xb), f, At(xa), -Vec3::UnitY());
    EXPECT_LT((swapped.force + p.force).norm(), 1e-9 * p.force.norm());
  }
}

TEST(DeformContact, DegenerateInputsGiveNoNaN) {
  const std::vector<SurfacePiece> floor = {Plane(Vec3::UnitY(), 0)};
  const Flesh ball = Ball(kR, kT, kK, 1.0);
  // No overlap.
  Patch p = OnPieces(ball, At(Vec3(0, kR + 0.01, 0)), floor, Vec3::UnitY());
  EXPECT_FALSE(p.touching);
  EXPECT_EQ(p.force, Vec3::Zero());
  EXPECT_EQ(p.normal, Vec3::UnitY());
  EXPECT_TRUE(AllFinite(p));
  // Exactly touching; grazing.
  for (double d : {0.0, 1e-12, 1e-9}) {
    p = OnPieces(ball, At(Vec3(0, kR - d, 0)), floor, Vec3::UnitY());
    EXPECT_TRUE(AllFinite(p)) << d;
    EXPECT_LE(p.normal_force, SpherePlaneForce(kK, kR, d) * (1 + 1e-3)) << d;
  }
  // Compression T: the core on the plane, and past it: S is still the plane's part inside the
  // flesh (delta = T where the plane passes through the core, whose rigid contact carries the
  // rest), so the force goes on from the closed form at d = T (edge_test.cpp checks the closed
  // form past it); a ball wholly behind the plane by more than its flesh has no S. Crushed
  // flesh keeps its depth T and its area, the plane's disc inside the rest sphere (issue 23.5).
  for (double y : {kR - kT, kR - kT - 0.01}) {
    p = OnPieces(ball, At(Vec3(0, y, 0)), floor, Vec3::UnitY());
    EXPECT_DOUBLE_EQ(p.depth_a, kT) << y;
    EXPECT_NEAR(p.area, kPi * (kR * kR - y * y), 1e-3 * kR * kR) << y;
  }
  for (double y : {kR - kT, kR - kT - 0.01, 0.0}) {
    p = OnPieces(ball, At(Vec3(0, y, 0)), floor, Vec3::UnitY());
    EXPECT_TRUE(AllFinite(p)) << y;
    EXPECT_TRUE(p.touching) << y;
    EXPECT_GE(p.normal_force, SpherePlaneForce(kK, kR, kT) * (1 - 1e-12)) << y;
    EXPECT_LE(p.depth_a, kT) << y;
  }
  p = OnPieces(ball, At(Vec3(0, -1.0, 0)), floor, Vec3::UnitY());
  EXPECT_TRUE(AllFinite(p));
  EXPECT_FALSE(p.touching);
  // A point core (R = T) resting on the plane.
  p = OnPieces(Ball(kT, kT, kK), At(Vec3(0, kT - 0.02, 0)), floor, Vec3::UnitY());
  EXPECT_TRUE(p.touching);
  EXPECT_LT(Rel(p.normal_force, SpherePlaneForce(kK, kT, 0.02)), 1e-12);
  // A zero or NaN hint, bad flesh.
  p = OnPieces(ball, At(Vec3(0, kR - 0.02, 0)), floor, Vec3::Zero());
  EXPECT_TRUE(AllFinite(p));
  EXPECT_LT(Rel(p.normal_force, SpherePlaneForce(kK, kR, 0.02)), 1e-12);
  p = OnPieces(ball, At(Vec3(0, kR - 0.02, 0)), floor, Vec3(NAN, 0, 0));
  EXPECT_TRUE(AllFinite(p));
  p = OnPieces(Ball(kR, kT, 0), At(Vec3(0, kR - 0.02, 0)), floor, Vec3::UnitY());
  EXPECT_FALSE(p.touching);
  EXPECT_TRUE(AllFinite(p));
  // No partner at all, an empty piece list, a degenerate polygon.
  Partner none;
  p = PairPatch(ball, At(Vec3(0, 0.1, 0)), none, Vec3::UnitY());
  EXPECT_FALSE(p.touching);
  p = OnPieces(ball, At(Vec3(0, 0.1, 0)), {}, Vec3::UnitY());
  EXPECT_FALSE(p.touching);
  SurfacePiece sliver;
  sliver.kind = SurfacePiece::Kind::kPolygon;
  sliver.polygon = {Vec3(0, 0, 0), Vec3(0.1, 0, 0)};
  p = OnPieces(ball, At(Vec3(0, 0.15, 0)), {sliver}, Vec3::UnitY());
  EXPECT_TRUE(AllFinite(p));
  sliver.polygon = {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.2, 0, 0)};  // zero area
  p = OnPieces(ball, At(Vec3(0, 0.15, 0)), {sliver}, Vec3::UnitY());
  EXPECT_TRUE(AllFinite(p));
  EXPECT_LT(p.normal_force, 1e-9);
  // Deformable pairs: apart, touching, cores meeting, coincident.
  const Flesh f = Ball(kR, kT, kK);
  for (double gap : {0.05, 0.0, -2 * kT, -2 * kT - 0.01, -2 * kR}) {
    const Patch q = WithFlesh(f, At(Vec3(0, 2 * kR + gap, 0)), f, At(Vec3::Zero()),
                              Vec3::UnitY());
    EXPECT_TRUE(AllFinite(q)) << gap;
    if (gap >= 0 || gap < -2 * kT) {  // apart, or the cores inside each other
      EXPECT_FALSE(q.touching) << gap;
    }
  }
  const Flesh box = BoxFlesh(Vec3(0.3, 0.2, 0.15), kT, kK);
  for (double gap : {0.01, 0.0, -1e-9, -2 * kT, -2 * kT - 0.01}) {
    const Patch q = WithFlesh(box, At(Vec3(0, 2 * (0.2 + kT) + gap, 0)), box, At(Vec3::Zero()),
                              Vec3::UnitY());
    EXPECT_TRUE(AllFinite(q)) << gap;
    if (gap >= 0 || gap < -2 * kT) {  // apart, or the cores inside each other
      EXPECT_FALSE(q.touching) << gap;
    }
  }
  // A static partner and still bodies: zero velocities everywhere.
  const std::vector<SurfacePiece> box_faces = BoxFaces(Vec3(0, -0.5, 0), Vec3(0.5, 0.5, 0.5));
  p = OnPieces(box, At(Vec3(0.45, 0.2 + kT - 0.02, 0.45)), box_faces, Vec3::UnitY());
  EXPECT_TRUE(p.touching);
  EXPECT_TRUE(AllFinite(p));
}

TEST(DeformContact, IsDeterministic) {
  const Vec3 half(0.3, 0.2, 0.15);
  const Flesh f = BoxFlesh(half, kT, kK);
  const Mat3 tilt = Eigen::AngleAxisd(0.1, Vec3(1, 0, 1).normalized()).toRotationMatrix();
  Motion ma = At(Vec3(0.05, 2 * (0.2 + kT) - 0.04, 0.02), tilt), mb = At(Vec3::Zero());
  ma.v = Vec3(0.1, -0.2, 0.3);
  ma.w = Vec3(1, 2, 3);
  const Patch p1 = WithFlesh(f, ma, f, mb, Vec3::UnitY());
  const Patch p2 = WithFlesh(f, ma, f, mb, Vec3::UnitY());
  ASSERT_TRUE(p1.touching);
  EXPECT_EQ(p1.force, p2.force);
  EXPECT_EQ(p1.torque_a, p2.torque_a);
  EXPECT_EQ(p1.centre_of_pressure, p2.centre_of_pressure);
}

}  // namespace
}  // namespace guidesim::deform
