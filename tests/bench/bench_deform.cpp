// PairPatch (lib/deform/contact.cpp) per call at a typical resting compression, d = 0.05 R (a
// ball of R = 0.2 m, T = 0.1 m; boxes of 0.6 x 0.4 x 0.3 m with T = 0.1 m): the quadrature runs
// once per physics substep for every deformable pair in contact.
#include <benchmark/benchmark.h>

#include <vector>

#include "deform/builders.h"
#include "deform/contact.h"

namespace {

using namespace guidesim;
using namespace guidesim::deform;

constexpr double kR = 0.2, kT = 0.1, kK = 1e5, kD = 0.05 * kR;

Flesh Ball() {
  Flesh f;
  f.core.kind = Core::Kind::kBall;
  f.core.radius = kR - kT;
  f.thickness = kT;
  f.stiffness = kK;
  f.damping = 0.5;
  return f;
}

Flesh Box() {
  Flesh f;
  f.core.kind = Core::Kind::kBox;
  f.core.half_size = Vec3(0.3, 0.2, 0.15) - Vec3::Constant(kT);
  f.thickness = kT;
  f.stiffness = kK;
  f.damping = 0.5;
  return f;
}

Motion At(const Vec3& x) {
  Motion m;
  m.origin = x;
  m.com = x;
  m.v = Vec3(0.1, -0.05, 0);
  m.w = Vec3(0, 0, -0.5);
  return m;
}

std::vector<SurfacePiece> Floor() {
  SurfacePiece s;
  s.kind = SurfacePiece::Kind::kPlane;
  s.normal = Vec3::UnitY();
  s.offset = 0;
  return {s};
}

// The 6 faces of the box [-0.5, 0.5] x [-1, 0] x [-0.5, 0.5] (its top at y = 0).
std::vector<SurfacePiece> BoxFaces() { return test::BoxFaces(Vec3(0, -0.5, 0), Vec3(0.5, 0.5, 0.5)); }

void Run(benchmark::State& state, const Flesh& a, const Motion& ma, const Partner& b) {
  for (auto _ : state) {
    Patch p = PairPatch(a, ma, b, Vec3::UnitY());
    benchmark::DoNotOptimize(p);
  }
}

void BM_SpherePlane(benchmark::State& state) {
  const std::vector<SurfacePiece> floor = Floor();
  Partner b;
  b.pieces = &floor;
  Run(state, Ball(), At(Vec3(0.1, kR - kD, 0.2)), b);
}
BENCHMARK(BM_SpherePlane);

void BM_SphereSphere(benchmark::State& state) {
  const Flesh other = Ball();
  Partner b;
  b.flesh = &other;
  b.motion = At(Vec3(0.1, 0, 0.2));
  Run(state, Ball(), At(Vec3(0.1, 2 * kR - kD, 0.2)), b);
}
BENCHMARK(BM_SphereSphere);

void BM_BoxBox(benchmark::State& state) {
  const Flesh other = Box();
  Partner b;
  b.flesh = &other;
  b.motion = At(Vec3(0, 0, 0));
  Run(state, Box(), At(Vec3(0.05, 2 * 0.2 - kD, 0.02)), b);
}
BENCHMARK(BM_BoxBox);

void BM_BoxOnPlane(benchmark::State& state) {
  const std::vector<SurfacePiece> floor = Floor();
  Partner b;
  b.pieces = &floor;
  Run(state, Box(), At(Vec3(0.1, 0.2 - kD, 0.2)), b);
}
BENCHMARK(BM_BoxOnPlane);

void BM_SphereOnBoxFaces(benchmark::State& state) {
  const std::vector<SurfacePiece> faces = BoxFaces();
  Partner b;
  b.pieces = &faces;
  Run(state, Ball(), At(Vec3(0.1, kR - kD, 0.2)), b);
}
BENCHMARK(BM_SphereOnBoxFaces);

void BM_SphereOverBoxEdge(benchmark::State& state) {
  const std::vector<SurfacePiece> faces = BoxFaces();
  Partner b;
  b.pieces = &faces;
  Run(state, Ball(), At(Vec3(0.5, 0, 0.2) + (kR - kD) * Vec3(1, 1, 0).normalized()), b);
}
BENCHMARK(BM_SphereOverBoxEdge);

// The edge 9 cm into the flesh at 45 degrees (issue 23: on main the core passed both faces'
// planes there and neither face counted: no force).
void BM_SphereDeepOnBoxEdge(benchmark::State& state) {
  const std::vector<SurfacePiece> faces = BoxFaces();
  Partner b;
  b.pieces = &faces;
  Run(state, Ball(), At(Vec3(0.5, 0, 0.2) + (kR - 0.09) * Vec3(1, 1, 0).normalized()), b);
}
BENCHMARK(BM_SphereDeepOnBoxEdge);

// The box's corner 5 cm into the flesh along its diagonal.
void BM_SphereOnBoxCorner(benchmark::State& state) {
  const std::vector<SurfacePiece> faces = BoxFaces();
  Partner b;
  b.pieces = &faces;
  Run(state, Ball(), At(Vec3(0.5, 0, 0.5) + (kR - 0.05) * Vec3(1, 1, 1).normalized()), b);
}
BENCHMARK(BM_SphereOnBoxCorner);

// A rigid cylinder's rim (radius 0.4 m, half height 0.3 m) 5 cm into the flesh at 45 degrees.
void BM_SphereOnCylinderRim(benchmark::State& state) {
  const std::vector<SurfacePiece> cyl = {test::Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), 0.4, 0.3)};
  Partner b;
  b.pieces = &cyl;
  Run(state, Ball(), At(Vec3(0.4, 0.3, 0) + (kR - 0.05) * Vec3(1, 1, 0).normalized()), b);
}
BENCHMARK(BM_SphereOnCylinderRim);

// The box (core 0.4 x 0.2 x 0.1 m) resting flat, d = 1 cm, on a post of radius 0.15 m: the
// cap's disk and a whole ring of the side under the rim.
void BM_BoxOnPost(benchmark::State& state) {
  const std::vector<SurfacePiece> cyl = {test::Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), 0.15, 0.3)};
  Partner b;
  b.pieces = &cyl;
  Run(state, Box(), At(Vec3(0.02, 0.3 + 0.15 - 0.01, 0)), b);
}
BENCHMARK(BM_BoxOnPost);

// The box's corner 5 cm into the flesh over the rim of the post above, along the corner's
// diagonal: an arc of the side and a piece of the cap.
void BM_BoxCornerOnCylinderRim(benchmark::State& state) {
  const std::vector<SurfacePiece> cyl = {test::Curved(SurfacePiece::Kind::kCylinder, Vec3::Zero(), 0.15, 0.3)};
  Partner b;
  b.pieces = &cyl;
  const Vec3 corner = Box().core.half_size;
  const Vec3 out = Vec3(1, 1, 1).normalized();
  Run(state, Box(), At(Vec3(0.15, 0.3, 0) - corner + (kT - 0.05) * out), b);
}
BENCHMARK(BM_BoxCornerOnCylinderRim);

}  // namespace

BENCHMARK_MAIN();
