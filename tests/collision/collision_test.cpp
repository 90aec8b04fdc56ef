// CollisionWorld against analytic answers.
#include "collision/collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

namespace guidesim {
namespace {

constexpr double kTol = 1e-9;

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
Shape Plane(const Vec3& n, double offset) {
  Shape s;
  s.kind = ShapeKind::kPlane;
  s.normal = n;
  s.offset = offset;
  return s;
}
std::shared_ptr<TriMesh> CubeMesh(double half) {
  auto m = std::make_shared<TriMesh>();
  for (int i = 0; i < 8; ++i) {
    m->vertices.push_back(Vec3((i & 1) ? half : -half, (i & 2) ? half : -half,
                               (i & 4) ? half : -half));
  }
  // Two CCW (outward) triangles per face.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m->triangles.push_back({q[0], q[1], q[2]});
    m->triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}
Shape Hull(std::shared_ptr<TriMesh> m) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.collision = MeshRef::Collision::kHull;
  s.mesh.hull = m;
  s.mesh.triangles = m;
  return s;
}
Shape MeshShape(std::shared_ptr<TriMesh> m) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.collision = MeshRef::Collision::kMesh;
  s.mesh.triangles = m;
  return s;
}
// A heightfield grid over [x0, x0 + n d] x [z0, z0 + n d], CCW seen from above (+y).
std::shared_ptr<TriMesh> Grid(int n, double d, double x0, double z0,
                              double (*height)(int, int)) {
  auto m = std::make_shared<TriMesh>();
  for (int i = 0; i <= n; ++i) {
    for (int k = 0; k <= n; ++k) m->vertices.push_back(Vec3(x0 + i * d, height(i, k), z0 + k * d));
  }
  auto id = [n](int i, int k) { return i * (n + 1) + k; };
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      // Seen from +y with x right and z down the screen... check the winding by the normal.
      m->triangles.push_back({id(i, k), id(i, k + 1), id(i + 1, k)});
      m->triangles.push_back({id(i + 1, k), id(i, k + 1), id(i + 1, k + 1)});
    }
  }
  return m;
}
double Bump(int i, int k) { return (i == 2 && k == 2) ? 0.5 : 0.0; }

Quat Rot(double deg, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(DegToRad(deg), axis.normalized()));
}

struct Scene {
  Model model;
  std::vector<CollisionPose> poses;
  ContactQuery query;
  std::unique_ptr<CollisionWorld> world;

  int Add(const Shape& s, const Vec3& p = Vec3::Zero(), const Quat& q = Quat::Identity(),
          bool is_static = false) {
    Body b;
    b.name = "b" + std::to_string(model.bodies.size());
    b.shape = s;
    b.is_static = is_static;
    b.position = p;
    b.rotation = q;
    model.bodies.push_back(b);
    poses.push_back({p, q});
    return static_cast<int>(model.bodies.size()) - 1;
  }
  std::vector<Contact> Run() {
    if (!world) world = std::make_unique<CollisionWorld>(model);
    std::vector<Contact> out;
    const Status status = world->FindContacts(poses, query, &out);
    EXPECT_TRUE(status.ok()) << status.message();
    for (const Contact& c : out) {
      EXPECT_LT(c.body_a, c.body_b);
      EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
      EXPECT_NEAR((c.point_b - c.point_a).dot(c.normal), c.separation, 1e-9);
    }
    return out;
  }
};

void ExpectVec(const Vec3& got, const Vec3& want, double tol = 1e-9) {
  EXPECT_NEAR((got - want).norm(), 0.0, tol) << "got " << got.transpose() << " want "
                                              << want.transpose();
}

// True when some contact has point_b (or point_a) at p.
bool HasPoint(const std::vector<Contact>& cs, const Vec3& p, bool on_b, double tol = 1e-7) {
  for (const Contact& c : cs) {
    if (((on_b ? c.point_b : c.point_a) - p).norm() < tol) return true;
  }
  return false;
}

TEST(Sphere, Sphere) {
  Scene s;
  s.Add(Sphere(0.5), Vec3(0, 0, 0));
  s.Add(Sphere(0.5), Vec3(0, 0.9, 0));
  auto c = s.Run();
  ASSERT_EQ(c.size(), 1u);
  ExpectVec(c[0].normal, Vec3(0, 1, 0));
  EXPECT_NEAR(c[0].separation, -0.1, kTol);
  ExpectVec(c[0].point_a, Vec3(0, 0.5, 0));
  ExpectVec(c[0].point_b, Vec3(0, 0.4, 0));
}

