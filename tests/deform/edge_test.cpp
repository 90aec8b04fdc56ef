// Deformable contact against every feature of a rigid body (issue 23, point 1): the flesh force
// of a ball (R 0.25 m, T 0.1 m, k 8e4 N/m^3, the ball) pressed on the faces, edges and
// corners of boxes, hulls and triangle meshes, on cylinder rims and capsule ends. S is the
// rigid surface inside the flesh (shared/research/implicit-model.md, section 1), delta = T -
// dist(P, core), T where the surface passes through the core. Each pose is checked against a
// brute-force integral of k delta n over the rigid surface (midpoint rule on a fine grid of
// each face, in the face's own coordinates, so the faces' edges fall on cell boundaries):
//   touching and F . n_exact > 0 wherever the surface is inside the flesh;
//   |F - F_exact| <= kForceTol |F_exact|, the angle to F_exact <= kConeDeg;
//   neighbours (5 degrees apart) differ by at most their exact difference + 2 kForceTol |F|;
//   depth_a = the exact deepest compression (the display's and the substep guard's).
// And the display: no displayed vertex is indented deeper than the computed depth, and none
// lies inside the rigid body.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "deform/builders.h"
#include "deform/contact.h"
#include "deform/display.h"

namespace guidesim::deform {
namespace {

using test::At;
using test::Ball;
using test::Curved;

constexpr double kR = 0.25, kT = 0.1, kK = 8e4;
constexpr double kCore = kR - kT;
// The stated bounds (measured: see the printed worst cases; docs/physics.md).
constexpr double kForceTol = 2e-3;   // relative to |F_exact|
constexpr double kConeDeg = 0.25;    // degrees
constexpr double kStepDeg = 5;       // the sweeps' angle step
// The edge (or corner, rim, end) this far into the flesh: 1 to 9.5 cm of its 10.
constexpr double kDepths[] = {0.01, 0.03, 0.05, 0.07, 0.09, 0.095};

double Depth(const Vec3& c, const Vec3& P) {
  return kT - std::max(0.0, (P - c).norm() - kCore);
}

// A sampler calls visit(P, n, dA) over a rigid surface.
using Visit = std::function<void(const Vec3&, const Vec3&, double)>;
using Sampler = std::function<void(const Visit&)>;

struct Exact {
  Vec3 force{0, 0, 0};
  double depth = 0;   // the deepest compression on S (m)
};

Exact Integrate(const Vec3& c, const Sampler& surface) {
  Exact e;
  surface([&](const Vec3& P, const Vec3& n, double dA) {
    const double d = Depth(c, P);
    if (d > 0) e.force += kK * d * dA * n;
  });
  return e;
}

// The rectangle fc + s u + t v, |s| <= a, |t| <= b, its outward normal u x v, as a polygon
// (counter-clockwise seen from outside) and as a sampler restricted to the square that holds
// the flesh's trace on its plane around the ball centre c.
struct Rect {
  Vec3 fc, u, v;
  double a, b;
  Vec3 n() const { return u.cross(v); }
  SurfacePiece Piece() const {
    SurfacePiece s;
    s.kind = SurfacePiece::Kind::kPolygon;
    s.normal = n();
    s.offset = s.normal.dot(fc);
    s.polygon = {fc - a * u - b * v, fc + a * u - b * v, fc + a * u + b * v, fc - a * u + b * v};
    return s;
  }
  // Two triangles, split along the diagonal (the shared edge of a triangle mesh).
  void Triangles(std::vector<SurfacePiece>* out) const {
    const SurfacePiece q = Piece();
    SurfacePiece t = q;
    t.polygon = {q.polygon[0], q.polygon[1], q.polygon[2]};
    out->push_back(t);
    t.polygon = {q.polygon[0], q.polygon[2], q.polygon[3]};
    out->push_back(t);
  }
  void Sample(const Vec3& c, const Visit& visit, int N) const {
    const Vec3 nn = n();
    const double H = (c - fc).dot(nn);
    const double reach2 = (kT + kCore) * (kT + kCore) - H * H;
    if (!(reach2 > 0)) return;
    const double reach = std::sqrt(reach2);
    const double cs = (c - fc).dot(u), ct = (c - fc).dot(v);
    const double s0 = std::max(-a, cs - reach), s1 = std::min(a, cs + reach);
    const double t0 = std::max(-b, ct - reach), t1 = std::min(b, ct + reach);
    if (!(s1 > s0 && t1 > t0)) return;
    const double hs = (s1 - s0) / N, ht = (t1 - t0) / N;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j)
        visit(fc + (s0 + (i + 0.5) * hs) * u + (t0 + (j + 0.5) * ht) * v, nn, hs * ht);
  }
};

// The 6 faces of the box centre +- half.
std::vector<Rect> BoxRects(const Vec3& centre, const Vec3& half) {
  std::vector<Rect> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      Vec3 n = Vec3::Zero(), u = Vec3::Zero(), v = Vec3::Zero();
      n[axis] = sign;
      u[i] = 1;
      v[j] = sign;  // u x v = sign e_axis
      out.push_back({centre + half[axis] * n, u, v, half[i], half[j]});
    }
  }
  return out;
}

