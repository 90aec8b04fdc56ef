// Every core kind against every rigid piece kind, in random poses (issue 23, point 1: "every
// pair kind"): a box, a cylinder, a capsule and a ball of flesh pressed, at random orientations
// and from random directions, on a rigid sphere, capsule, cylinder and box. Each pose is checked
// against a brute-force integral of k delta n over the piece's whole surface (midpoint rule in
// the surface's own coordinates: a cap's polar grid, a side's axial and angular one, a box
// face's rectangle), S being that surface's part inside the flesh (implicit-model.md, section
// 1). The edge sweeps (edge_test.cpp) press a ball's flesh on edges along planned paths; this
// one finds the poses no plan thought of, such as a box's corner on a cylinder's rim, whose
// side the quadrature missed (the fuzzer's seed_179_stiffer: the pressure did work where it
// should have stored it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "deform/builders.h"
#include "deform/contact.h"
#include "deform/field.h"
#include "sanitized.h"

namespace guidesim::deform {
namespace {

constexpr double kT = 0.02, kK = 1e5;  // the flesh: 2 cm, N/m^3
// The stated bounds. Measured over the 192 poses here: the worst |F - F_exact| / |F_exact|
// 5.0e-2 and 2.3 degrees (a capsule's core on a box), 1.0e-3 on average; over a survey
// of 960 (60 a pair) the worst was 7.1e-2 (a box's core pressed near flat on a box's face),
// the mean 1e-4 (ball) to 2.6e-3 (box on cylinder): where K is long and thin, the planar
// cells' 24 Gauss angles a turn are few (48 bring the survey's worst to 1.4e-2, at 1.7 times
// Simply Implicit's run).
constexpr double kForceTol = 0.08;  // |F - F_exact| / |F_exact|, every pose
constexpr double kMeanTol = 0.005;  // its mean over the poses
constexpr double kConeDeg = 3;      // angle between F and F_exact (degrees)

// visit(P, n, dA): world point, the surface's outward unit normal (into a), area element.
using Visit = std::function<void(const Vec3&, const Vec3&, double)>;

// The piece's surface at spacing about h, only where it may be within `reach` of `near`.
void SampleSurface(const SurfacePiece& s, double h, const Vec3& near, double reach,
                   const Visit& visit) {
  const Mat3& R = s.rotation;
  auto emit = [&](const Vec3& local, const Vec3& n_local, double dA) {
    const Vec3 P = s.centre + R * local;
    if ((P - near).squaredNorm() > reach * reach) return;
    visit(P, R * n_local, dA);
  };
  const double r = s.radius, L = s.half_length;
  auto disk = [&](double y, double sign) {
    const int nr = std::max(8, static_cast<int>(std::ceil(r / h)));
    for (int i = 0; i < nr; ++i) {
      const double rho = r * (i + 0.5) / nr;
      const int nt = std::max(16, static_cast<int>(std::ceil(2 * kPi * rho / h)));
      for (int j = 0; j < nt; ++j) {
        const double th = 2 * kPi * (j + 0.5) / nt;
        emit(Vec3(rho * std::cos(th), y, rho * std::sin(th)), Vec3(0, sign, 0),
             (r / nr) * rho * 2 * kPi / nt);
      }
    }
  };
  auto side = [&]() {
    const int ny = std::max(8, static_cast<int>(std::ceil(2 * L / h)));
    const int nt = std::max(16, static_cast<int>(std::ceil(2 * kPi * r / h)));
    for (int i = 0; i < ny; ++i) {
      const double y = -L + 2 * L * (i + 0.5) / ny;
      for (int j = 0; j < nt; ++j) {
        const double th = 2 * kPi * (j + 0.5) / nt;
        const Vec3 n(std::cos(th), 0, std::sin(th));
        emit(r * n + Vec3(0, y, 0), n, (2 * L / ny) * (2 * kPi * r / nt));
      }
    }
  };
  // A sphere's part about (0, y0, 0) with polar angles [0, theta_max] from the pole `sign` Y.
  auto cap_sphere = [&](double y0, double sign, double theta_max) {
    const int np = std::max(8, static_cast<int>(std::ceil(r * theta_max / h)));
    for (int i = 0; i < np; ++i) {
      const double ph = theta_max * (i + 0.5) / np;
      const int nt = std::max(16, static_cast<int>(std::ceil(2 * kPi * r * std::sin(ph) / h)));
      for (int j = 0; j < nt; ++j) {
        const double th = 2 * kPi * (j + 0.5) / nt;
        const Vec3 n(std::sin(ph) * std::cos(th), sign * std::cos(ph), std::sin(ph) * std::sin(th));
        emit(Vec3(0, y0, 0) + r * n, n, r * r * std::sin(ph) * (theta_max / np) * (2 * kPi / nt));
      }
    }
  };
  switch (s.kind) {
    case SurfacePiece::Kind::kCylinder:
      disk(L, 1);
      disk(-L, -1);
      side();
      break;
    case SurfacePiece::Kind::kCapsule:
      side();
      cap_sphere(L, 1, kPi / 2);
      cap_sphere(-L, -1, kPi / 2);
      break;
    case SurfacePiece::Kind::kSphere:
      cap_sphere(0, 1, kPi);
      break;
    default:
      break;
  }
}

// A convex polygon piece (a box face) sampled on its own rectangle: corners c0..c3.
void SampleRect(const SurfacePiece& s, double h, const Visit& visit) {
  const Vec3 o = s.polygon[0], u = s.polygon[1] - o, v = s.polygon[3] - o;
  const int nu = std::max(8, static_cast<int>(std::ceil(u.norm() / h)));
  const int nv = std::max(8, static_cast<int>(std::ceil(v.norm() / h)));
  const double dA = u.norm() * v.norm() / (nu * nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) visit(o + (i + 0.5) / nu * u + (j + 0.5) / nv * v, s.normal, dA);
}

struct Exact {
  Vec3 force{0, 0, 0};
  double depth = 0;
  Vec3 deepest{0, 0, 0};
};

Exact Integrate(const Flesh& f, const Motion& ma, const std::vector<SurfacePiece>& pieces,
                double h) {
  Exact e;
  const double reach = BoundingRadius(f) + h;
  const Visit visit = [&](const Vec3& P, const Vec3& n, double dA) {
    const double d = Depth(f.core, f.thickness, ma.ToBody(P));
    if (!(d > 0)) return;
    e.force += f.stiffness * d * dA * n;
    if (d > e.depth) {
      e.depth = d;
      e.deepest = P;
    }
  };
  for (const SurfacePiece& s : pieces) {
    if (s.kind == SurfacePiece::Kind::kPolygon) {
      SampleRect(s, h, visit);
    } else {
      SampleSurface(s, h, ma.origin, reach, visit);
    }
  }
  return e;
}

// Uniform on [-1, 1) from the generator's bits (the same numbers with every compiler and
// library: std::uniform_real_distribution is the library's own), one value per statement (a
// call's arguments are evaluated in an unspecified order: GCC and clang differ).
double Uniform(std::mt19937_64& rng) {
  return 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0;
}

Mat3 RandomRotation(std::mt19937_64& rng) {
  double c[4];
  for (double& x : c) x = Uniform(rng);
  Quat q(c[0], c[1], c[2], c[3]);
  if (q.norm() < 1e-3) q = Quat::Identity();
  return q.normalized().toRotationMatrix();
}

Vec3 RandomDirection(std::mt19937_64& rng) {
  for (;;) {
    Vec3 d;
    for (int i = 0; i < 3; ++i) d[i] = Uniform(rng);
    const double n = d.norm();
    if (n > 0.1 && n <= 1) return d / n;
  }
}

struct Kind {
  const char* name;
  Flesh flesh;
};

std::vector<Kind> Cores() {
  return {{"box", test::BoxFlesh(Vec3(0.08, 0.05, 0.06), kT, kK)},
          {"cylinder", test::CylinderFlesh(0.06, 0.05, kT, kK)},
          {"capsule", test::Capsule(0.07, 0.06, kT, kK)},
          {"ball", test::Ball(0.1, kT, kK)}};
}

struct Partner_ {
  const char* name;
  std::vector<SurfacePiece> pieces;
};

std::vector<Partner_> Partners(const Mat3& rotation) {
  std::vector<SurfacePiece> box = test::BoxFaces(Vec3::Zero(), Vec3(0.09, 0.07, 0.08));
  for (SurfacePiece& s : box) {  // turned about the origin
    for (Vec3& c : s.polygon) c = rotation * c;
    s.normal = rotation * s.normal;
    s.offset = s.normal.dot(s.polygon[0]);
  }
  return {
      {"sphere", {test::Curved(SurfacePiece::Kind::kSphere, Vec3::Zero(), 0.09, 0, rotation)}},
      {"capsule", {test::Curved(SurfacePiece::Kind::kCapsule, Vec3::Zero(), 0.07, 0.08, rotation)}},
      {"cylinder",
       {test::Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), 0.09, 0.07, rotation)}},
      {"box", box}};
}