TEST(Sphere, BoxFaceEdgeCorner) {
  {
    Scene s;
    s.Add(Box(1, 1, 1));
    s.Add(Sphere(0.5), Vec3(0.1, 0.9, -0.2));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(0, 1, 0));
    EXPECT_NEAR(c[0].separation, -0.1, kTol);
    ExpectVec(c[0].point_a, Vec3(0.1, 0.5, -0.2));
  }
  {
    Scene s;
    s.Add(Box(1, 1, 1));
    const Vec3 dir = Vec3(1, 1, 0).normalized();
    s.Add(Sphere(0.4), Vec3(0.5, 0.5, 0.1) + 0.3 * dir);
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, dir);
    EXPECT_NEAR(c[0].separation, -0.1, kTol);
    ExpectVec(c[0].point_a, Vec3(0.5, 0.5, 0.1));
  }
  {
    Scene s;
    s.Add(Sphere(0.4), Vec3(-0.5, -0.5, 0.5) + 0.3 * Vec3(-1, -1, 1).normalized());
    s.Add(Box(1, 1, 1));  // the box second: normal from the sphere to the box
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, -Vec3(-1, -1, 1).normalized());
    EXPECT_NEAR(c[0].separation, -0.1, kTol);
    ExpectVec(c[0].point_b, Vec3(-0.5, -0.5, 0.5));
  }
  {
    // Centre inside the box, nearest face +x.
    Scene s;
    s.Add(Box(1, 1, 1));
    s.Add(Sphere(0.1), Vec3(0.4, 0.1, 0));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(1, 0, 0));
    EXPECT_NEAR(c[0].separation, -0.2, kTol);
  }
}

TEST(Sphere, CapsuleAndCylinder) {
  {
    Scene s;
    s.Add(Capsule(0.2, 1.0));
    s.Add(Sphere(0.3), Vec3(0.45, 0.2, 0));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(1, 0, 0));
    EXPECT_NEAR(c[0].separation, -0.05, kTol);
    ExpectVec(c[0].point_a, Vec3(0.2, 0.2, 0));
  }
  {
    // Above the capsule's top cap.
    Scene s;
    s.Add(Capsule(0.2, 1.0));
    s.Add(Sphere(0.3), Vec3(0, 0.5 + 0.4, 0));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(0, 1, 0));
    EXPECT_NEAR(c[0].separation, -0.1, kTol);
  }
  {
    Scene s;
    s.Add(Cylinder(0.5, 1.0));
    s.Add(Sphere(0.3), Vec3(0.1, 0.75, 0));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(0, 1, 0));
    EXPECT_NEAR(c[0].separation, -0.05, kTol);
  }
}

TEST(Capsule, ParallelGivesTwoPoints) {
  Scene s;
  const Quat lying = Rot(90, Vec3(0, 0, 1));  // axis along x
  s.Add(Capsule(0.2, 1.0), Vec3(0, 0, 0), lying);
  s.Add(Capsule(0.2, 1.0), Vec3(0.3, 0.35, 0), lying);
  auto c = s.Run();
  ASSERT_EQ(c.size(), 2u);
  for (const Contact& k : c) {
    ExpectVec(k.normal, Vec3(0, 1, 0));
    EXPECT_NEAR(k.separation, -0.05, kTol);
  }
  EXPECT_TRUE(HasPoint(c, Vec3(-0.2, 0.2, 0), false));
  EXPECT_TRUE(HasPoint(c, Vec3(0.5, 0.2, 0), false));
}

TEST(Capsule, Crossed) {
  Scene s;
  s.Add(Capsule(0.2, 1.0), Vec3(0, 0, 0), Rot(90, Vec3(0, 0, 1)));
  s.Add(Capsule(0.2, 1.0), Vec3(0.1, 0.35, 0.05), Rot(90, Vec3(1, 0, 0)));
  auto c = s.Run();
  ASSERT_EQ(c.size(), 1u);
  ExpectVec(c[0].normal, Vec3(0, 1, 0));
  EXPECT_NEAR(c[0].separation, -0.05, kTol);
  ExpectVec(c[0].point_a, Vec3(0.1, 0.2, 0));
}

