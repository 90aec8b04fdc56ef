// The deformed surface for display (issue 11; shared/research/implicit-model.md, sections 1
// "Bulge" and 4 "Display"): the rest meshes, the projection onto S and the bulge around it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "deform/display.h"
#include "deform/builders.h"
#include "deform/display_bulge.h"

namespace guidesim::deform {
namespace {

using test::At;
using test::Ball;
using test::Plane;

std::vector<SurfacePiece> BoxFaces(const Vec3& lo, const Vec3& hi) {
  std::vector<SurfacePiece> faces;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      SurfacePiece f;
      f.kind = SurfacePiece::Kind::kPolygon;
      f.normal = Vec3::Zero();
      f.normal[a] = side ? 1 : -1;
      const double x = side ? hi[a] : lo[a];
      f.offset = f.normal[a] * x;
      Vec3 corner[4];
      const double ub[4] = {lo[b], hi[b], hi[b], lo[b]}, uc[4] = {lo[c], lo[c], hi[c], hi[c]};
      for (int j = 0; j < 4; ++j) {
        corner[j][a] = x;
        corner[j][b] = ub[j];
        corner[j][c] = uc[j];
      }
      // (b, c) order is CCW about +e_a: keep it for the + face, reverse it for the - face.
      for (int j = 0; j < 4; ++j) f.polygon.push_back(corner[side ? j : 3 - j]);
      faces.push_back(f);
    }
  }
  return faces;
}

double LongestEdge(const TriMesh& m) {
  double e = 0;
  for (const auto& t : m.triangles)
    for (int j = 0; j < 3; ++j) e = std::max(e, (m.vertices[t[j]] - m.vertices[t[(j + 1) % 3]]).norm());
  return e;
}

Vec3 FaceNormal(const TriMesh& m, int f) {
  const auto& t = m.triangles[f];
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
}

// The smallest (deformed normal . rest normal) over the faces, both normals unit.
double MinNormalDot(const TriMesh& rest, const TriMesh& deformed) {
  double worst = 2;
  for (int f = 0; f < static_cast<int>(rest.triangles.size()); ++f)
    worst = std::min(worst, FaceNormal(rest, f).normalized().dot(FaceNormal(deformed, f).normalized()));
  return worst;
}