// The hint from b into a at the deepest point: towards a's core (minus the gradient of the
// distance to it, by central differences).
Vec3 HintAt(const Flesh& f, const Motion& ma, const Vec3& P) {
  const double e = 1e-6;
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 d = Vec3::Zero();
    d[i] = e;
    g[i] = CoreDistance(f.core, ma.ToBody(P + d)) - CoreDistance(f.core, ma.ToBody(P - d));
  }
  return g.norm() > 0 ? Vec3(-g.normalized()) : Vec3(ma.origin - P).normalized();
}

TEST(DeformPairKinds, EveryCoreOnEveryPieceInRandomPoses) {
  std::mt19937_64 rng(20261225);
  // (a sanitizer build: a quarter of them; the Release stage runs them all)
  const int kPosesPerPair = guidesim::test::SanitizedShare(12, 4);
  constexpr double kFine = kT / 40, kCoarse = kT / 10;  // sample spacings (m)
  double worst_rel = 0, worst_cone = 0, sum_rel = 0;
  std::string worst_what;
  int poses = 0, missed = 0;
  for (const Kind& core : Cores()) {
    for (int pi = 0; pi < 4; ++pi) {
      for (int k = 0; k < kPosesPerPair; ++k) {
        const Mat3 rb = RandomRotation(rng);
        const Partner_ partner = Partners(rb)[static_cast<size_t>(pi)];
        const Mat3 ra = RandomRotation(rng);
        const Vec3 dir = RandomDirection(rng);
        const double target = kT * (0.15 + 0.7 * (k % 4) / 3.0);  // 0.15 T to 0.85 T
        // Bisection on the distance along dir for the deepest compression `target`.
        double lo = 0, hi = 0.32;          // past every pair's reach
        for (int it = 0; it < 15; ++it) {  // to 10 um
          const double mid = 0.5 * (lo + hi);
          const double d =
              Integrate(core.flesh, test::At(mid * dir, ra), partner.pieces, kCoarse).depth;
          if (d > target)
            lo = mid;
          else
            hi = mid;
        }
        const Motion ma = test::At(0.5 * (lo + hi) * dir, ra);
        const Exact e = Integrate(core.flesh, ma, partner.pieces, kFine);
        const std::string what =
            std::string(core.name) + " on " + partner.name + " pose " + std::to_string(k);
        SCOPED_TRACE(what);
        if (!(e.depth > 0.05 * kT) || e.depth > 0.95 * kT) continue;  // the core reached through
        Partner p;
        p.pieces = &partner.pieces;
        const Patch patch = PairPatch(core.flesh, ma, p, HintAt(core.flesh, ma, e.deepest));
        EXPECT_TRUE(patch.touching) << "no force at depth " << e.depth;
        if (!patch.touching) {
          ++missed;
          continue;
        }
        const double rel = (patch.force - e.force).norm() / e.force.norm();
        const double cone =
            std::atan2(patch.force.cross(e.force).norm(), patch.force.dot(e.force)) * 180 / kPi;
        EXPECT_LE(rel, kForceTol) << patch.force.transpose() << " vs " << e.force.transpose();
        EXPECT_LE(cone, kConeDeg);
        EXPECT_NEAR(patch.depth_a, e.depth, 0.02 * kT);
        if (rel > worst_rel) {
          worst_rel = rel;
          worst_what = what;
        }
        worst_cone = std::max(worst_cone, cone);
        sum_rel += rel;
        ++poses;
      }
    }
  }
  std::printf("%d poses: |F - F_exact| <= %.2e |F_exact| (%s), %.2e on average, cone <= %.3f deg\n",
              poses, worst_rel, worst_what.c_str(), sum_rel / std::max(poses, 1), worst_cone);
  EXPECT_EQ(missed, 0);
  EXPECT_GE(poses, 16 * kPosesPerPair * 3 / 4);
  EXPECT_LE(sum_rel / std::max(poses, 1), kMeanTol);
}