// The four corners (x, z) of a rectangle, as point_b / point_a at height y.
void ExpectRect(const std::vector<Contact>& c, double x0, double x1, double z0, double z1,
                double y, bool on_b) {
  ASSERT_EQ(c.size(), 4u);
  for (double x : {x0, x1}) {
    for (double z : {z0, z1}) {
      EXPECT_TRUE(HasPoint(c, Vec3(x, y, z), on_b)) << x << " " << y << " " << z;
    }
  }
}

TEST(Box, FaceFaceResting) {
  Scene s;
  s.Add(Box(1, 1, 1));
  s.Add(Box(1, 1, 1), Vec3(0.2, 0.95, 0.1));
  auto c = s.Run();
  ASSERT_EQ(c.size(), 4u);
  for (const Contact& k : c) {
    EXPECT_EQ(k.normal, Vec3(0, 1, 0));  // exactly the face normal
    EXPECT_NEAR(k.separation, -0.05, kTol);
  }
  ExpectRect(c, -0.3, 0.5, -0.4, 0.5, 0.5, false);
  ExpectRect(c, -0.3, 0.5, -0.4, 0.5, 0.45, true);
}

TEST(Box, FaceFaceBothOrders) {
  Scene s;
  s.Add(Box(1, 1, 1), Vec3(0, 0.95, 0));
  s.Add(Box(1, 1, 1));
  auto c = s.Run();
  ASSERT_EQ(c.size(), 4u);
  for (const Contact& k : c) {
    EXPECT_EQ(k.body_a, 0);
    ExpectVec(k.normal, Vec3(0, -1, 0));
    EXPECT_NEAR(k.separation, -0.05, kTol);
    EXPECT_NEAR(k.point_a.y(), 0.45, kTol);
    EXPECT_NEAR(k.point_b.y(), 0.5, kTol);
  }
}

TEST(Box, Rotated45OnTop) {
  {
    // Small top box wholly over the big one: its 4 bottom corners.
    Scene s;
    s.Add(Box(2, 1, 2));
    s.Add(Box(1, 1, 1), Vec3(0, 0.98, 0), Rot(45, Vec3(0, 1, 0)));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u);
    const double h = std::sqrt(0.5);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, -0.02, kTol);
    }
    for (const Vec3& p : {Vec3(h, 0.48, 0), Vec3(-h, 0.48, 0), Vec3(0, 0.48, h), Vec3(0, 0.48, -h)}) {
      EXPECT_TRUE(HasPoint(c, p, true)) << p.transpose();
    }
  }
  {
    // Same size: the overlap is an octagon, reduced to 4 points spanning it.
    Scene s;
    s.Add(Box(1, 1, 1));
    s.Add(Box(1, 1, 1), Vec3(0, 0.98, 0), Rot(45, Vec3(0, 1, 0)));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, -0.02, kTol);
      EXPECT_LE(std::abs(k.point_a.x()), 0.5 + kTol);
      EXPECT_LE(std::abs(k.point_a.z()), 0.5 + kTol);
      EXPECT_LE(std::abs(k.point_a.x()) + std::abs(k.point_a.z()), std::sqrt(0.5) + kTol);
    }
  }
}

TEST(Box, EdgeEdge) {
  Scene s;
  const double h = std::sqrt(0.5);
  s.Add(Box(1, 1, 1), Vec3(0, 0, 0), Rot(45, Vec3(0, 0, 1)));   // top edge along z at y = h
  s.Add(Box(1, 1, 1), Vec3(0.1, 2 * h - 0.02, 0.05), Rot(45, Vec3(1, 0, 0)));  // bottom edge along x
  auto c = s.Run();
  ASSERT_EQ(c.size(), 1u);
  ExpectVec(c[0].normal, Vec3(0, 1, 0), 1e-9);
  EXPECT_NEAR(c[0].separation, -0.02, kTol);
  ExpectVec(c[0].point_a, Vec3(0, h, 0.05), 1e-9);
  ExpectVec(c[0].point_b, Vec3(0, h - 0.02, 0.05), 1e-9);
}

TEST(Box, TiltedOnBoxGivesEdge) {
  // A box tilted 30 degrees about z resting on one bottom edge: 2 points on that edge.
  Scene s;
  s.Add(Box(4, 1, 4));
  const Quat q = Rot(30, Vec3(0, 0, 1));
  // The lowest edge is the one at local (-0.5, -0.5, z) rotated.
  const Vec3 low = q * Vec3(-0.5, -0.5, 0);
  s.Add(Box(1, 1, 1), Vec3(0, 0.5 - 0.01 - low.y(), 0), q);
  auto c = s.Run();
  ASSERT_EQ(c.size(), 2u);
  for (const Contact& k : c) {
    ExpectVec(k.normal, Vec3(0, 1, 0));
    EXPECT_NEAR(k.separation, -0.01, kTol);
    EXPECT_NEAR(std::abs(k.point_b.z()), 0.5, kTol);
  }
}

