// CollisionWorld's errors (a Status, never an exception) and its pair dispatch: every pair of
// shape types that can touch gives contacts, from the lower body to the higher one.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "collision/collision.h"

namespace guidesim {
namespace {

Shape Sphere(double r) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = r;
  return s;
}
Shape Box(double half) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = Vec3::Constant(2 * half);
  return s;
}
Shape Capsule(double r, double len) {
  Shape s;
  s.kind = ShapeKind::kCapsule;
  s.radius = r;
  s.length = len;
  return s;
}
Shape Cylinder(double r, double len) {
  Shape s;
  s.kind = ShapeKind::kCylinder;
  s.radius = r;
  s.length = len;
  return s;
}
Shape Plane() {
  Shape s;
  s.kind = ShapeKind::kPlane;
  s.normal = Vec3(0, 1, 0);
  s.offset = 0;
  return s;
}
std::shared_ptr<TriMesh> CubeMesh(double half) {
  auto m = std::make_shared<TriMesh>();
  for (int i = 0; i < 8; ++i) {
    m->vertices.push_back(
        Vec3((i & 1) ? half : -half, (i & 2) ? half : -half, (i & 4) ? half : -half));
  }
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m->triangles.push_back({q[0], q[1], q[2]});
    m->triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}
Shape Hull(double half) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.collision = MeshRef::Collision::kHull;
  s.mesh.hull = CubeMesh(half);
  s.mesh.triangles = s.mesh.hull;
  return s;
}
// A static 4 m x 4 m floor of two triangles at y = 0, facing up.
Shape FloorMesh() {
  auto m = std::make_shared<TriMesh>();
  m->vertices = {Vec3(-2, 0, -2), Vec3(2, 0, -2), Vec3(2, 0, 2), Vec3(-2, 0, 2)};
  m->triangles = {{0, 2, 1}, {0, 3, 2}};
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.collision = MeshRef::Collision::kMesh;
  s.mesh.triangles = m;
  return s;
}

Body MakeBody(const std::string& name, const Shape& shape, bool is_static = false) {
  Body b;
  b.name = name;
  b.shape = shape;
  b.is_static = is_static;
  return b;
}

Model TwoSpheres() {
  Model m;
  m.bodies = {MakeBody("a", Sphere(0.5)), MakeBody("b", Sphere(0.5))};
  return m;
}

TEST(CollisionStatus, OnePosePerBody) {
  const Model m = TwoSpheres();
  CollisionWorld world(m);
  std::vector<Contact> out(1);  // a contact from before: left alone
  const Status s = world.FindContacts({CollisionPose{}}, {}, &out);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "FindContacts: one pose per body");
  EXPECT_EQ(out.size(), 1u);
}

TEST(CollisionStatus, MarginsAndActiveMustMatchTheBodies) {
  const Model m = TwoSpheres();
  CollisionWorld world(m);
  const std::vector<CollisionPose> poses(2);
  std::vector<Contact> out;
  ContactQuery q;
  q.margins = {0.1};
  EXPECT_EQ(world.FindContacts(poses, q, &out).message(),
            "FindContacts: margins must be empty or one per body");
  q.margins.clear();
  q.active = {1, 1, 1};
  EXPECT_EQ(world.FindContacts(poses, q, &out).message(),
            "FindContacts: active must be empty or one per body");
  EXPECT_TRUE(out.empty());
  q.active = {1, 1};
  const Status s = world.FindContacts(poses, q, &out);
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(out.size(), 1u);  // the two spheres at one point
}

// 100 spheres at one point: 4950 candidate pairs, over a budget of 1 per shape plus 4096.
TEST(CollisionStatus, PairBudgetIsAnErrorNamingTheLimit) {
  Model m;
  for (int i = 0; i < 100; ++i) m.bodies.push_back(MakeBody("s" + std::to_string(i), Sphere(0.5)));
  CollisionWorld world(m);
  const std::vector<CollisionPose> poses(100);
  ContactQuery q;
  q.pairs_per_shape = 1;
  std::vector<Contact> out;
  const Status s = world.FindContacts(poses, q, &out);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "more than 4196 pairs of shapes touching or near each other (the limit is 1 per "
            "shape, plus 4096): are bodies placed inside each other? ('s0' and 's99' are one "
            "such pair)");
  EXPECT_TRUE(out.empty()) << "no contacts once the budget ran out";
  // The same query again, and without a limit: the world is not left in a broken state.
  EXPECT_FALSE(world.FindContacts(poses, q, &out).ok());
  q.pairs_per_shape = 0;
  const Status unlimited = world.FindContacts(poses, q, &out);
  EXPECT_TRUE(unlimited.ok()) << unlimited.message();
  EXPECT_EQ(out.size(), 4950u);
}

