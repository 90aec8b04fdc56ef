// Mesh files (assimp), welding, closedness and convex hulls (qhull), on the committed assets
// (assets/, written by scripts/make-assets.py). All tests sit in the suite `mesh`.
#include "io/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace guidesim {
namespace {

namespace fs = std::filesystem;

std::string Asset(const std::string& name) {
  return std::string(GUIDESIM_SOURCE_DIR) + "/assets/" + name;
}

TriMesh ReadOrDie(const std::string& name, const Vec3& scale = Vec3::Ones()) {
  TriMesh mesh;
  const std::string error = ReadMeshFile(Asset(name), scale, &mesh).message();
  EXPECT_EQ(error, "") << name;
  return mesh;
}

void Bounds(const TriMesh& mesh, Vec3* lo, Vec3* hi) {
  *lo = Vec3::Constant(1e300);
  *hi = Vec3::Constant(-1e300);
  for (const Vec3& v : mesh.vertices) {
    *lo = lo->cwiseMin(v);
    *hi = hi->cwiseMax(v);
  }
}

void ExpectBounds(const TriMesh& mesh, const Vec3& lo, const Vec3& hi, double tol = 1e-6) {
  Vec3 a, b;
  Bounds(mesh, &a, &b);
  EXPECT_TRUE(a.isApprox(lo, tol) || (a - lo).norm() < tol) << a.transpose();
  EXPECT_TRUE(b.isApprox(hi, tol) || (b - hi).norm() < tol) << b.transpose();
}

constexpr double kSphereVolume = 4.0 / 3.0 * kPi * 0.125;  // radius 0.5

TEST(mesh, ObjCube) {
  const TriMesh cube = ReadOrDie("cube.obj");
  EXPECT_EQ(cube.vertices.size(), 8u);
  EXPECT_EQ(cube.triangles.size(), 12u);
  ExpectBounds(cube, Vec3::Constant(-0.5), Vec3::Constant(0.5));
  EXPECT_TRUE(CheckTopology(cube).closed());
  EXPECT_NEAR(SignedVolume(cube), 1.0, 1e-12);
}

TEST(mesh, StlSphereIsWeldedByPosition) {
  // STL stores three separate corners per triangle: welding restores the shared vertices.
  const TriMesh sphere = ReadOrDie("sphere.stl");
  EXPECT_EQ(sphere.vertices.size(), 642u);
  EXPECT_EQ(sphere.triangles.size(), 1280u);
  ExpectBounds(sphere, Vec3::Constant(-0.5), Vec3::Constant(0.5), 1e-5);
  EXPECT_TRUE(CheckTopology(sphere).closed());
  EXPECT_GT(SignedVolume(sphere), 0.99 * kSphereVolume);
  EXPECT_LT(SignedVolume(sphere), kSphereVolume);
}

TEST(mesh, PlyTorus) {
  const TriMesh torus = ReadOrDie("torus.ply");
  EXPECT_EQ(torus.vertices.size(), 32u * 16u);
  EXPECT_EQ(torus.triangles.size(), 2u * 32u * 16u);
  ExpectBounds(torus, Vec3(-0.55, -0.15, -0.55), Vec3(0.55, 0.15, 0.55), 1e-5);
  EXPECT_TRUE(CheckTopology(torus).closed());
  const double exact = 2 * kPi * kPi * 0.4 * 0.15 * 0.15;
  EXPECT_NEAR(SignedVolume(torus), exact, 0.05 * exact);  // 32 x 16 facets: 3% small
}

TEST(mesh, GlbConeHasItsNodeTransformApplied) {
  // The file's cone has its base at y = 0 and apex at 0.8; its node moves it down by 0.4.
  const TriMesh cone = ReadOrDie("cone.glb");
  EXPECT_EQ(cone.vertices.size(), 34u);
  EXPECT_EQ(cone.triangles.size(), 64u);
  ExpectBounds(cone, Vec3(-0.3, -0.4, -0.3), Vec3(0.3, 0.4, 0.3), 1e-5);
  EXPECT_TRUE(CheckTopology(cone).closed());
  EXPECT_GT(SignedVolume(cone), 0);
}

TEST(mesh, ObjRampAndFloor) {
  const TriMesh ramp = ReadOrDie("ramp.obj");
  EXPECT_EQ(ramp.vertices.size(), 6u);
  EXPECT_EQ(ramp.triangles.size(), 8u);
  EXPECT_TRUE(CheckTopology(ramp).closed());
  const double h = 4 * std::tan(DegToRad(25));
  ExpectBounds(ramp, Vec3(-2, 0, -1), Vec3(2, h, 1), 1e-5);
  EXPECT_NEAR(SignedVolume(ramp), 0.5 * 4 * h * 2, 1e-4);

  const TriMesh floor = ReadOrDie("floor_bumps.obj");
  EXPECT_EQ(floor.vertices.size(), 41u * 41u);
  EXPECT_EQ(floor.triangles.size(), 2u * 40u * 40u);
  Vec3 lo, hi;
  Bounds(floor, &lo, &hi);
  EXPECT_NEAR(lo.x(), -10, 1e-9);
  EXPECT_NEAR(hi.z(), 10, 1e-9);
  EXPECT_LT(hi.y(), 0.07);
  EXPECT_GT(lo.y(), -0.07);
  const MeshTopology topo = CheckTopology(floor);
  EXPECT_FALSE(topo.closed());
  EXPECT_EQ(topo.open_edges, 4 * 40);  // its rim
  EXPECT_EQ(topo.flipped_edges, 0);
}

TEST(mesh, ScaleIsApplied) {
  const TriMesh uniform = ReadOrDie("cube.obj", Vec3::Constant(2));
  ExpectBounds(uniform, Vec3::Constant(-1), Vec3::Constant(1));
  EXPECT_NEAR(SignedVolume(uniform), 8, 1e-12);

  const TriMesh stretched = ReadOrDie("cube.obj", Vec3(1, 2, 3));
  ExpectBounds(stretched, Vec3(-0.5, -1, -1.5), Vec3(0.5, 1, 1.5));
  EXPECT_NEAR(SignedVolume(stretched), 6, 1e-12);

  // A mirroring scale keeps the triangles outward.
  const TriMesh mirrored = ReadOrDie("ramp.obj", Vec3(-1, 1, 1));
  EXPECT_GT(SignedVolume(mirrored), 0);
  EXPECT_TRUE(CheckTopology(mirrored).closed());
}

TEST(mesh, OpenBoxIsNotClosed) {
  const TriMesh box = ReadOrDie("test/open_box.obj");
  EXPECT_EQ(box.triangles.size(), 10u);
  const MeshTopology topo = CheckTopology(box);
  EXPECT_FALSE(topo.closed());
  EXPECT_EQ(topo.open_edges, 4);
  EXPECT_EQ(topo.non_manifold_edges, 0);
  EXPECT_EQ(topo.flipped_edges, 0);
}

TEST(mesh, FlippedTriangleIsDetected) {
  TriMesh cube = ReadOrDie("cube.obj");
  std::swap(cube.triangles[0][1], cube.triangles[0][2]);
  const MeshTopology topo = CheckTopology(cube);
  EXPECT_FALSE(topo.closed());
  EXPECT_EQ(topo.open_edges, 0);
  EXPECT_EQ(topo.flipped_edges, 3);
}

TEST(mesh, WeldMergesEqualPositionsAndDropsCollapsedTriangles) {
  TriMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(-0.0, 0, 0)};
  m.triangles = {{0, 1, 2}, {4, 2, 3}, {0, 3, 1}};
  const TriMesh w = WeldVertices(m);
  EXPECT_EQ(w.vertices.size(), 3u);
  ASSERT_EQ(w.triangles.size(), 2u);  // {0, 3, 1} collapsed onto an edge
  EXPECT_EQ(w.triangles[1], (std::array<int, 3>{0, 2, 1}));
}