TEST(Plane, SphereCapsuleBox) {
  {
    Scene s;
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Sphere(0.5), Vec3(1, 0.45, 2));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(0, 1, 0));
    EXPECT_NEAR(c[0].separation, -0.05, kTol);
    ExpectVec(c[0].point_a, Vec3(1, 0, 2));
    ExpectVec(c[0].point_b, Vec3(1, -0.05, 2));
  }
  {
    Scene s;
    s.Add(Capsule(0.2, 1.0), Vec3(0, 0.19, 0), Rot(90, Vec3(0, 0, 1)));
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);  // plane second
    auto c = s.Run();
    ASSERT_EQ(c.size(), 2u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, -1, 0));
      EXPECT_NEAR(k.separation, -0.01, kTol);
    }
    EXPECT_TRUE(HasPoint(c, Vec3(0.5, -0.01, 0), false));
    EXPECT_TRUE(HasPoint(c, Vec3(-0.5, -0.01, 0), false));
  }
  {
    Scene s;
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Capsule(0.2, 1.0), Vec3(0, 0.69, 0));  // standing
    ASSERT_EQ(s.Run().size(), 1u);
  }
  {
    Scene s;
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Box(1, 0.5, 2), Vec3(3, 0.24, 0));
    auto c = s.Run();
    ExpectRect(c, 2.5, 3.5, -1, 1, -0.01, true);
    ExpectRect(c, 2.5, 3.5, -1, 1, 0, false);
    for (const Contact& k : c) EXPECT_NEAR(k.separation, -0.01, kTol);
  }
  {
    // A plane that is not through the origin and not horizontal: x <= 2 is solid.
    Scene s;
    s.Add(Plane(Vec3(1, 0, 0), 2), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Sphere(0.5), Vec3(2.4, 0, 0));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(1, 0, 0));
    EXPECT_NEAR(c[0].separation, -0.1, kTol);
  }
}

TEST(Plane, Cylinder) {
  {
    Scene s;
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Cylinder(0.5, 1.0), Vec3(0, 0.49, 0));  // upright
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, -0.01, kTol);
      EXPECT_NEAR(std::hypot(k.point_b.x(), k.point_b.z()), 0.5, kTol);
    }
  }
  {
    Scene s;
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Cylinder(0.5, 1.0), Vec3(0, 0.49, 0), Rot(90, Vec3(0, 0, 1)) * Rot(17, Vec3(0, 1, 0)));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 2u);
    for (const Contact& k : c) {
      EXPECT_NEAR(k.separation, -0.01, kTol);
      EXPECT_NEAR(std::abs(k.point_b.x()), 0.5, kTol);
      EXPECT_NEAR(k.point_b.z(), 0, kTol);
    }
  }
}

TEST(Hull, CubeOnPlaneAndAgainstBox) {
  auto cube = CubeMesh(0.5);
  {
    Scene s;
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Hull(cube), Vec3(0, 0.48, 0));
    auto c = s.Run();
    ExpectRect(c, -0.5, 0.5, -0.5, 0.5, -0.02, true);
    for (const Contact& k : c) EXPECT_NEAR(k.separation, -0.02, kTol);
  }
  // Hull against box and hull against hull give the box-box answers.
  for (int variant = 0; variant < 3; ++variant) {
    Scene s;
    s.Add(variant == 2 ? Hull(cube) : Box(1, 1, 1));
    s.Add(variant == 0 ? Box(1, 1, 1) : Hull(cube), Vec3(0.2, 0.95, 0.1));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u) << variant;
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, -0.05, kTol);
    }
    ExpectRect(c, -0.3, 0.5, -0.4, 0.5, 0.5, false);
    ExpectRect(c, -0.3, 0.5, -0.4, 0.5, 0.45, true);
  }
  {
    // Sphere against a hull face and a hull corner.
    Scene s;
    s.Add(Hull(cube));
    s.Add(Sphere(0.3), Vec3(0.1, 0.75, 0));
    s.Add(Sphere(0.4), Vec3(3, 0, 0));  // apart from everything
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(0, 1, 0));
    EXPECT_NEAR(c[0].separation, -0.05, kTol);
  }
}