// A box resting flat on a round post, its core over the whole cap: the flesh below the core's
// face is pressed by d all over the cap, and the side's band under the rim is a whole ring of
// radial pressure, which cancels. F = k d pi R^2, straight up, wherever the box sits over the
// post (the side integrated as a graph over one plane saw half the ring: 1.7 % of F sideways
// at d = 5 mm).
TEST(DeformPairKinds, BoxRestingOnAPostIsPushedStraightUp) {
  const Flesh f = test::BoxFlesh(Vec3(0.15, 0.05, 0.15), kT, kK);
  const double R = 0.09, L = 0.07;
  const std::vector<SurfacePiece> post = {
      test::Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), R, L)};
  Partner p;
  p.pieces = &post;
  for (const double d : {0.002, 0.005, 0.01}) {
    for (const double dx : {0.0, 0.01, 0.03}) {
      SCOPED_TRACE(testing::Message() << "d " << d << " dx " << dx);
      const Motion ma = test::At(Vec3(dx, L + 0.05 + kT - d, 0.5 * dx));
      const Patch patch = PairPatch(f, ma, p, Vec3::UnitY());
      const double F = kK * d * kPi * R * R;
      EXPECT_NEAR(patch.force.y(), F, 1e-9 * F);
      EXPECT_LE(std::hypot(patch.force.x(), patch.force.z()), 1e-9 * F);
      EXPECT_NEAR(patch.depth_a, d, 1e-9);
    }
  }
}