std::vector<SurfacePiece> Pieces(const std::vector<Rect>& rects, bool triangles = false) {
  std::vector<SurfacePiece> out;
  for (const Rect& r : rects) {
    if (triangles) {
      r.Triangles(&out);
    } else {
      out.push_back(r.Piece());
    }
  }
  return out;
}

Sampler RectsSampler(const std::vector<Rect>& rects, const Vec3& c, int N = 400) {
  return [rects, c, N](const Visit& visit) {
    for (const Rect& r : rects) r.Sample(c, visit, N);
  };
}

double AngleDeg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi;
}

// One sweep: poses along a path (each its ball centre and the detection's normal hint),
// checked against the exact integral and its neighbours.
struct Pose {
  Vec3 centre, hint;
  Sampler exact;
  double exact_depth;   // the deepest compression on S (m)
};

struct Worst {
  double force = 0, cone = 0, jump = 0;
  int poses = 0;
};

Patch Evaluate(const std::vector<SurfacePiece>& pieces, const Pose& pose, const Motion& mb = Motion()) {
  Partner p;
  p.pieces = &pieces;
  p.motion = mb;
  return PairPatch(Ball(kR, kT, kK), At(pose.centre), p, pose.hint);
}

struct Bounds {
  double force = kForceTol, cone = kConeDeg;
};

void CheckSweep(const char* what, const std::vector<SurfacePiece>& pieces,
                const std::vector<Pose>& poses, Worst* worst, const Bounds& bounds = {}) {
  Vec3 prev_f = Vec3::Zero(), prev_exact = Vec3::Zero();
  for (size_t i = 0; i < poses.size(); ++i) {
    const Pose& pose = poses[i];
    SCOPED_TRACE(testing::Message() << what << " pose " << i << " centre " << pose.centre.transpose());
    const Patch p = Evaluate(pieces, pose);
    const Exact e = Integrate(pose.centre, pose.exact);
    ASSERT_GT(e.force.norm(), 0);
    ASSERT_TRUE(p.touching);
    EXPECT_GT(p.force.dot(e.force), 0);
    EXPECT_GT(p.normal_force, 0);
    const double rel = (p.force - e.force).norm() / e.force.norm();
    const double cone = AngleDeg(p.force, e.force);
    EXPECT_LE(rel, bounds.force) << p.force.transpose() << " vs " << e.force.transpose();
    EXPECT_LE(cone, bounds.cone);
    EXPECT_NEAR(p.depth_a, pose.exact_depth, 1e-9);
    EXPECT_LE(p.depth_a, kT);
    worst->force = std::max(worst->force, rel);
    worst->cone = std::max(worst->cone, cone);
    if (i > 0) {
      const double jump = (p.force - prev_f).norm();
      const double allowed = (e.force - prev_exact).norm() +
                             2 * bounds.force * std::max(e.force.norm(), prev_exact.norm());
      EXPECT_LE(jump, allowed) << "jump from the previous pose";
      worst->jump = std::max(worst->jump, (jump - (e.force - prev_exact).norm()) /
                                               std::max(e.force.norm(), prev_exact.norm()));
    }
    prev_f = p.force;
    prev_exact = e.force;
    ++worst->poses;
  }
}