TEST(mesh, HullOfTheCube) {
  const TriMesh cube = ReadOrDie("cube.obj");
  TriMesh hull;
  ASSERT_EQ(ConvexHull(cube.vertices, &hull).message(), "");
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_TRUE(CheckTopology(hull).closed());
  EXPECT_NEAR(SignedVolume(hull), 1.0, 1e-12);
  // Every triangle faces outward: its normal points away from the centre.
  for (const auto& t : hull.triangles) {
    const Vec3 a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3), 0);
  }
}

TEST(mesh, HullOfTheSphereAndTheTorus) {
  const TriMesh sphere = ReadOrDie("sphere.stl");
  TriMesh hull;
  ASSERT_EQ(ConvexHull(sphere.vertices, &hull).message(), "");
  EXPECT_EQ(hull.vertices.size(), 642u);
  EXPECT_TRUE(CheckTopology(hull).closed());
  EXPECT_NEAR(SignedVolume(hull), kSphereVolume, 0.01 * kSphereVolume);
  EXPECT_NEAR(SignedVolume(hull), SignedVolume(sphere), 1e-9);

  // The torus's hull fills its hole: larger than the torus, only the outer ring of vertices.
  const TriMesh torus = ReadOrDie("torus.ply");
  ASSERT_EQ(ConvexHull(torus.vertices, &hull).message(), "");
  EXPECT_TRUE(CheckTopology(hull).closed());
  EXPECT_GT(SignedVolume(hull), 1.3 * SignedVolume(torus));
  EXPECT_LT(hull.vertices.size(), torus.vertices.size());
}

TEST(mesh, FlatHullsAreRefused) {
  TriMesh hull;
  const std::string few =
      ConvexHull({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, &hull).message();
  EXPECT_NE(few.find("flat"), std::string::npos) << few;
  const TriMesh floor = ReadOrDie("test/open_box.obj");  // not flat
  EXPECT_EQ(ConvexHull(floor.vertices, &hull).message(), "");
  std::vector<Vec3> square;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) square.emplace_back(i, 2.0, j);
  }
  const std::string flat = ConvexHull(square, &hull).message();
  EXPECT_NE(flat.find("flat"), std::string::npos) << flat;
  EXPECT_TRUE(hull.triangles.empty());
  std::vector<Vec3> line = {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2), Vec3(3, 3, 3)};
  EXPECT_NE(ConvexHull(line, &hull).message().find("flat"), std::string::npos);
}

TEST(mesh, UnreadableAndEmptyFilesGiveClearErrors) {
  const fs::path dir = fs::temp_directory_path() / "guidesim_mesh_test";
  fs::create_directories(dir);
  TriMesh mesh;
  const std::string missing =
      ReadMeshFile((dir / "nothere.obj").string(), Vec3::Ones(), &mesh).message();
  EXPECT_EQ(missing.rfind("cannot be read as a mesh", 0), 0u) << missing;

  std::ofstream(dir / "garbage.stl") << "this is not a mesh at all\n";
  const std::string garbage =
      ReadMeshFile((dir / "garbage.stl").string(), Vec3::Ones(), &mesh).message();
  EXPECT_FALSE(garbage.empty());

  std::ofstream(dir / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string points =
      ReadMeshFile((dir / "points.obj").string(), Vec3::Ones(), &mesh).message();
  EXPECT_TRUE(points == "has no triangles" || points.rfind("cannot be read", 0) == 0) << points;
  EXPECT_TRUE(mesh.triangles.empty());
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace guidesim