TEST(Fcl, CapsuleAndCylinderOnBox) {
  {
    Scene s;
    s.Add(Box(4, 1, 4));
    s.Add(Capsule(0.2, 1.0), Vec3(0.3, 0.69, 0.2), Rot(90, Vec3(1, 0, 0)));  // along z
    auto c = s.Run();
    ASSERT_EQ(c.size(), 2u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0), 1e-12);
      EXPECT_NEAR(k.separation, -0.01, 1e-6);
    }
    EXPECT_TRUE(HasPoint(c, Vec3(0.3, 0.49, 0.7), true, 1e-6));
    EXPECT_TRUE(HasPoint(c, Vec3(0.3, 0.49, -0.3), true, 1e-6));
  }
  {
    Scene s;
    s.Add(Box(4, 1, 4));
    s.Add(Cylinder(0.3, 0.6), Vec3(0.1, 0.79, 0));  // upright
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0), 1e-12);
      EXPECT_NEAR(k.separation, -0.01, 1e-6);
      EXPECT_NEAR(std::hypot(k.point_b.x() - 0.1, k.point_b.z()), 0.3, 1e-6);
    }
  }
  {
    Scene s;
    s.Add(Cylinder(0.3, 1.0), Vec3(0, 0.79, 0), Rot(90, Vec3(1, 0, 0)));  // lying, first
    s.Add(Box(4, 1, 4), Vec3(0, 0, 0));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 2u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, -1, 0), 1e-12);
      EXPECT_NEAR(k.separation, -0.01, 1e-6);
    }
  }
}

TEST(Compound, PerChildContacts) {
  Shape comp;
  comp.kind = ShapeKind::kCompound;
  comp.children.push_back({Sphere(0.25), Vec3(-1, 0, 0), Quat::Identity()});
  comp.children.push_back({Box(0.5, 0.5, 0.5), Vec3(1, 0, 0), Rot(90, Vec3(0, 1, 0))});
  Scene s;
  s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
  s.Add(comp, Vec3(0, 0.24, 0));
  auto c = s.Run();
  ASSERT_EQ(c.size(), 5u);  // the sphere first (child 0), then the box's 4 corners
  ExpectVec(c[0].point_b, Vec3(-1, -0.01, 0));
  for (const Contact& k : c) EXPECT_NEAR(k.separation, -0.01, kTol);
  for (size_t i = 1; i < 5; ++i) EXPECT_NEAR(std::abs(c[i].point_b.x() - 1), 0.25, kTol);

  // Two compounds: one manifold per child pair.
  Scene t;
  t.Add(comp, Vec3(0, 0, 0));
  t.Add(comp, Vec3(0, 0.49, 0));
  auto d = t.Run();
  ASSERT_EQ(d.size(), 5u);  // sphere-sphere, box-box (4)
  EXPECT_NEAR(d[0].separation, -0.01, kTol);
  for (const Contact& k : d) ExpectVec(k.normal, Vec3(0, 1, 0));
}

TEST(Compound, RotatedBodyAndChild) {
  // Body rotated 90 degrees about y: the child at local +x sits at world -z.
  Shape comp;
  comp.kind = ShapeKind::kCompound;
  comp.children.push_back({Sphere(0.25), Vec3(1, 0, 0), Quat::Identity()});
  Scene s;
  s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
  s.Add(comp, Vec3(0, 0.2, 0), Rot(90, Vec3(0, 1, 0)));
  auto c = s.Run();
  ASSERT_EQ(c.size(), 1u);
  ExpectVec(c[0].point_b, Vec3(0, -0.05, -1));
}

TEST(Mesh, SphereAndBoxOnQuad) {
  auto quad = std::make_shared<TriMesh>();
  quad->vertices = {Vec3(-2, 0, -2), Vec3(-2, 0, 2), Vec3(2, 0, 2), Vec3(2, 0, -2)};
  quad->triangles = {{0, 1, 2}, {0, 2, 3}};  // CCW seen from +y
  {
    Scene s;
    s.Add(MeshShape(quad), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Sphere(0.5), Vec3(0.3, 0.45, 0.7));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, Vec3(0, 1, 0));
    EXPECT_NEAR(c[0].separation, -0.05, kTol);
    ExpectVec(c[0].point_a, Vec3(0.3, 0, 0.7));
  }
  {
    // On the shared diagonal: still one point per triangle at most, same depth.
    Scene s;
    s.Add(MeshShape(quad), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Box(1, 1, 1), Vec3(0.1, 0.49, 0.2));
    auto c = s.Run();
    ExpectRect(c, -0.4, 0.6, -0.3, 0.7, -0.01, true);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, -0.01, kTol);
    }
  }
  {
    // From below (behind the one-sided quad) nothing, and the mesh body moved by its pose.
    Scene s;
    s.Add(MeshShape(quad), Vec3(0, 1, 0), Quat::Identity(), true);
    s.Add(Sphere(0.5), Vec3(0, 0.45, 0));
    s.Add(Sphere(0.5), Vec3(1, 1.45, 0));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].body_b, 2);
    EXPECT_NEAR(c[0].separation, -0.05, kTol);
  }
}