void Report(const char* what, const Worst& w) {
  std::printf("%s: %d poses, |F - F_exact| <= %.2e |F_exact|, cone <= %.3f deg, "
              "neighbour excess <= %.2e |F|\n",
              what, w.poses, w.force, w.cone, w.jump);
}

// Around an edge along z through `edge` whose two faces have outward normals n1 and n2 (their
// exterior angle from n1 to n2 in the plane z = const): the ball centre at distance R - d
// from the edge, at angles from 15 degrees before n1 to 15 past n2 (the faces alone there).
std::vector<Pose> EdgePoses(const Vec3& edge, const Vec3& n1, const Vec3& n2,
                            const std::vector<Rect>& rects, double d) {
  std::vector<Pose> poses;
  const double span = AngleDeg(n1, n2);
  const Vec3 z = n1.cross(n2).normalized();
  const Vec3 w = z.cross(n1);  // in-plane, from n1 towards n2
  for (double deg = -15; deg <= span + 15 + 1e-9; deg += kStepDeg) {
    const double th = deg * kPi / 180;
    const Vec3 dir = std::cos(th) * n1 + std::sin(th) * w;
    Pose p;
    // Past the faces' region (deg < 0 or > span) keep the face's own compression d.
    double dist = kR - d;
    if (deg < 0) dist = (kR - d) / std::cos(th);
    if (deg > span) dist = (kR - d) / std::cos((deg - span) * kPi / 180);
    p.centre = edge + dist * dir;
    p.hint = dir;
    p.exact = RectsSampler(rects, p.centre);
    p.exact_depth = d;
    poses.push_back(p);
  }
  return poses;
}

TEST(DeformEdge, BoxEdgeSweepHasAForceEverywhereMatchingTheExactIntegral) {
  const std::vector<Rect> rects = BoxRects(Vec3(0, 0.5, 0), Vec3(0.5, 0.5, 0.5));
  const std::vector<SurfacePiece> box = Pieces(rects);
  Worst worst;
  for (const double d : kDepths) {
    // The top edge x = 0.5, y = 1 (the geometry): from the side face to the top face.
    CheckSweep("box edge", box, EdgePoses(Vec3(0.5, 1, 0), Vec3::UnitX(), Vec3::UnitY(), rects, d),
               &worst);
  }
  Report("box edge", worst);
}

TEST(DeformEdge, MeshEdgeOfTrianglesIsTheBoxEdgeSharedEdgesOnce) {
  // The same box as 12 triangles: its edges and the faces' diagonals are shared by two
  // triangles each, and the pieces' parts add up to the faces' exactly once.
  const std::vector<Rect> rects = BoxRects(Vec3(0, 0.5, 0), Vec3(0.5, 0.5, 0.5));
  const std::vector<SurfacePiece> quads = Pieces(rects), tris = Pieces(rects, true);
  ASSERT_EQ(tris.size(), 12u);
  Worst worst;
  double worst_vs_quads = 0;
  for (const double d : kDepths) {
    // At z = 0.4 the faces' diagonals (shared by their two triangles) cross S, and the ball
    // reaches the end face z = 0.5 too.
    const std::vector<Pose> poses =
        EdgePoses(Vec3(0.5, 1, 0.4), Vec3::UnitX(), Vec3::UnitY(), rects, d);
    CheckSweep("mesh edge", tris, poses, &worst);
    for (const Pose& pose : poses) {
      const Patch a = Evaluate(tris, pose), b = Evaluate(quads, pose);
      const double rel = (a.force - b.force).norm() / b.force.norm();
      worst_vs_quads = std::max(worst_vs_quads, rel);
      EXPECT_LT(rel, 1e-3) << pose.centre.transpose();
    }
  }
  Report("mesh edge (12 triangles)", worst);
  std::printf("mesh edge: triangles against quads within %.2e\n", worst_vs_quads);
}