double SignedVolume(const TriMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

// How far each vertex was pushed out along its ray past the rest surface (m; < 0: inward).
double RayDisplacement(const DisplayMesh& mesh, const TriMesh& out, size_t i, double T) {
  return (out.vertices[i] - mesh.ray_origin[i]).dot(mesh.ray_dir[i]) - T;
}

std::vector<Partner> Rigid(const std::vector<SurfacePiece>* pieces) {
  Partner p;
  p.pieces = pieces;
  return {p};
}

// A ball (R = 0.2, T = 0.1) pressed by d onto the horizontal surface y = 0 (a plane, or the
// top face of a box): S is the flat disc of radius a = sqrt(2Rd - d^2), the bulge around it.
void CheckBallOnFloor(const std::vector<SurfacePiece>& floor, double d) {
  SCOPED_TRACE(testing::Message() << "d = " << d);
  const double R = 0.2, T = 0.1;
  const Flesh ball = Ball(R, T);
  const DisplayMesh mesh = MakeDisplayMesh(ball);
  const double edge = LongestEdge(mesh.rest);
  const Motion ma = At(Vec3(0.01, R - d, -0.02));
  TriMesh out;
  DeformMesh(mesh, ball, ma, Rigid(&floor), {}, &out);
  ASSERT_EQ(out.vertices.size(), mesh.rest.vertices.size());
  ASSERT_EQ(out.triangles, mesh.rest.triangles);

  const double a = SpherePlaneContactRadius(R, d);
  const BulgeShape bulge = ResolveBulge({}, d, R);
  EXPECT_NEAR(bulge.width, 2 * d, 1e-15);
  EXPECT_NEAR(bulge.amplitude, (5.0 / 12 - d / (6 * R)) * d, 1e-15);
  EXPECT_FALSE(bulge.clamped);
  double patch = 0, lowest = 1, highest_bulge = 0;
  int on_s = 0;
  for (size_t i = 0; i < out.vertices.size(); ++i) {
    const Vec3 w = ma.ToWorld(out.vertices[i]);
    const Vec3 rest = ma.ToWorld(mesh.rest.vertices[i]);
    lowest = std::min(lowest, w.y());
    if (std::abs(w.y()) < 1e-9) {
      ++on_s;
      EXPECT_LT(std::abs(w.y()), 1e-12) << i;
      patch = std::max(patch, std::hypot(w.x() - ma.origin.x(), w.z() - ma.origin.z()));
    } else {
      highest_bulge = std::max(highest_bulge, RayDisplacement(mesh, out, i, T));
    }
    if ((out.vertices[i] - mesh.rest.vertices[i]).norm() > 1e-12) {
      // Only the patch and the band of width w around it move.
      EXPECT_LT(rest.y(), bulge.width + edge) << i;
    }
  }
  EXPECT_GE(lowest, -1e-12);
  EXPECT_GT(on_s, 0);
  EXPECT_LE(patch, a + 1e-12);
  EXPECT_GT(patch, a - edge) << "edge " << edge;
  EXPECT_NEAR(highest_bulge, bulge.amplitude, 0.1 * bulge.amplitude);
  EXPECT_LT(highest_bulge, bulge.amplitude + 1e-12);
  EXPECT_GT(MinNormalDot(mesh.rest, out), 0);
}

TEST(DeformDisplay, BallOnAPlaneShowsTheAnalyticPatchAndTheBulge) {
  const std::vector<SurfacePiece> floor = {Plane(Vec3(0, 1, 0), 0)};
  CheckBallOnFloor(floor, 0.01);
  CheckBallOnFloor(floor, 0.03);
}

TEST(DeformDisplay, BallOnABoxTopFaceGivenAsPolygons) {
  const std::vector<SurfacePiece> box = BoxFaces(Vec3(-1, -2, -1), Vec3(1, 0, 1));
  CheckBallOnFloor(box, 0.01);
  CheckBallOnFloor(box, 0.03);
}

// Over the edge of a box (x < 0, y < 0): the faces are solid only inside their polygons, so
// the rays that cross the top face's plane beyond the edge stay free; S is on the two faces
// and nothing is left inside the box.
TEST(DeformDisplay, BallOverABoxEdge) {
  const double R = 0.2, T = 0.1;
  const Flesh ball = Ball(R, T);
  const DisplayMesh mesh = MakeDisplayMesh(ball);
  const std::vector<SurfacePiece> box = BoxFaces(Vec3(-1, -2, -1), Vec3(0, 0, 1));
  const Motion ma = At(Vec3(0.1, 0.17, 0));  // 3 mm into the edge
  TriMesh out;
  DeformMesh(mesh, ball, ma, Rigid(&box), {}, &out);
  int on_top = 0, on_side = 0;
  for (size_t i = 0; i < out.vertices.size(); ++i) {
    const Vec3 w = ma.ToWorld(out.vertices[i]);
    EXPECT_FALSE(w.x() < -1e-12 && w.y() < -1e-12) << i << ": inside the box";
    if (RayDisplacement(mesh, out, i, T) < -1e-12) {
      if (std::abs(w.y()) < 1e-12) {
        ++on_top;
        EXPECT_LE(w.x(), 1e-12) << i;
      } else {
        ++on_side;
        EXPECT_NEAR(w.x(), 0, 1e-12) << i;
        EXPECT_LE(w.y(), 1e-12) << i;
      }
    }
  }
  EXPECT_GT(on_top + on_side, 0);
  EXPECT_GT(MinNormalDot(mesh.rest, out), 0);
}

TEST(DeformDisplay, NothingMovesWhenNothingTouches) {
  const Flesh ball = Ball(0.2, 0.1);
  const DisplayMesh mesh = MakeDisplayMesh(ball);
  const std::vector<SurfacePiece> floor = {Plane(Vec3(0, 1, 0), 0)};
  TriMesh out;
  DeformMesh(mesh, ball, At(Vec3(0, 0.2005, 0)), Rigid(&floor), {}, &out);
  EXPECT_EQ(out.vertices, mesh.rest.vertices);
  DeformMesh(mesh, ball, At(Vec3(0, 0.19, 0)), {}, {}, &out);
  EXPECT_EQ(out.vertices, mesh.rest.vertices);
  // An explicit width alone makes no bulge without an indentation.
  BulgeOptions wide;
  wide.width = 0.05;
  DeformMesh(mesh, ball, At(Vec3(0, 0.2005, 0)), Rigid(&floor), wide, &out);
  EXPECT_EQ(out.vertices, mesh.rest.vertices);
}

// Against a big rigid sphere (radius 2, centre C): S lies on its surface, inside the circle
// where the two rest spheres meet; nothing is left inside it.
TEST(DeformDisplay, BallOnABigRigidSphere) {
  const double R = 0.2, T = 0.1, big = 2, d = 0.02;
  const Flesh ball = Ball(R, T);
  const DisplayMesh mesh = MakeDisplayMesh(ball);
  const double edge = LongestEdge(mesh.rest);
  SurfacePiece sphere;
  sphere.kind = SurfacePiece::Kind::kSphere;
  sphere.centre = Vec3(0, -big, 0);
  sphere.radius = big;
  const std::vector<SurfacePiece> pieces = {sphere};
  const double D = big + R - d;
  const Motion ma = At(Vec3(0, R - d, 0));
  TriMesh out;
  DeformMesh(mesh, ball, ma, Rigid(&pieces), {}, &out);
  const double x = (D * D + R * R - big * big) / (2 * D);  // from a's centre to the circle
  const double a = std::sqrt(R * R - x * x);
  double patch = 0;
  for (size_t i = 0; i < out.vertices.size(); ++i) {
    const Vec3 w = ma.ToWorld(out.vertices[i]);
    const double r = (w - sphere.centre).norm() - big;
    EXPECT_GT(r, -1e-12) << i;
    if (RayDisplacement(mesh, out, i, T) < -1e-12) {
      EXPECT_LT(std::abs(r), 1e-12) << i;
      patch = std::max(patch, std::hypot(w.x(), w.z()));
    }
  }
  EXPECT_LE(patch, a + 1e-12);
  EXPECT_GT(patch, a - edge);
  EXPECT_GT(MinNormalDot(mesh.rest, out), 0);
}

// Two deformable balls overlapping by 20 mm, k_b = k_a and k_b = 4 k_a: the vertices of each
// on S satisfy k_a delta_a = k_b delta_b, and the two patches have the same rim, the circle
// where the rest spheres meet.
TEST(DeformDisplay, DeformablePairMeetsOnTheEqualPressureSurface) {
  const double R = 0.2, T = 0.1, D = 0.38;
  for (double ratio : {1.0, 4.0}) {
    SCOPED_TRACE(testing::Message() << "k_b / k_a = " << ratio);
    const Flesh fa = Ball(R, T, 1e5), fb = Ball(R, T, ratio * 1e5);
    const DisplayMesh mesh = MakeDisplayMesh(fa);
    const double edge = LongestEdge(mesh.rest);
    const Motion ma = At(Vec3(0, 0.1, 0)), mb = At(Vec3(D, 0.1, 0), Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix());
    Partner pb, pa;
    pb.flesh = &fb;
    pb.motion = mb;
    pa.flesh = &fa;
    pa.motion = ma;
    TriMesh out_a, out_b;
    DeformMesh(mesh, fa, ma, {pb}, {}, &out_a);
    DeformMesh(mesh, fb, mb, {pa}, {}, &out_b);
    const double rim = std::sqrt(R * R - D * D / 4);
    auto check = [&](const Flesh& self, const Motion& ms, const Flesh& other, const Motion& mo,
                     const TriMesh& out, double* patch) {
      int on_s = 0;
      double worst = 0;
      for (size_t i = 0; i < out.vertices.size(); ++i) {
        if (RayDisplacement(mesh, out, i, T) >= -1e-12) continue;
        ++on_s;
        const Vec3 w = ms.ToWorld(out.vertices[i]);
        const double ds = Depth(self.core, self.thickness, out.vertices[i]);
        const double dn = Depth(other.core, other.thickness, mo.ToBody(w));
        EXPECT_GT(ds, 0);
        EXPECT_GT(dn, 0);
        worst = std::max(worst, std::abs(self.stiffness * ds - other.stiffness * dn) / fa.stiffness);
        *patch = std::max(*patch, std::hypot(w.y() - 0.1, w.z()));
      }
      EXPECT_GT(on_s, 10);
      EXPECT_LT(worst, 1e-9);
    };
    double patch_a = 0, patch_b = 0;
    check(fa, ma, fb, mb, out_a, &patch_a);
    check(fb, mb, fa, ma, out_b, &patch_b);
    EXPECT_LE(patch_a, rim + 1e-9);
    EXPECT_LE(patch_b, rim + 1e-9);
    EXPECT_GT(patch_a, rim - edge);
    EXPECT_GT(patch_b, rim - edge);
    EXPECT_GT(MinNormalDot(mesh.rest, out_a), 0);
    EXPECT_GT(MinNormalDot(mesh.rest, out_b), 0);
    if (ratio == 1) {  // S is the plane halfway
      for (size_t i = 0; i < out_a.vertices.size(); ++i)
        if (RayDisplacement(mesh, out_a, i, T) < -1e-12) {
          EXPECT_NEAR(ma.ToWorld(out_a.vertices[i]).x(), D / 2, 1e-9);
        }
    }
  }
}

// Pressing from d = 0 to 20 mm in 60 steps: no vertex jumps (the research note measured a
// largest step of 3.7 x the step in d).
TEST(DeformDisplay, NoPoppingWhilePressing) {
  const double R = 0.2, T = 0.1;
  const Flesh ball = Ball(R, T);
  const DisplayMesh mesh = MakeDisplayMesh(ball);
  const std::vector<SurfacePiece> floor = {Plane(Vec3(0, 1, 0), 0)};
  TriMesh prev = mesh.rest, out;
  const int steps = 60;
  const double step = 0.02 / steps;
  double worst = 0;
  for (int s = 1; s <= steps; ++s) {
    DeformMesh(mesh, ball, At(Vec3(0.003, R - s * step, 0)), Rigid(&floor), {}, &out);
    for (size_t i = 0; i < out.vertices.size(); ++i)
      worst = std::max(worst, (out.vertices[i] - prev.vertices[i]).norm() / step);
    EXPECT_GT(MinNormalDot(mesh.rest, out), 0) << s;
    prev = out;
  }
  std::printf("largest vertex step: %.2f x the step in d\n", worst);
  EXPECT_LT(worst, 6);
}

// Rolling at 0.02 rad a frame with d = 10 mm: in the body frame the patch and the bulge slide
// over the mesh; no vertex steps farther than the rigid surface moves (R x 0.02 = 4 mm; the
// research note measured 2.2 mm).
TEST(DeformDisplay, NoPoppingWhileRolling) {
  const double R = 0.2, T = 0.1, d = 0.01;
  const Flesh ball = Ball(R, T);
  const DisplayMesh mesh = MakeDisplayMesh(ball);
  const std::vector<SurfacePiece> floor = {Plane(Vec3(0, 1, 0), 0)};
  TriMesh prev, out;
  double worst = 0;
  for (int s = 0; s <= 40; ++s) {
    const Mat3 rot = Eigen::AngleAxisd(0.02 * s, Vec3(0.3, 0, 1).normalized()).toRotationMatrix();
    DeformMesh(mesh, ball, At(Vec3(0, R - d, 0), rot), Rigid(&floor), {}, &out);
    if (s > 0) {
      for (size_t i = 0; i < out.vertices.size(); ++i)
        worst = std::max(worst, (out.vertices[i] - prev.vertices[i]).norm());
    }
    prev = out;
  }
  std::printf("largest body-frame vertex step rolling: %.2f mm\n", 1e3 * worst);
  EXPECT_LT(worst, R * 0.02);
}

// Closed (every edge in exactly two faces, once each way), outward, no duplicate vertex, no
// degenerate face, every rest vertex at distance T from the core along its ray.
void CheckRestMesh(const Flesh& f, double volume) {
  const DisplayMesh mesh = MakeDisplayMesh(f);
  const TriMesh& m = mesh.rest;
  const size_t n = m.vertices.size();
  ASSERT_EQ(mesh.ray_origin.size(), n);
  ASSERT_EQ(mesh.ray_dir.size(), n);
  std::map<std::pair<int, int>, int> directed;
  double min_area = 1e300;
  for (const auto& t : m.triangles) {
    for (int j = 0; j < 3; ++j) {
      ASSERT_GE(t[j], 0);
      ASSERT_LT(t[j], static_cast<int>(n));
      ++directed[{t[j], t[(j + 1) % 3]}];
    }
    min_area = std::min(min_area, 0.5 * (m.vertices[t[1]] - m.vertices[t[0]])
                                            .cross(m.vertices[t[2]] - m.vertices[t[0]]).norm());
  }
  for (const auto& [e, count] : directed) {
    EXPECT_EQ(count, 1) << e.first << " " << e.second;
    EXPECT_EQ(directed.count({e.second, e.first}), 1u) << e.first << " " << e.second;
  }
  const double edge = LongestEdge(m);
  EXPECT_GT(min_area, 1e-4 * edge * edge);
  EXPECT_EQ(static_cast<long>(m.vertices.size()) - static_cast<long>(directed.size()) / 2 +
                static_cast<long>(m.triangles.size()),
            2);  // Euler: a sphere
  // No two vertices at the same place.
  std::vector<Vec3> sorted = m.vertices;
  std::sort(sorted.begin(), sorted.end(), [](const Vec3& a, const Vec3& b) { return a.x() < b.x(); });
  double closest = 1e300;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n && sorted[j].x() - sorted[i].x() < 1e-6; ++j)
      closest = std::min(closest, (sorted[j] - sorted[i]).norm());
  EXPECT_GT(closest, 1e-6);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(CoreDistance(f.core, m.vertices[i]), f.thickness, 1e-12) << i;
    EXPECT_NEAR(CoreDistance(f.core, mesh.ray_origin[i]), 0, 1e-12) << i;
    EXPECT_NEAR(mesh.ray_dir[i].norm(), 1, 1e-14) << i;
    EXPECT_LT((mesh.ray_origin[i] + f.thickness * mesh.ray_dir[i] - m.vertices[i]).norm(), 1e-14);
  }
  const double v = SignedVolume(m);
  EXPECT_GT(v, 0);
  EXPECT_NEAR(v / volume, 1, 0.01);
  std::printf("%zu vertices, %zu triangles, longest edge %.2f mm, volume %.5f of the shape's\n", n,
              m.triangles.size(), 1e3 * edge, v / volume);
}