TEST(Mesh, CylinderHullCapsuleOnQuad) {
  auto quad = std::make_shared<TriMesh>();
  quad->vertices = {Vec3(-2, 0, -2), Vec3(-2, 0, 2), Vec3(2, 0, 2), Vec3(2, 0, -2)};
  quad->triangles = {{0, 1, 2}, {0, 2, 3}};
  {
    Scene s;
    s.Add(MeshShape(quad), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Cylinder(0.3, 0.6), Vec3(0.5, 0.29, 0.3));  // upright (FCL normal, own manifold)
    auto c = s.Run();
    ASSERT_GE(c.size(), 3u);
    ASSERT_LE(c.size(), 4u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0), 1e-12);
      EXPECT_NEAR(k.separation, -0.01, 1e-6);
      // On the rim, or where the quad's diagonal cuts the base (clipped per triangle).
      EXPECT_LE(std::hypot(k.point_b.x() - 0.5, k.point_b.z() - 0.3), 0.3 + 1e-6);
      EXPECT_GE(std::hypot(k.point_b.x() - 0.5, k.point_b.z() - 0.3), 0.25);
    }
  }
  {
    Scene s;
    s.Add(MeshShape(quad), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Hull(CubeMesh(0.25)), Vec3(-0.5, 0.24, 0.5), Rot(30, Vec3(0, 1, 0)));
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, -0.01, kTol);
      EXPECT_NEAR((k.point_b - Vec3(-0.5, -0.01, 0.5)).norm(), 0.25 * std::sqrt(2.0), kTol);
    }
  }
  {
    // A capsule standing on its end, and one lying on the quad.
    Scene s;
    s.Add(MeshShape(quad), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Capsule(0.2, 1.0), Vec3(1, 0.69, 1));
    s.Add(Capsule(0.2, 1.0), Vec3(-1, 0.19, 1), Rot(90, Vec3(0, 0, 1)));  // off the diagonal
    auto c = s.Run();
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c[0].body_b, 1);
    ExpectVec(c[0].point_b, Vec3(1, -0.01, 1));
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, -0.01, kTol);
    }
  }
}

TEST(Mesh, BumpyGrid) {
  // A 4x4 grid of 1 m cells with the vertex (2, 2) raised by 0.5.
  auto grid = Grid(4, 1.0, 0, 0, Bump);
  // Make sure the triangles face +y.
  for (auto& t : grid->triangles) {
    const Vec3 n = (grid->vertices[t[1]] - grid->vertices[t[0]])
                       .cross(grid->vertices[t[2]] - grid->vertices[t[0]]);
    if (n.y() < 0) std::swap(t[1], t[2]);
  }
  // The triangle (1,2)-(2,3)... pick the one with vertices (2,2) (2,1)... : find the triangle
  // under the point (2.3, 2.2) and check against its plane.
  const Vec3 probe(2.3, 0, 2.2);
  int tri = -1;
  for (size_t i = 0; i < grid->triangles.size(); ++i) {
    const auto& t = grid->triangles[i];
    auto in = [&](const Vec3& p) {
      for (int e = 0; e < 3; ++e) {
        const Vec3& a = grid->vertices[t[e]];
        const Vec3& b = grid->vertices[t[(e + 1) % 3]];
        const double cr = (b.z() - a.z()) * (p.x() - a.x()) - (b.x() - a.x()) * (p.z() - a.z());
        if (cr < 0) return false;
      }
      return true;
    };
    if (in(probe)) tri = static_cast<int>(i);
  }
  ASSERT_GE(tri, 0);
  const auto& t = grid->triangles[tri];
  const Vec3 a = grid->vertices[t[0]], b = grid->vertices[t[1]], c = grid->vertices[t[2]];
  const Vec3 n = (b - a).cross(c - a).normalized();
  ASSERT_GT(std::abs(n.x()) + std::abs(n.z()), 0.1);  // a tilted triangle
  // The point of the triangle plane above the probe, and a sphere touching it along n.
  const double y = a.y() - (n.x() * (probe.x() - a.x()) + n.z() * (probe.z() - a.z())) / n.y();
  const Vec3 surface(probe.x(), y, probe.z());
  const double r = 0.1;
  Scene s;
  s.Add(MeshShape(grid), Vec3::Zero(), Quat::Identity(), true);
  s.Add(Sphere(r), surface + (r - 0.02) * n);
  auto cs = s.Run();
  ASSERT_EQ(cs.size(), 1u);
  ExpectVec(cs[0].normal, n);
  EXPECT_NEAR(cs[0].separation, -0.02, kTol);
  ExpectVec(cs[0].point_a, surface);

  // A box on the flat part of the same grid.
  Scene s2;
  s2.Add(MeshShape(grid), Vec3::Zero(), Quat::Identity(), true);
  s2.Add(Box(0.8, 0.4, 0.8), Vec3(0.5, 0.19, 3.5));
  auto cb = s2.Run();
  ExpectRect(cb, 0.1, 0.9, 3.1, 3.9, -0.01, true);
  for (const Contact& k : cb) EXPECT_NEAR(k.separation, -0.01, kTol);
}