TEST(DeformEdge, HullEdgesObtuseAndSharpSweep) {
  // A triangular prism (a hull) along z, its cross-section the triangle A = (0, 0),
  // B = (1.2, 0), C = (0.6, 0.6 tan 40deg): interior angles of 40 degrees at A and B (sharp
  // edges) and 100 at C (obtuse).
  const double half_z = 0.6;
  const double base = 1.2, ang = 40 * kPi / 180;
  const Vec3 A(0, 0, 0), B(base, 0, 0), C(0.5 * base, 0.5 * base * std::tan(ang), 0);
  const Vec3 z = Vec3::UnitZ();
  auto side = [&](const Vec3& p, const Vec3& q) {
    // The rectangle over segment p -> q (CCW triangle seen from +z): outward normal
    // (q - p) x z.
    const Vec3 e = q - p;
    const Vec3 u = e.normalized();
    Rect r{0.5 * (p + q), u, Vec3::Zero(), 0.5 * e.norm(), half_z};
    r.v = z;  // u x z = (q - p) x z: outward for a CCW triangle
    return r;
  };
  const std::vector<Rect> rects = {side(A, B), side(B, C), side(C, A)};
  for (const Rect& r : rects) {
    const Vec3 mid(0.5 * base, base / 6, 0);
    ASSERT_GT((r.fc - mid).dot(r.n()), 0);  // outward
  }
  std::vector<SurfacePiece> hull = Pieces(rects);
  // The end caps (far from the contacts, z = +-0.6 > R from the ball centres at z = 0).
  SurfacePiece cap;
  cap.kind = SurfacePiece::Kind::kPolygon;
  cap.normal = z;
  cap.offset = half_z;
  cap.polygon = {A + half_z * z, B + half_z * z, C + half_z * z};
  hull.push_back(cap);
  cap.normal = -z;
  cap.offset = half_z;
  cap.polygon = {A - half_z * z, C - half_z * z, B - half_z * z};
  hull.push_back(cap);
  Worst worst;
  for (const double d : kDepths) {
    // The sharp edge at C (interior 100 degrees: exterior span 80) and the edge at B
    // (interior 40 degrees: exterior span 140).
    CheckSweep("hull edge C", hull, EdgePoses(C, rects[1].n(), rects[2].n(), rects, d), &worst);
    CheckSweep("hull edge B", hull, EdgePoses(B, rects[0].n(), rects[1].n(), rects, d), &worst);
  }
  Report("hull edges (100 and 40 degrees)", worst);
}

// A box corner: the ball centre along the direction of elevation el and azimuth az about the
// corner's outward diagonal octant (the three faces' normals x, y, z), at distance R - d.
TEST(DeformEdge, BoxCornerSweepOverTheOctantAsQuadsAndAsTriangles) {
  const std::vector<Rect> rects = BoxRects(Vec3(0, 0.5, 0), Vec3(0.5, 0.5, 0.5));
  const std::vector<SurfacePiece> quads = Pieces(rects), tris = Pieces(rects, true);
  const Vec3 corner(0.5, 1, 0.5);
  Worst worst, worst_tri;
  for (const double d : {0.01, 0.05, 0.09}) {
    for (double el = 0; el <= 90 + 1e-9; el += kStepDeg) {
      std::vector<Pose> row;
      for (double az = 0; az <= 90 + 1e-9; az += kStepDeg) {
        const double e = el * kPi / 180, a = az * kPi / 180;
        const Vec3 dir(std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a));
        Pose p;
        p.centre = corner + (kR - d) * dir;
        p.hint = dir;
        p.exact = RectsSampler(rects, p.centre, 200);
        p.exact_depth = d;
        row.push_back(p);
      }
      CheckSweep("box corner", quads, row, &worst);
      if (static_cast<int>(el) % 15 == 0) CheckSweep("mesh corner", tris, row, &worst_tri);
    }
  }
  Report("box corner", worst);
  Report("mesh corner (12 triangles)", worst_tri);
}