// The detail is clamped: no mesh of nothing, and no runaway mesh for a huge value.
TEST(DeformDisplay, DetailIsClamped) {
  const Flesh ball = Ball(0.2, 0.1);
  const size_t smallest = MakeDisplayMesh(ball, kMinDisplayDetail).rest.vertices.size();
  EXPECT_EQ(smallest, 6u * 4 * 4 + 2);  // 2 x 8 segments a turn: 4 x 4 quads a cube face
  EXPECT_EQ(MakeDisplayMesh(ball, 0).rest.vertices.size(), smallest);
  EXPECT_EQ(MakeDisplayMesh(ball, -5).rest.vertices.size(), smallest);
  const size_t largest = MakeDisplayMesh(ball, kMaxDisplayDetail).rest.vertices.size();
  EXPECT_EQ(largest, 6u * 128 * 128 + 2);
  EXPECT_EQ(MakeDisplayMesh(ball, 1 << 30).rest.vertices.size(), largest);
  EXPECT_EQ(MakeDisplayMesh(ball).rest.vertices.size(), 6146u);
}

// Steiner: the core grown by T has volume V + S T + M T^2 + 4/3 pi T^3 (M: the integral of
// the mean curvature over the core's surface, its edges included).
TEST(DeformDisplay, RestMeshesAreClosedOutwardAndAtTheThickness) {
  const double T = 0.05;
  {
    SCOPED_TRACE("ball");
    const Flesh f = Ball(0.2, 0.1);
    CheckRestMesh(f, 4.0 / 3 * kPi * 0.008);
    CheckRestMesh(Ball(0.2, 0.2), 4.0 / 3 * kPi * 0.008);  // a point core
  }
  {
    SCOPED_TRACE("capsule");
    Flesh f;
    f.core.kind = Core::Kind::kCapsule;
    f.core.radius = 0.05;
    f.core.half_length = 0.2;
    f.thickness = T;
    const double R = 0.1, h = 0.4;
    CheckRestMesh(f, kPi * R * R * h + 4.0 / 3 * kPi * R * R * R);
  }
  {
    SCOPED_TRACE("box");
    Flesh f;
    f.core.kind = Core::Kind::kBox;
    f.core.half_size = Vec3(0.15, 0.05, 0.25);
    f.thickness = T;
    const double a = 0.3, b = 0.1, c = 0.5;
    CheckRestMesh(f, a * b * c + 2 * T * (a * b + b * c + c * a) + kPi * T * T * (a + b + c) +
                         4.0 / 3 * kPi * T * T * T);
  }
  for (const auto& [r, L] : {std::pair{0.25, 0.05}, std::pair{0.0, 0.1}, std::pair{0.2, 0.0}}) {
    SCOPED_TRACE(testing::Message() << "cylinder r0 " << r << " L " << L);
    Flesh f;
    f.core.kind = Core::Kind::kCylinder;
    f.core.radius = r;
    f.core.half_length = L;
    f.thickness = T;
    const double h = 2 * L;
    CheckRestMesh(f, kPi * r * r * h + (2 * kPi * r * r + 2 * kPi * r * h) * T +
                         (kPi * h + kPi * kPi * r) * T * T + 4.0 / 3 * kPi * T * T * T);
  }
}