// A box smaller than the post, resting on it: its flesh overhangs the rim only at its four
// corners, where the side carries four short arcs of pressure (and the rest is the cap's).
TEST(DeformPairKinds, SmallBoxOnAPostPressesFourArcsOfTheSide) {
  const Flesh f = test::BoxFlesh(Vec3(0.07, 0.05, 0.07), kT, kK);  // corners 9.9 cm out
  const double R = 0.09, L = 0.07;
  const std::vector<SurfacePiece> post = {
      test::Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), R, L)};
  Partner p;
  p.pieces = &post;
  for (const double turn : {0.0, 10.0, 45.0}) {
    SCOPED_TRACE(testing::Message() << "turned " << turn << " deg");
    const Mat3 rot = Eigen::AngleAxisd(turn * kPi / 180, Vec3::UnitY()).toRotationMatrix();
    const Motion ma = test::At(Vec3(0.004, L + 0.05 + kT - 0.006, 0), rot);
    const Patch patch = PairPatch(f, ma, p, Vec3::UnitY());
    const Exact e = Integrate(f, ma, post, kT / 60);
    // The cap's force and the four arcs' together, against the brute-force integral.
    EXPECT_LE((patch.force - e.force).norm(), 2e-3 * e.force.norm())
        << patch.force.transpose() << " vs " << e.force.transpose();
    EXPECT_NEAR(patch.depth_a, e.depth, 1e-4);
  }
}