// Curved rigid pieces: a cylinder's rim and a capsule's end.
TEST(DeformEdge, CylinderRimSweep) {
  const double Rc = 0.4, L = 0.3;  // radius and half height, axis y, centre at the origin
  const std::vector<SurfacePiece> cyl = {Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), Rc, L)};
  const int N = 500;
  auto exact = [&]() -> Sampler {
    return [=](const Visit& visit) {
      // Top disk, polar about the axis over the angles near the ball (x > 0 half).
      const double th0 = -kPi / 2, th1 = kPi / 2;
      for (int i = 0; i < N; ++i) {
        const double r = Rc * (i + 0.5) / N;
        for (int j = 0; j < N; ++j) {
          const double th = th0 + (th1 - th0) * (j + 0.5) / N;
          visit(Vec3(r * std::cos(th), L, r * std::sin(th)), Vec3::UnitY(),
                (Rc / N) * r * (th1 - th0) / N);
        }
      }
      // The side, y in [-L, L].
      for (int i = 0; i < N; ++i) {
        const double y = -L + 2 * L * (i + 0.5) / N;
        for (int j = 0; j < N; ++j) {
          const double th = th0 + (th1 - th0) * (j + 0.5) / N;
          const Vec3 n(std::cos(th), 0, std::sin(th));
          visit(Rc * n + Vec3(0, y, 0), n, (2 * L / N) * Rc * (th1 - th0) / N);
        }
      }
    };
  };
  Worst worst;
  for (const double d : kDepths) {
    std::vector<Pose> poses;
    for (double deg = -15; deg <= 105 + 1e-9; deg += kStepDeg) {
      const double th = deg * kPi / 180;
      const Vec3 dir(std::cos(th), std::sin(th), 0);
      double dist = kR - d;
      if (deg < 0) dist /= std::cos(th);
      if (deg > 90) dist /= std::cos(th - kPi / 2);
      Pose p;
      p.centre = Vec3(Rc, L, 0) + dist * dir;
      // The detection's normal: from the cylinder's nearest point to the core.
      p.hint = deg < 0 ? Vec3::UnitX() : deg > 90 ? Vec3::UnitY() : dir;
      p.exact = exact();
      p.exact_depth = d;
      poses.push_back(p);
    }
    CheckSweep("cylinder rim", cyl, poses, &worst);
  }
  Report("cylinder rim", worst);
}

TEST(DeformEdge, CapsuleEndSweep) {
  const double Rc = 0.2, L = 0.3;  // radius and half segment, axis y
  const std::vector<SurfacePiece> cap = {Curved(SurfacePiece::Kind::kCapsule, Vec3::Zero(), Rc, L)};
  const int N = 500;
  auto exact = [&]() -> Sampler {
    return [=](const Visit& visit) {
      // The top hemisphere (polar angle phi from +y), a full turn; the side's x > 0 half.
      const int M = 2 * N;
      for (int i = 0; i < N; ++i) {
        const double phi = (kPi / 2) * (i + 0.5) / N;
        for (int j = 0; j < M; ++j) {
          const double th = -kPi + 2 * kPi * (j + 0.5) / M;
          const Vec3 n(std::sin(phi) * std::cos(th), std::cos(phi), std::sin(phi) * std::sin(th));
          visit(Vec3(0, L, 0) + Rc * n, n, Rc * Rc * std::sin(phi) * (kPi / 2 / N) * (2 * kPi / M));
        }
      }
      for (int i = 0; i < N; ++i) {
        const double y = -L + 2 * L * (i + 0.5) / N;
        for (int j = 0; j < N; ++j) {
          const double th = -kPi / 2 + kPi * (j + 0.5) / N;
          const Vec3 n(std::cos(th), 0, std::sin(th));
          visit(Rc * n + Vec3(0, y, 0), n, (2 * L / N) * Rc * (kPi / N));
        }
      }
    };
  };
  Worst worst;
  for (const double d : kDepths) {
    std::vector<Pose> poses;
    // From beside the segment (0 degrees) over the end to the tip (90).
    for (double deg = -15; deg <= 90 + 1e-9; deg += kStepDeg) {
      const double th = deg * kPi / 180;
      const Vec3 dir(std::cos(th), std::sin(th), 0);
      Pose p;
      // Below the end (deg < 0): beside the segment, at the same distance from the axis.
      const double rho = Rc + kR - d;
      p.centre = deg < 0 ? Vec3(rho, L + rho * std::sin(th), 0) : Vec3(Vec3(0, L, 0) + rho * dir);
      p.hint = deg < 0 ? Vec3::UnitX() : dir;
      p.exact = exact();
      p.exact_depth = d;
      poses.push_back(p);
    }
    CheckSweep("capsule end", cap, poses, &worst);
  }
  Report("capsule end", worst);
}