// Boxes, capsules and cylinders pressed onto the floor: a flat patch, nothing below, no flip.
TEST(DeformDisplay, OtherCoresOnAPlane) {
  const std::vector<SurfacePiece> floor = {Plane(Vec3(0, 1, 0), 0)};
  const double T = 0.05, d = 0.01;
  std::vector<std::pair<Flesh, Mat3>> bodies;
  Flesh box;
  box.core.kind = Core::Kind::kBox;
  box.core.half_size = Vec3(0.15, 0.05, 0.25);
  box.thickness = T;
  bodies.push_back({box, Mat3::Identity()});
  bodies.push_back({box, Eigen::AngleAxisd(0.4, Vec3(0, 0, 1)).toRotationMatrix()});  // on an edge
  Flesh capsule;
  capsule.core.kind = Core::Kind::kCapsule;
  capsule.core.radius = 0.05;
  capsule.core.half_length = 0.2;
  capsule.thickness = T;
  bodies.push_back({capsule, Eigen::AngleAxisd(kPi / 2, Vec3(1, 0, 0)).toRotationMatrix()});
  Flesh wheel;
  wheel.core.kind = Core::Kind::kCylinder;
  wheel.core.radius = 0.25;
  wheel.core.half_length = 0.05;
  wheel.thickness = T;
  bodies.push_back({wheel, Eigen::AngleAxisd(kPi / 2, Vec3(1, 0, 0)).toRotationMatrix()});
  bodies.push_back({wheel, Mat3::Identity()});  // on its flat side
  for (const auto& [f, rot] : bodies) {
    SCOPED_TRACE(testing::Message() << "core kind " << static_cast<int>(f.core.kind));
    const DisplayMesh mesh = MakeDisplayMesh(f);
    // Put the lowest rest point d under the floor.
    double low = 1e300;
    for (const Vec3& v : mesh.rest.vertices) low = std::min(low, (rot * v).y());
    const Motion ma = At(Vec3(0.02, -low - d, 0.01), rot);
    TriMesh out;
    DeformMesh(mesh, f, ma, Rigid(&floor), {}, &out);
    int on_s = 0;
    double lowest = 1;
    for (const Vec3& v : out.vertices) {
      const double y = ma.ToWorld(v).y();
      lowest = std::min(lowest, y);
      if (std::abs(y) < 1e-9) ++on_s;
    }
    EXPECT_GE(lowest, -1e-12);
    EXPECT_GT(on_s, 0);
    EXPECT_GT(MinNormalDot(mesh.rest, out), 0);
  }
}

