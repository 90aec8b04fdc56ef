// Mass properties of closed meshes (divergence theorem) against the analytic shapes.
#include "sim/mesh_mass.h"

#include <gtest/gtest.h>

#include <string>

#include "io/mesh.h"
#include "sim/mass.h"

namespace guidesim {
namespace {

TriMesh Asset(const std::string& name) {
  TriMesh mesh;
  const Status s =
      ReadMeshFile(std::string(GUIDESIM_SOURCE_DIR) + "/assets/" + name, Vec3::Ones(), &mesh);
  EXPECT_TRUE(s.ok()) << s.message();
  return mesh;
}

// A box of edge lengths `size` centred at the origin, 12 outward triangles.
TriMesh BoxMesh(const Vec3& size) {
  TriMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 4 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                            (i & 1 ? 0.5 : -0.5) * size.z());
  }
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

Shape BoxShape(const Vec3& size) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = size;
  return s;
}

void ExpectMatNear(const Mat3& a, const Mat3& b, double tol) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << "\n" << a << "\nvs\n" << b;
}

TEST(mesh_mass, CubeMeshEqualsTheBoxShape) {
  const MassProperties mesh = MeshMassProperties(Asset("cube.obj"), 700);
  const MassProperties box = ShapeMassProperties(BoxShape(Vec3::Ones()), 700);
  EXPECT_NEAR(mesh.mass, box.mass, 1e-9);
  EXPECT_LT(mesh.com.norm(), 1e-9);
  ExpectMatNear(mesh.inertia, box.inertia, 1e-9);
}

TEST(mesh_mass, BoxOfUnequalSidesEqualsTheBoxShape) {
  const Vec3 size(0.3, 1.7, 2.2);
  const MassProperties mesh = MeshMassProperties(BoxMesh(size), 1000);
  const MassProperties box = ShapeMassProperties(BoxShape(size), 1000);
  EXPECT_NEAR(mesh.mass, box.mass, 1e-9);
  ExpectMatNear(mesh.inertia, box.inertia, 1e-9);
}

TEST(mesh_mass, TranslatedCubeHasItsCentreAtTheTranslation) {
  TriMesh cube = Asset("cube.obj");
  const Vec3 t(3.5, -120.25, 1000.0);
  for (Vec3& v : cube.vertices) v += t;
  const MassProperties p = MeshMassProperties(cube, 1000);
  EXPECT_NEAR(p.mass, 1000, 1e-9);
  EXPECT_LT((p.com - t).norm(), 1e-9);
  // Inertia is about the centre of mass: unchanged by the translation.
  ExpectMatNear(p.inertia, Mat3::Identity() * (1000.0 / 6.0), 1e-7);
}

TEST(mesh_mass, RotatedBoxInertiaIsRotated) {
  const Vec3 size(1, 2, 3);
  const Mat3 R = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, -0.5).normalized())).toRotationMatrix();
  TriMesh box = BoxMesh(size);
  for (Vec3& v : box.vertices) v = R * v;
  const MassProperties p = MeshMassProperties(box, 500);
  const MassProperties ref = ShapeMassProperties(BoxShape(size), 500);
  EXPECT_NEAR(p.mass, ref.mass, 1e-9);
  EXPECT_LT(p.com.norm(), 1e-12);
  ExpectMatNear(p.inertia, R * ref.inertia * R.transpose(), 1e-9);
  EXPECT_LT((p.inertia - p.inertia.transpose()).norm(), 1e-12);
}

TEST(mesh_mass, SphereMeshApproachesTheSphere) {
  // Icosphere of 1280 triangles, radius 0.5: its volume is 0.86% short of the sphere's, and
  // its inertia a little more (the missing volume is at the largest radius).
  const TriMesh sphere = Asset("sphere.stl");
  const MassProperties p = MeshMassProperties(sphere, 1000);
  const double r = 0.5, exact_mass = 1000 * 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(p.mass, exact_mass, 0.01 * exact_mass);
  EXPECT_LT(p.com.norm(), 1e-9);
  // Against the sphere of the same mass: I = 2/5 m r^2 on every axis, no products.
  const double i = 0.4 * p.mass * r * r;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.inertia(k, k), i, 0.01 * i);
  EXPECT_LT(std::abs(p.inertia(0, 1)) + std::abs(p.inertia(1, 2)) + std::abs(p.inertia(0, 2)),
            1e-3 * i);
}

TEST(mesh_mass, InsideOutMeshHasNoMass) {
  TriMesh cube = Asset("cube.obj");
  FlipTriangles(&cube);
  EXPECT_EQ(MeshMassProperties(cube, 1000).mass, 0);
  EXPECT_EQ(MeshMassProperties(TriMesh{}, 1000).mass, 0);
}

TEST(mesh_mass, HullShapeWeighsAsItsHull) {
  // A torus with collision: hull behaves, and weighs, as its convex hull.
  auto torus = std::make_shared<TriMesh>(Asset("torus.ply"));
  auto hull = std::make_shared<TriMesh>();
  ASSERT_TRUE(ConvexHull(torus->vertices, hull.get()).ok());
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.triangles = torus;
  s.mesh.hull = hull;
  const MassProperties as_hull = ShapeMassProperties(s, 1000);
  EXPECT_NEAR(as_hull.mass, MeshMassProperties(*hull, 1000).mass, 1e-12);
  EXPECT_GT(as_hull.mass, 1.3 * MeshMassProperties(*torus, 1000).mass);
  // In a compound, moved and turned like any child.
  Shape compound;
  compound.kind = ShapeKind::kCompound;
  ShapeChild child;
  child.shape = s;
  child.position = Vec3(1, 0, 0);
  compound.children.push_back(child);
  const MassProperties c = ShapeMassProperties(compound, 1000);
  EXPECT_NEAR(c.mass, as_hull.mass, 1e-12);
  EXPECT_LT((c.com - Vec3(1, 0, 0) - as_hull.com).norm(), 1e-12);
  // Without loaded geometry: nothing.
  Shape empty;
  empty.kind = ShapeKind::kMesh;
  EXPECT_EQ(ShapeMassProperties(empty, 1000).mass, 0);
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// The convex hull (qhull) of the cube mesh, as a `collision: hull` body uses it, has the
// mass properties of the box shape.
TEST(mesh_mass, HullOfTheCubeMeshEqualsTheBoxShape) {
  const TriMesh cube = Asset("cube.obj");
  TriMesh hull;
  ASSERT_TRUE(ConvexHull(cube.vertices, &hull).ok());
  const MassProperties h = MeshMassProperties(hull, 500);
  const MassProperties box = ShapeMassProperties(BoxShape(Vec3::Ones()), 500);
  EXPECT_NEAR(h.mass, box.mass, 1e-9);
  EXPECT_LT(h.com.norm(), 1e-9);
  ExpectMatNear(h.inertia, box.inertia, 1e-9);
}

}  // namespace
}  // namespace guidesim