TEST(Mesh, RampAndCapsule) {
  // A ramp: a quad tilted 30 degrees about z, facing up.
  const Quat tilt = Rot(30, Vec3(0, 0, 1));
  auto ramp = std::make_shared<TriMesh>();
  for (const Vec3& v : {Vec3(-3, 0, -3), Vec3(-3, 0, 3), Vec3(3, 0, 3), Vec3(3, 0, -3)}) {
    ramp->vertices.push_back(tilt * v);
  }
  ramp->triangles = {{0, 1, 2}, {0, 2, 3}};
  const Vec3 n = tilt * Vec3(0, 1, 0);
  const Vec3 on = tilt * Vec3(0.7, 0, 0.4);
  {
    Scene s;
    s.Add(MeshShape(ramp), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Sphere(0.5), on + 0.45 * n);
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    ExpectVec(c[0].normal, n);
    EXPECT_NEAR(c[0].separation, -0.05, kTol);
    ExpectVec(c[0].point_a, on);
  }
  {
    // A capsule lying on the ramp across the diagonal: 2 points.
    Scene s;
    s.Add(MeshShape(ramp), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Capsule(0.2, 1.0), on + 0.19 * n, tilt * Rot(90, Vec3(1, 0, 0)));
    auto c = s.Run();
    // Both ends, and where the capsule crosses the quad's diagonal (shared by 2 triangles).
    ASSERT_EQ(c.size(), 3u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, n);
      EXPECT_NEAR(k.separation, -0.01, kTol);
    }
    const Vec3 axis = tilt * Vec3(0, 0, 1);
    EXPECT_TRUE(HasPoint(c, on - 0.01 * n + 0.5 * axis, true));
    EXPECT_TRUE(HasPoint(c, on + 0.5 * axis, false));
    EXPECT_TRUE(HasPoint(c, on - 0.01 * n - 0.5 * axis, true));
  }
}