// A rounded core passing through a plane: delta = T over the core's section, so
// F = pi k [T (r^2 - H^2) + R (R^2 - r^2) - 2 (R^3 - r^3)/3] (H the core centre's height, r
// its radius, R = r + T): the force goes on rising from the closed form at d = T.
TEST(DeformEdge, CorePastAPlaneMatchesItsClosedForm) {
  const std::vector<SurfacePiece> floor = {test::Plane(Vec3::UnitY(), 0)};
  const std::vector<SurfacePiece> top = Pieces(BoxRects(Vec3(0, -1, 0), Vec3(1, 1, 1)));
  const double r = kCore, R = kR;
  for (const double H : {r, 0.9 * r, 0.5 * r, 0.0, -0.5 * r}) {
    const double want = kPi * kK * (kT * (r * r - H * H) + R * (R * R - r * r) -
                                    2 * (R * R * R - r * r * r) / 3);
    for (const auto* pieces : {&floor, &top}) {
      Pose pose{Vec3(0.1, H, 0.05), Vec3::UnitY(), nullptr, kT};
      const Patch p = Evaluate(*pieces, pose);
      ASSERT_TRUE(p.touching) << H;
      EXPECT_LT(std::abs(p.normal_force / want - 1), 1e-12) << H << ": " << p.normal_force;
      EXPECT_LT(p.force.cross(Vec3::UnitY()).norm(), 1e-12 * want) << H;
      EXPECT_NEAR(p.depth_a, kT, 1e-15) << H;
    }
  }
}

// The display: along the box edge sweep, no vertex is indented deeper than the computed depth
// (its core ray lands on S at delta = T - t <= depth_a) and none lies inside the box.
TEST(DeformEdge, DisplayHasNoBiteDeeperThanTheComputedDepth) {
  const Flesh ball = Ball(kR, kT, kK);
  const DisplayMesh mesh = MakeDisplayMesh(ball, kSceneDisplayDetail);
  const std::vector<Rect> rects = BoxRects(Vec3(0, 0.5, 0), Vec3(0.5, 0.5, 0.5));
  const std::vector<SurfacePiece> box = Pieces(rects);
  std::vector<Partner> partners(1);
  partners[0].pieces = &box;
  double worst_inside = 0, worst_deeper = 0, least_flat = std::numeric_limits<double>::infinity();
  for (const double d : kDepths) {
    for (const Pose& pose : EdgePoses(Vec3(0.5, 1, 0), Vec3::UnitX(), Vec3::UnitY(), rects, d)) {
      SCOPED_TRACE(testing::Message() << "d " << d << " centre " << pose.centre.transpose());
      const Patch p = Evaluate(box, pose);
      const Motion ma = At(pose.centre);
      TriMesh out;
      DeformMesh(mesh, ball, ma, partners, {}, &out);
      double deepest = 0;
      for (size_t i = 0; i < out.vertices.size(); ++i) {
        const double t = (out.vertices[i] - mesh.ray_origin[i]).dot(mesh.ray_dir[i]);
        deepest = std::max(deepest, kT - t);
        const Vec3 w = ma.ToWorld(out.vertices[i]);
        // Inside the box [-0.5, 0.5] x [0, 1] x [-0.5, 0.5]: the distance to its surface.
        const Vec3 q = (w - Vec3(0, 0.5, 0)).cwiseAbs() - Vec3(0.5, 0.5, 0.5);
        const double inside = -q.maxCoeff();
        worst_inside = std::max(worst_inside, inside);
        EXPECT_LE(inside, 1e-12) << "vertex " << i << " inside the box";
      }
      worst_deeper = std::max(worst_deeper, deepest - p.depth_a);
      EXPECT_LE(deepest, p.depth_a + 1e-12);
      least_flat = std::min(least_flat, deepest / p.depth_a);
    }
  }
  std::printf("display over the box edge: deepest vertex - depth_a <= %.2e m, inside the box "
              "<= %.2e m, deepest vertex >= %.3f depth_a\n",
              worst_deeper, worst_inside, least_flat);
  // The flattened patch reaches close to the deepest point (within one mesh edge's sag).
  EXPECT_GT(least_flat, 0.5);
}

}  // namespace
}  // namespace guidesim::deform
