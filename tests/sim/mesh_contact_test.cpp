// Contacts with static triangle meshes (collision: mesh) and with hulls.
#include <gtest/gtest.h>

#include <cstdio>

#include "scene_text.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

// Scenes here resolve their mesh files in the assets folder.
Model Load(const std::string& yaml) { return test::LoadModel(yaml, test::kAssetsDir); }

using test::Advance;

// A box dropped on the bumpy triangle-mesh floor (bumps of a few cm) comes to rest on it:
// it sinks less than 1 mm below the surface and settles under 1 cm/s. The floor's height
// under the box is read from the mesh itself.
// Settled after 3 s (0.0015 m/s, 0.010 rad/s with three sweeps at 200 Hz; with one sweep at
// 125 Hz, ratio 2, it rocked on the bumps until about 4 s, so it was judged at 5 s).
TEST(mesh_contacts, BoxSettlesOnATriangleMeshFloor) {
  const Model m = Load(R"(guidesim: 1
duration: 3
bodies:
  - name: floor
    type: static
    shape: {mesh: {file: floor_bumps.obj, collision: mesh}}
  - name: box
    shape: {box: {size: [0.5, 0.3, 0.5]}}
    position: [0.3, 0.6, -0.2]
)");
  ASSERT_EQ(m.bodies.size(), 2u);
  World w(m);
  Advance(w, 3.0);
  const BodyState& b = w.state().bodies[1];
  EXPECT_LT(b.v.norm(), 0.01);
  EXPECT_LT(b.w.norm(), 0.05);
  // Lowest corner of the box against the floor's surface below it (ray down through the
  // triangles of the mesh).
  const TriMesh& floor = *m.bodies[0].shape.mesh.triangles;
  double worst = 1e9;
  for (int i = 0; i < 8; ++i) {
    const Vec3 local(((i & 1) ? 0.25 : -0.25), ((i & 2) ? 0.15 : -0.15), ((i & 4) ? 0.25 : -0.25));
    const Vec3 p = b.x + b.q * local;
    for (const auto& t : floor.triangles) {
      const Vec3 &A = floor.vertices[t[0]], &B = floor.vertices[t[1]], &C = floor.vertices[t[2]];
      // Barycentric test in the XZ plane, then the height of the triangle's plane there.
      const double d = (B.z() - C.z()) * (A.x() - C.x()) + (C.x() - B.x()) * (A.z() - C.z());
      const double l1 = ((B.z() - C.z()) * (p.x() - C.x()) + (C.x() - B.x()) * (p.z() - C.z())) / d;
      const double l2 = ((C.z() - A.z()) * (p.x() - C.x()) + (A.x() - C.x()) * (p.z() - C.z())) / d;
      const double l3 = 1 - l1 - l2;
      if (l1 < 0 || l2 < 0 || l3 < 0) continue;
      const double y = l1 * A.y() + l2 * B.y() + l3 * C.y();
      worst = std::min(worst, p.y() - y);
    }
  }
  std::printf("box on mesh floor: lowest corner %.3g m from the surface, speed %.3g m/s\n", worst,
              b.v.norm());
  EXPECT_GT(worst, -1e-3);  // sinks less than 1 mm
  EXPECT_LT(worst, 0.05);   // and it is on the floor, not floating (corners may bridge bumps)
}

// A sphere released on the mesh ramp (25 degrees, top at x = 2, y = 1.865) rolls down to
// the bottom and onto the floor beyond its foot.
TEST(mesh_contacts, SphereRollsDownAMeshRamp) {
  const Model m = Load(R"(guidesim: 1
duration: 3
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
  - name: ramp
    type: static
    shape: {mesh: {file: ramp.obj, collision: mesh}}
  - name: ball
    shape: {sphere: {radius: 0.2}}
    position: [1.5, 1.8, 0]
)");
  ASSERT_EQ(m.bodies.size(), 3u);
  World w(m);
  Advance(w, 0.3);
  const double x_early = w.state().bodies[2].x.x();
  Advance(w, 2.2);
  const BodyState& b = w.state().bodies[2];
  std::printf("ball on ramp: x from 1.5 to %.3f (after 0.3 s: %.3f), y %.3f\n", b.x.x(), x_early,
              b.x.y());
  EXPECT_LT(x_early, 1.5);          // it is moving down the slope
  EXPECT_LT(b.x.x(), -2.0);         // past the foot of the ramp
  EXPECT_NEAR(b.x.y(), 0.2, 2e-3);  // rolling on the floor
  EXPECT_LT(b.v.x(), -1.0);         // still rolling away
}

// A convex-hull body (the cube mesh) rests on a plane like the box shape.
TEST(mesh_contacts, HullBodyRestsLikeABox) {
  const Model m = Load(R"(guidesim: 1
duration: 2
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
  - name: cube
    shape: {mesh: {file: cube.obj}}
    position: [0, 0.7, 0]
    rotation: {axis: [0, 1, 0], angle: 30}
)");
  World w(m);
  Advance(w, 2.0);
  const BodyState& b = w.state().bodies[1];
  EXPECT_NEAR(b.x.y(), 0.5, 1e-3);
  EXPECT_LT(b.v.norm(), 1e-3);
  EXPECT_GT((b.q * Vec3::UnitY()).y(), 1 - 1e-6);  // landed flat: its up axis is still up
}

}  // namespace
}  // namespace guidesim
