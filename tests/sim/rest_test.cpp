// Hulls at rest: a convex hull resting flat on a plane rests like a box does (issue: the
// shipped torus sank 11 mm into a plane, jittered and crept, held by one touching vertex
// and three speculative ones above it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "scene_text.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

// Scenes here resolve their mesh files in the assets folder.
Model Load(const std::string& yaml) { return test::LoadModel(yaml, test::kAssetsDir); }

// Lowest point of body i's collision hull in world coordinates (unit: m).
double LowestHullPoint(const World& w, size_t i) {
  const Body& b = w.model().bodies[i];
  const TriMesh& hull = *b.shape.mesh.hull;
  const BodyState& s = w.state().bodies[i];
  const Vec3 origin = w.OriginPosition(i);
  double lowest = 1e9;
  for (const Vec3& v : hull.vertices) lowest = std::min(lowest, (origin + s.q * v).y());
  return lowest;
}

struct RestFigures {
  double sink = 0;         // deepest the hull went below the support over the last second (m)
  double creep = 0;        // horizontal travel over the last second (m)
  double vy_min = 0, vy_max = 0;  // vertical speed range over the last second (m/s)
};

// The torus (R 0.4, tube 0.15, about Y: it lies flat) released 1 cm above a support whose top
// is at y = top, watched for `seconds`.
RestFigures TorusOn(const std::string& support, double top, double seconds) {
  const Model m = Load(R"(guidesim: 1
duration: 3
bodies:
  - name: support
    type: static
)" + support + R"(
  - name: torus
    shape: {mesh: {file: torus.ply}}
    position: [0, )" + std::to_string(top + 0.16) + R"(, 0]
)");
  World w(m);
  RestFigures f;
  f.vy_min = 1e9;
  f.vy_max = -1e9;
  test::Advance(w, seconds - 1.0);
  const Vec3 start = w.OriginPosition(1);
  test::Advance(w, 1.0, [&](const World& world) {
    f.sink = std::max(f.sink, top - LowestHullPoint(world, 1));
    const double vy = world.state().bodies[1].v.y();
    f.vy_min = std::min(f.vy_min, vy);
    f.vy_max = std::max(f.vy_max, vy);
  });
  const Vec3 d = w.OriginPosition(1) - start;
  f.creep = std::hypot(d.x(), d.z());
  return f;
}

TEST(rest, HullRestsFlatOnAPlaneLikeABox) {
  const RestFigures f = TorusOn("    shape: {plane: {normal: [0, 1, 0], offset: 0}}", 0.0, 3.0);
  std::printf("torus on a plane: sink %.3g mm, creep %.3g mm in 1 s, vy %.3g..%.3g m/s\n",
              1e3 * f.sink, 1e3 * f.creep, f.vy_min, f.vy_max);
  EXPECT_LT(f.sink, 0.5e-3);
  EXPECT_LT(f.creep, 0.1e-3);
  EXPECT_LT(f.vy_max - f.vy_min, 1e-3);
}

TEST(rest, HullRestsFlatOnABox) {
  const RestFigures f =
      TorusOn("    shape: {box: {size: [4, 0.2, 4]}}\n    position: [0, -0.1, 0]", 0.0, 3.0);
  std::printf("torus on a box: sink %.3g mm, creep %.3g mm in 1 s, vy %.3g..%.3g m/s\n",
              1e3 * f.sink, 1e3 * f.creep, f.vy_min, f.vy_max);
  EXPECT_LT(f.sink, 0.5e-3);
  EXPECT_LT(f.creep, 0.1e-3);
  EXPECT_LT(f.vy_max - f.vy_min, 1e-3);
}

}  // namespace
}  // namespace guidesim