TEST(DeformDisplay, BulgeOptionsAreHonouredOrClampedAsDocumented) {
  const double d = 0.01, R = 0.2;
  BulgeOptions o;
  BulgeShape b = ResolveBulge(o, d, R);  // the volume-preserving default
  EXPECT_DOUBLE_EQ(b.width, 0.02);
  EXPECT_NEAR(b.amplitude, (5.0 / 12 - d / (6 * R)) * d, 1e-15);
  EXPECT_FALSE(b.clamped);
  o.width = 0.03;
  o.ratio = 0.6;  // M = 6 mm in [w/6, w/3) = [5, 10) mm
  b = ResolveBulge(o, d, R);
  EXPECT_DOUBLE_EQ(b.width, 0.03);
  EXPECT_DOUBLE_EQ(b.amplitude, 0.006);
  EXPECT_FALSE(b.clamped);
  o.ratio = 2;  // M = 20 mm would fold: w/3 (just under)
  b = ResolveBulge(o, d, R);
  EXPECT_TRUE(b.clamped);
  EXPECT_LT(b.amplitude, 0.01);
  EXPECT_NEAR(b.amplitude, 0.01, 1e-7);
  EXPECT_TRUE(BulgeHasNoFold(b.width, b.amplitude));
  o.ratio = 0.1;  // M = 1 mm would make two humps: w/6
  b = ResolveBulge(o, d, R);
  EXPECT_TRUE(b.clamped);
  EXPECT_DOUBLE_EQ(b.amplitude, 0.005);
  EXPECT_TRUE(BulgeHasOneHump(b.width, b.amplitude));
  o.ratio = 0;  // the off switch
  b = ResolveBulge(o, d, R);
  EXPECT_EQ(b.amplitude, 0);
  EXPECT_EQ(b.width, 0);
  // The default past d = R/2 would be under w/6.
  b = ResolveBulge({}, 0.12, R);
  EXPECT_TRUE(b.clamped);
  EXPECT_NEAR(b.amplitude, 0.24 / 6, 1e-15);
  // A width alone: the volume-preserving amplitude for that width.
  BulgeOptions w;
  w.width = 0.021;
  b = ResolveBulge(w, d, R);
  EXPECT_NEAR(b.amplitude, 2 * (d * d * (3 * R - d) / (6 * R) - 0.021 * 0.021 / 48) / 0.021, 1e-15);
  EXPECT_FALSE(b.clamped);
  EXPECT_EQ(ResolveBulge({}, 0, R).amplitude, 0);

  // On the mesh: the drawn bulge peaks at M, and only the band of width w moves.
  const Flesh ball = Ball(R, 0.1);
  const DisplayMesh mesh = MakeDisplayMesh(ball);
  const double edge = LongestEdge(mesh.rest);
  const std::vector<SurfacePiece> floor = {Plane(Vec3(0, 1, 0), 0)};
  const Motion ma = At(Vec3(0, R - d, 0));
  for (double ratio : {0.6, 2.0}) {
    SCOPED_TRACE(testing::Message() << "ratio " << ratio);
    o.width = 0.03;
    o.ratio = ratio;
    const double M = ResolveBulge(o, d, R).amplitude;
    TriMesh out;
    DeformMesh(mesh, ball, ma, Rigid(&floor), o, &out);
    double highest = 0;
    for (size_t i = 0; i < out.vertices.size(); ++i) {
      const double h = RayDisplacement(mesh, out, i, 0.1);
      highest = std::max(highest, h);
      if (h > 1e-12) {
        EXPECT_LT(ma.ToWorld(mesh.rest.vertices[i]).y(), 0.03 + edge);
      }
    }
    EXPECT_NEAR(highest, M, 0.1 * M);
    EXPECT_LE(highest, M + 1e-12);
    EXPECT_GT(MinNormalDot(mesh.rest, out), 0);
  }
  // ratio 0: a flat patch and no bulge at all.
  o.ratio = 0;
  TriMesh out;
  DeformMesh(mesh, ball, ma, Rigid(&floor), o, &out);
  for (size_t i = 0; i < out.vertices.size(); ++i) EXPECT_LE(RayDisplacement(mesh, out, i, 0.1), 1e-12);
}

}  // namespace
}  // namespace guidesim::deform