TEST(Speculative, WithinMarginOnly) {
  {
    Scene s;
    s.Add(Sphere(0.5));
    s.Add(Sphere(0.5), Vec3(1.05, 0, 0));
    s.query.margins = {0.03, 0.03};
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].separation, 0.05, kTol);
    ExpectVec(c[0].point_a, Vec3(0.5, 0, 0));
    ExpectVec(c[0].point_b, Vec3(0.55, 0, 0));
    s.query.margins = {0.02, 0.02};
    EXPECT_TRUE(s.Run().empty());
  }
  {
    Scene s;
    s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
    s.Add(Box(1, 1, 1), Vec3(0, 0.52, 0));
    s.query.margins = {0, 0.05};
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u);
    for (const Contact& k : c) EXPECT_NEAR(k.separation, 0.02, kTol);
    s.query.margins = {0, 0.01};
    EXPECT_TRUE(s.Run().empty());
  }
  {
    Scene s;
    s.Add(Box(1, 1, 1));
    s.Add(Box(1, 1, 1), Vec3(0.3, 1.03, 0));
    s.query.margins = {0.02, 0.02};
    auto c = s.Run();
    ASSERT_EQ(c.size(), 4u);
    for (const Contact& k : c) {
      ExpectVec(k.normal, Vec3(0, 1, 0));
      EXPECT_NEAR(k.separation, 0.03, kTol);
    }
    s.query.margins = {0.01, 0.01};
    EXPECT_TRUE(s.Run().empty());
  }
  {
    // Boxes corner to corner: the exact distance, not the separating-axis bound.
    Scene s;
    s.Add(Box(1, 1, 1));
    const Vec3 d = Vec3(1, 1, 1).normalized();
    s.Add(Box(1, 1, 1), Vec3(1, 1, 1) + 0.04 * d);
    s.query.margins = {0.025, 0.025};
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].separation, 0.04, 1e-6);
    s.query.margins = {0.015, 0.015};
    EXPECT_TRUE(s.Run().empty());
  }
  {
    // Capsule near a box (FCL distance).
    Scene s;
    s.Add(Box(1, 1, 1));
    s.Add(Capsule(0.2, 1.0), Vec3(0, 0.5 + 0.2 + 0.5 + 0.03, 0));
    s.query.margins = {0.02, 0.02};
    auto c = s.Run();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].separation, 0.03, 1e-6);
    ExpectVec(c[0].normal, Vec3(0, 1, 0), 1e-6);
    s.query.margins = {0.01, 0.01};
    EXPECT_TRUE(s.Run().empty());
  }
}

TEST(Filter, InactiveIgnoredStatic) {
  Scene s;
  s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
  s.Add(Box(1, 1, 1), Vec3(0, 0.45, 0));
  s.Add(Box(1, 1, 1), Vec3(0, 1.4, 0));
  s.Add(Box(1, 1, 1), Vec3(5, 0.45, 0), Quat::Identity(), true);  // static on the plane
  s.Add(Box(1, 1, 1), Vec3(5, 1.4, 0), Quat::Identity(), true);   // static on static
  EXPECT_EQ(s.Run().size(), 8u);  // plane-1 and 1-2, no static-static pairs
  s.query.active = {1, 0, 1, 1, 1};
  auto c = s.Run();
  EXPECT_TRUE(c.empty());  // body 2 floats in the air without body 1
  s.query.active = {};
  s.world->IgnorePair(2, 1);
  c = s.Run();
  ASSERT_EQ(c.size(), 4u);
  for (const Contact& k : c) EXPECT_EQ(k.body_b, 1);
  s.world->IgnorePair(0, 1);
  EXPECT_TRUE(s.Run().empty());
}

TEST(Determinism, SameInputsSameOutput) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Scene s;
  s.Add(Plane(Vec3(0, 1, 0), 0), Vec3::Zero(), Quat::Identity(), true);
  const Shape shapes[] = {Box(0.5, 0.4, 0.6), Sphere(0.3), Capsule(0.2, 0.5),
                          Cylinder(0.25, 0.5), Hull(CubeMesh(0.3))};
  for (int i = 0; i < 150; ++i) {
    const Vec3 p(2 * u(rng), 0.2 + 2 * (u(rng) + 1), 2 * u(rng));
    const Quat q = Quat(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    s.Add(shapes[i % 5], p, q);
  }
  s.query.margins.assign(s.model.bodies.size(), 0.02);
  auto a = s.Run();
  auto b = s.Run();
  CollisionWorld fresh(s.model);
  std::vector<Contact> c;
  ASSERT_TRUE(fresh.FindContacts(s.poses, s.query, &c).ok());
  ASSERT_GT(a.size(), 50u);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (size_t i = 0; i < a.size(); ++i) {
    for (const auto* o : {&b[i], &c[i]}) {
      EXPECT_EQ(a[i].body_a, o->body_a);
      EXPECT_EQ(a[i].body_b, o->body_b);
      EXPECT_EQ(a[i].normal, o->normal);
      EXPECT_EQ(a[i].point_a, o->point_a);
      EXPECT_EQ(a[i].point_b, o->point_b);
      EXPECT_EQ(a[i].separation, o->separation);
    }
  }
  for (size_t i = 1; i < a.size(); ++i) {
    EXPECT_TRUE(a[i - 1].body_a < a[i].body_a ||
                (a[i - 1].body_a == a[i].body_a && a[i - 1].body_b <= a[i].body_b));
  }
}

}  // namespace
}  // namespace guidesim