// Each dynamic shape kind against each other one (and a hull, a plane and a static mesh),
// overlapping by 1 cm: the dispatch must reach a routine that finds the contact, whichever
// body comes first.
TEST(PairDispatch, EveryPairOfShapeKindsTouches) {
  const std::vector<std::pair<std::string, Shape>> kinds = {{"sphere", Sphere(0.25)},
                                                            {"box", Box(0.25)},
                                                            {"capsule", Capsule(0.25, 0.3)},
                                                            {"cylinder", Cylinder(0.25, 0.3)},
                                                            {"hull", Hull(0.25)}};
  // Half the height of each shape above its centre, along Y (capsules and cylinders stand).
  const std::vector<double> half_height = {0.25, 0.25, 0.4, 0.15, 0.25};
  for (size_t i = 0; i < kinds.size(); ++i) {
    for (size_t j = 0; j < kinds.size(); ++j) {
      for (bool lower_first : {true, false}) {
        Model m;
        m.bodies = {MakeBody("lower", kinds[i].second), MakeBody("upper", kinds[j].second)};
        if (!lower_first) std::swap(m.bodies[0], m.bodies[1]);
        CollisionWorld world(m);
        const double gap = -0.01;
        std::vector<CollisionPose> poses(2);
        const int lower = lower_first ? 0 : 1;
        poses[lower].position = Vec3(0, 0, 0);
        poses[1 - lower].position = Vec3(0, half_height[i] + half_height[j] + gap, 0);
        std::vector<Contact> out;
        const Status s = world.FindContacts(poses, {}, &out);
        const std::string what = kinds[i].first + " under " + kinds[j].first +
                                 (lower_first ? " (lower first)" : " (upper first)");
        ASSERT_TRUE(s.ok()) << what << ": " << s.message();
        ASSERT_FALSE(out.empty()) << what;
        for (const Contact& c : out) {
          EXPECT_EQ(c.body_a, 0) << what;
          EXPECT_EQ(c.body_b, 1) << what;
          // From a to b: up when the lower body is a.
          EXPECT_GT(c.normal.y() * (lower_first ? 1 : -1), 0.99) << what;
          EXPECT_NEAR(c.separation, gap, 2e-3) << what;
        }
      }
    }
  }
  for (const Shape& ground : {Plane(), FloorMesh()}) {
    for (size_t j = 0; j < kinds.size(); ++j) {
      Model m;
      m.bodies = {MakeBody("ground", ground, /*is_static=*/true),
                  MakeBody("body", kinds[j].second)};
      CollisionWorld world(m);
      std::vector<CollisionPose> poses(2);
      poses[1].position = Vec3(0.1, half_height[j] - 0.01, -0.2);
      std::vector<Contact> out;
      const Status s = world.FindContacts(poses, {}, &out);
      const std::string what =
          kinds[j].first + " on a " + (ground.kind == ShapeKind::kPlane ? "plane" : "static mesh");
      ASSERT_TRUE(s.ok()) << what << ": " << s.message();
      ASSERT_FALSE(out.empty()) << what;
      for (const Contact& c : out) {
        EXPECT_EQ(c.body_a, 0) << what;
        EXPECT_NEAR(c.normal.y(), 1.0, 1e-6) << what;
        EXPECT_NEAR(c.separation, -0.01, 1e-6) << what;
      }
    }
  }
}

// Planes and static meshes never collide with each other, nor with static bodies.
TEST(PairDispatch, StaticPairsGiveNothing) {
  Model m;
  m.bodies = {MakeBody("plane", Plane(), true), MakeBody("floor", FloorMesh(), true),
              MakeBody("box", Box(0.25), true)};
  CollisionWorld world(m);
  std::vector<Contact> out;
  const Status s = world.FindContacts(std::vector<CollisionPose>(3), {}, &out);
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace guidesim