// A box's corner and a cylinder's rim rolled over a rigid cylinder's rim (the fuzzer's
// seed_179_stiffer): the flesh's nearest core point faces the rim from the angle theta,
// from 15 degrees before the cap's normal to 15 past the side's, in steps of 5 degrees, at a
// fixed deepest compression. Each pose against the brute-force integral; neighbours no
// farther apart than their exact difference plus 2 kForceTol |F|.
TEST(DeformPairKinds, CornersRollOverACylinderRimContinuously) {
  const double R = 0.09, L = 0.07;
  const std::vector<SurfacePiece> cyl = {
      test::Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), R, L)};
  Partner p;
  p.pieces = &cyl;
  const Kind cores[] = {{"box corner", test::BoxFlesh(Vec3(0.08, 0.05, 0.06), kT, kK)},
                        {"cylinder rim", test::CylinderFlesh(0.06, 0.05, kT, kK)}};
  const Vec3 rim(R, L, 0);
  int poses = 0;
  double worst = 0, worst_jump = 0;
  for (const Kind& core : cores) {
    // The core's feature that faces the rim, in its body frame (unit), and its extent there.
    const bool box = core.flesh.core.kind == Core::Kind::kBox;
    const Core& c = core.flesh.core;
    const Vec3 feature = box ? Vec3(c.half_size) : Vec3(c.radius, c.half_length, 0);
    const Vec3 facing = box ? Vec3(1, 1, 1).normalized() : Vec3(1, 1, 0).normalized();
    // (a sanitizer build: the deeper sweep alone; the Release stage runs both)
    for (const double frac :
         guidesim::test::kSanitized ? std::vector<double>{0.7} : std::vector<double>{0.3, 0.7}) {
      Vec3 prev_f = Vec3::Zero(), prev_exact = Vec3::Zero();
      for (double deg = -15; deg <= 105 + 1e-9; deg += 5) {
        const double th = deg * kPi / 180;
        const Vec3 dir(std::sin(th), std::cos(th), 0);  // from the rim, cap's normal at 0
        // The core turned so that its feature faces the rim along -dir.
        const Mat3 ra = Quat::FromTwoVectors(facing, -dir).toRotationMatrix();
        // Placed so that the feature's point is `gap` from the rim along dir.
        auto at = [&](double gap) { return test::At(rim + gap * dir - ra * feature, ra); };
        double lo = 0, hi = kT;  // the gap for the deepest compression frac T, by bisection
        for (int it = 0; it < 15; ++it) {
          const double mid = 0.5 * (lo + hi);
          const double d = Integrate(core.flesh, at(mid), cyl, kT / 10).depth;
          if (d > frac * kT)
            lo = mid;
          else
            hi = mid;
        }
        const Motion ma = at(0.5 * (lo + hi));
        SCOPED_TRACE(testing::Message() << core.name << " at " << deg << " deg, " << frac << " T");
        const Exact e = Integrate(core.flesh, ma, cyl, kT / 40);
        const Patch patch = PairPatch(core.flesh, ma, p, dir);
        ASSERT_TRUE(patch.touching);
        const double rel = (patch.force - e.force).norm() / e.force.norm();
        EXPECT_LE(rel, kForceTol) << patch.force.transpose() << " vs " << e.force.transpose();
        worst = std::max(worst, rel);
        if (deg > -15) {
          const double jump = (patch.force - prev_f).norm();
          const double allowed = (e.force - prev_exact).norm() +
                                 2 * kForceTol * std::max(e.force.norm(), prev_exact.norm());
          EXPECT_LE(jump, allowed) << "jump from the previous pose";
          worst_jump = std::max(worst_jump, (jump - (e.force - prev_exact).norm()) /
                                                std::max(e.force.norm(), prev_exact.norm()));
        }
        prev_f = patch.force;
        prev_exact = e.force;
        ++poses;
      }
    }
  }
  std::printf(
      "%d poses over a rim: |F - F_exact| <= %.2e |F_exact|, "
      "neighbour excess <= %.2e |F|\n",
      poses, worst, worst_jump);
  EXPECT_EQ(poses, guidesim::test::kSanitized ? 50 : 100);
}

// The core's point nearest to the body-frame point p (p itself inside the core).
Vec3 CoreClosest(const Core& c, const Vec3& p) {
  switch (c.kind) {
    case Core::Kind::kBall: {
      const double n = p.norm();
      return n > c.radius ? Vec3(p * (c.radius / n)) : p;
    }
    case Core::Kind::kCapsule: {
      const Vec3 axis(0, std::clamp(p.y(), -c.half_length, c.half_length), 0);
      const Vec3 d = p - axis;
      const double n = d.norm();
      return n > c.radius ? Vec3(axis + d * (c.radius / n)) : p;
    }
    case Core::Kind::kBox:
      return p.cwiseMax(-c.half_size).cwiseMin(c.half_size);
    case Core::Kind::kCylinder: {
      const double rad = std::hypot(p.x(), p.z());
      const double s = rad > c.radius ? c.radius / rad : 1.0;
      return Vec3(p.x() * s, std::clamp(p.y(), -c.half_length, c.half_length), p.z() * s);
    }
  }
  return p;
}

// The nearest points of two bodies' cores (world), by alternating projections (a fixed count:
// they converge for convex sets, slowly where two flat faces are nearly parallel).
std::pair<Vec3, Vec3> CoresClosest(const Flesh& fa, const Motion& ma, const Flesh& fb,
                                   const Motion& mb) {
  Vec3 xb = mb.origin, xa = ma.origin;
  for (int it = 0; it < 4000; ++it) {
    xa = ma.ToWorld(CoreClosest(fa.core, ma.ToBody(xb)));
    xb = mb.ToWorld(CoreClosest(fb.core, mb.ToBody(xa)));
  }
  return {xa, xb};
}

// Two deformable bodies of every core kind, equal flesh (T, k), in random poses, their cores
// D = 2T - d apart (d from 0.1 T to 0.9 T). S = {delta_a = delta_b}: its deepest point is the
// midpoint of the cores' nearest points, at delta = d / 2 for both. Each pose: a force, along
// the cores' separation within 30 degrees (S leans where the cores' features do), pushing the
// bodies apart, both depths d / 2, and a shift of 10 um moving the force by no more than the
// pair's stiffness allows.
TEST(DeformPairKinds, EveryPairOfFleshesInRandomPoses) {
  // (a sanitizer build: 2 poses a pair; the Release stage runs 8)
  const int kPosesPerPair = guidesim::test::SanitizedShare(8, 4);
  std::mt19937_64 rng(20261226);
  const std::vector<Kind> cores = Cores();
  int poses = 0;
  double worst_depth = 0, worst_jump = 0, worst_angle = 0;
  for (size_t ia = 0; ia < cores.size(); ++ia) {
    for (size_t ib = ia; ib < cores.size(); ++ib) {
      const Flesh& fa = cores[ia].flesh;
      const Flesh& fb = cores[ib].flesh;
      for (int k = 0; k < kPosesPerPair; ++k) {
        const Mat3 ra = RandomRotation(rng), rb = RandomRotation(rng);
        const Vec3 dir = RandomDirection(rng);
        const double d = kT * (0.1 + 0.8 * (k % 4) / 3.0);
        // a moved along dir until its core is 2T - d from b's (bisection on the distance).
        const Motion mb = test::At(Vec3::Zero(), rb);
        double lo = 0, hi = 0.5;
        for (int it = 0; it < 30; ++it) {
          const double mid = 0.5 * (lo + hi);
          const auto [xa, xb] = CoresClosest(fa, test::At(mid * dir, ra), fb, mb);
          if ((xa - xb).norm() < 2 * kT - d)
            lo = mid;
          else
            hi = mid;
        }
        const Motion ma = test::At(0.5 * (lo + hi) * dir, ra);
        const auto [xa, xb] = CoresClosest(fa, ma, fb, mb);
        const Vec3 n = (xa - xb).normalized();  // from b into a
        const double dd = 2 * kT - (xa - xb).norm();
        SCOPED_TRACE(testing::Message() << cores[ia].name << " on " << cores[ib].name << " pose "
                                        << k << ", d = " << dd);
        Partner p;
        p.flesh = &fb;
        p.motion = mb;
        const Patch patch = PairPatch(fa, ma, p, n);
        EXPECT_TRUE(patch.touching) << "no force";
        if (!patch.touching) continue;
        EXPECT_GT(patch.force.dot(n), 0);
        const double angle =
            std::atan2(patch.force.cross(n).norm(), patch.force.dot(n)) * 180 / kPi;
        EXPECT_LE(angle, 30);
        EXPECT_NEAR(patch.depth_a, 0.5 * dd, 0.005 * kT);
        EXPECT_NEAR(patch.depth_b, 0.5 * dd, 0.005 * kT);
        const double eps = 1e-5;
        const Motion shifted = test::At(ma.origin + eps * RandomDirection(rng), ra);
        const Patch moved = PairPatch(fa, shifted, p, n);
        const double jump = (moved.force - patch.force).norm();
        EXPECT_LE(jump, 5 * patch.stiffness * eps + 2e-3 * patch.force.norm());
        worst_depth = std::max(
            {worst_depth, std::abs(patch.depth_a - 0.5 * dd), std::abs(patch.depth_b - 0.5 * dd)});
        worst_jump = std::max(worst_jump, jump / (patch.stiffness * eps));
        worst_angle = std::max(worst_angle, angle);
        ++poses;
      }
    }
  }
  std::printf(
      "%d pair poses: depths within %.2e m of d / 2, force within %.1f deg of the "
      "cores' separation, a 10 um shift moves it by <= %.2f K eps\n",
      poses, worst_depth, worst_angle, worst_jump);
  EXPECT_EQ(poses, 10 * kPosesPerPair);
}

}  // namespace
}  // namespace guidesim::deform
