// Scenes with mesh shapes and visual meshes: the geometry is read when the scene loads, and
// broken meshes are reported at their line. Uses the committed assets (assets/).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/loader.h"
#include "scene_text.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

const std::string kAssets = std::string(GUIDESIM_SOURCE_DIR) + "/assets/";

// Loads `text` as if it were a file in the assets folder (mesh files resolve there).
LoadResult Load(const std::string& text) {
  return LoadSceneFromString(text, "scene.yaml", std::string(GUIDESIM_SOURCE_DIR) + "/assets");
}

void ExpectOneError(const std::string& text, int line, int col, const std::string& message) {
  test::ExpectOneError(text, line, col, message, /*substring=*/false, test::kAssetsDir);
}

const char* const kMeshScene = R"(guidesim: 1
duration: 1
gravity: [0, 0, 0]
bodies:
  - name: floor
    type: static
    shape: {mesh: {file: floor_bumps.obj, collision: mesh}}
  - name: ramp
    type: static
    shape: {mesh: {file: ramp.obj}}
  - name: crate
    shape: {mesh: {file: cube.obj, scale: [1, 2, 3]}}
    position: [0, 3, 0]
  - name: ball
    shape: {mesh: {file: sphere.stl, scale: 2}}
    visual: {mesh: {file: torus.ply, scale: 0.5}, position: [0, 1, 0], rotation: {axis: [1, 0, 0], angle: 90}}
  - name: toy
    shape:
      compound:
        - shape: {mesh: {file: cone.glb}}
          position: [1, 0, 0]
        - shape: {sphere: {radius: 0.2}}
  - name: marker
    shape: {sphere: {radius: 0.1}}
    visual: {mesh: {file: test/open_box.obj}}
)";

TEST(mesh_scene, MeshShapesAndVisualMeshesLoad) {
  const LoadResult r = Load(kMeshScene);  // with the "not supported yet" checks on
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const Model& m = *r.model;
  ASSERT_EQ(m.bodies.size(), 6u);

  const MeshRef& floor = m.bodies[0].shape.mesh;
  ASSERT_TRUE(floor.triangles);
  EXPECT_EQ(floor.triangles->triangles.size(), 3200u);
  EXPECT_FALSE(floor.hull);  // collision: mesh uses the triangles themselves

  const MeshRef& ramp = m.bodies[1].shape.mesh;
  ASSERT_TRUE(ramp.triangles && ramp.hull);
  EXPECT_EQ(ramp.hull->vertices.size(), 6u);

  const MeshRef& crate = m.bodies[2].shape.mesh;
  ASSERT_TRUE(crate.triangles && crate.hull);
  EXPECT_EQ(crate.triangles->vertices.size(), 8u);
  EXPECT_EQ(crate.triangles->triangles.size(), 12u);
  double top = -1e9;
  for (const Vec3& v : crate.hull->vertices) top = std::max(top, v.z());
  EXPECT_DOUBLE_EQ(top, 1.5);  // scaled by 3 along z

  const Body& ball = m.bodies[3];
  ASSERT_TRUE(ball.shape.mesh.triangles && ball.shape.mesh.hull);
  double radius = 0;
  for (const Vec3& v : ball.shape.mesh.triangles->vertices) radius = std::max(radius, v.norm());
  EXPECT_NEAR(radius, 1.0, 1e-6);  // radius 0.5, scale 2
  ASSERT_TRUE(ball.visual);
  ASSERT_TRUE(ball.visual->mesh.triangles);
  EXPECT_FALSE(ball.visual->mesh.hull);  // render-only
  EXPECT_EQ(ball.visual->mesh.triangles->triangles.size(), 1024u);

  const Shape& cone = m.bodies[4].shape.children[0].shape;
  ASSERT_TRUE(cone.mesh.triangles && cone.mesh.hull);
  EXPECT_EQ(cone.mesh.triangles->triangles.size(), 64u);

  // A visual mesh may be open: it is only drawn.
  ASSERT_TRUE(m.bodies[5].visual && m.bodies[5].visual->mesh.triangles);
  EXPECT_EQ(m.bodies[5].visual->mesh.triangles->triangles.size(), 10u);
}

TEST(mesh_scene, AFileUsedTwiceIsReadOnceAndShared) {
  const LoadResult r = Load("guidesim: 1\nduration: 1\nbodies:\n"
                            "  - {name: a, shape: {mesh: {file: cube.obj}}}\n"
                            "  - {name: b, shape: {mesh: {file: cube.obj}}}\n"
                            "  - {name: c, shape: {mesh: {file: cube.obj, scale: 2}}}\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const auto& b = r.model->bodies;
  EXPECT_EQ(b[0].shape.mesh.triangles, b[1].shape.mesh.triangles);
  EXPECT_EQ(b[0].shape.mesh.hull, b[1].shape.mesh.hull);
  EXPECT_NE(b[0].shape.mesh.triangles, b[2].shape.mesh.triangles);  // another scale
  EXPECT_DOUBLE_EQ(b[2].shape.mesh.hull->vertices[0].cwiseAbs().maxCoeff(), 1.0);
}

TEST(mesh_scene, OpenMeshOnADynamicBodyIsRefusedAtItsLine) {
  const std::string text = "guidesim: 1\nduration: 1\nbodies:\n"
                           "  - name: box\n"
                           "    shape: {mesh: {file: test/open_box.obj}}\n";
  ExpectOneError(text, 5, 13,
                 "body 'box': mesh 'test/open_box.obj' is not closed (4 open edges); a dynamic "
                 "body needs a closed mesh");
  // Inside a compound too.
  const std::string compound = "guidesim: 1\nduration: 1\nbodies:\n"
                               "  - name: toy\n"
                               "    shape:\n"
                               "      compound:\n"
                               "        - shape: {sphere: {radius: 1}}\n"
                               "        - shape: {mesh: {file: test/open_box.obj, scale: 2}}\n";
  ExpectOneError(compound, 8, 19,
                 "body 'toy': mesh 'test/open_box.obj' is not closed (4 open edges); a dynamic "
                 "body needs a closed mesh");
  // A static body may have an open mesh (its hull, or its triangles, are used).
  for (const char* collision : {"hull", "mesh"}) {
    const LoadResult r = Load("guidesim: 1\nduration: 1\nbodies:\n"
                              "  - name: box\n    type: static\n"
                              "    shape: {mesh: {file: test/open_box.obj, collision: " +
                              std::string(collision) + "}}\n");
    EXPECT_TRUE(r.model) << r.diagnostics.Format();
  }
}

TEST(mesh_scene, MissingMeshFileIsRefusedAtItsLine) {
  const std::string text = "guidesim: 1\nduration: 1\nbodies:\n"
                           "  - name: rock\n"
                           "    type: static\n"
                           "    shape: {sphere: {radius: 1}}\n"
                           "    visual: {mesh: {file: nothere.stl}}\n";
  const LoadResult r = Load(text);
  EXPECT_FALSE(r.model);
  ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].loc.line, 7);
  EXPECT_EQ(r.diagnostics.Items()[0].loc.col, 27);
  EXPECT_EQ(r.diagnostics.Items()[0].message.rfind(
                "body 'rock': visual.mesh.file names a file that does not exist: 'nothere.stl'", 0),
            0u)
      << r.diagnostics.Format();
}

TEST(mesh_scene, CollisionMeshOnADynamicBodyIsRefused) {
  ExpectOneError("guidesim: 1\nduration: 1\nbodies:\n"
                 "  - name: crate\n"
                 "    shape: {mesh: {file: cube.obj, collision: mesh}}\n",
                 5, 47,
                 "body 'crate': shape.mesh.collision mesh is only allowed on static bodies "
                 "(dynamic bodies use collision: hull)");
}

class mesh_scene_files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("guidesim_mesh_scene_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  LoadResult LoadHere(const std::string& text) {
    return LoadSceneFromString(text, "scene.yaml", dir_.string());
  }
  fs::path dir_;
};

TEST_F(mesh_scene_files, UnreadableEmptyAndFlatMeshesAreRefusedAtTheirLines) {
  std::ofstream(dir_ / "garbage.stl") << "this is not a mesh\n";
  std::ofstream(dir_ / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::ofstream(dir_ / "quad.obj") << "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 4 3 2\n";
  const std::string text = "guidesim: 1\nduration: 1\nbodies:\n"
                           "  - name: a\n"
                           "    shape: {mesh: {file: garbage.stl}}\n"
                           "  - name: b\n"
                           "    type: static\n"
                           "    shape: {mesh: {file: points.obj}}\n"
                           "  - name: c\n"
                           "    type: static\n"
                           "    shape: {mesh: {file: quad.obj}}\n"
                           "  - name: d\n"
                           "    type: static\n"
                           "    shape: {mesh: {file: quad.obj, collision: mesh}}\n"
                           "  - name: e\n"
                           "    shape: {mesh: {file: quad.obj}}\n";
  const LoadResult r = LoadHere(text);
  EXPECT_FALSE(r.model);
  ASSERT_EQ(r.diagnostics.Total(), 4) << r.diagnostics.Format();
  const auto& items = r.diagnostics.Items();
  EXPECT_EQ(items[0].loc.line, 5);
  EXPECT_EQ(items[0].loc.col, 13);
  EXPECT_EQ(items[0].message.rfind("body 'a': mesh 'garbage.stl' cannot be read as a mesh", 0), 0u)
      << items[0].message;
  EXPECT_EQ(items[1].loc.line, 8);
  EXPECT_TRUE(items[1].message == "body 'b': mesh 'points.obj' has no triangles" ||
              items[1].message.rfind("body 'b': mesh 'points.obj' cannot be read", 0) == 0)
      << items[1].message;
  EXPECT_EQ(items[2].loc.line, 11);
  EXPECT_EQ(items[2].message,
            "body 'c': mesh 'quad.obj' cannot be used with collision: hull: its convex hull is "
            "flat (all vertices lie in one plane or on one line); a static body can use "
            "collision: mesh");
  // d (static, collision: mesh) is fine; e is dynamic and open.
  EXPECT_EQ(items[3].loc.line, 16);
  EXPECT_EQ(items[3].message,
            "body 'e': mesh 'quad.obj' is not closed (4 open edges); a dynamic body needs a "
            "closed mesh");
}

TEST_F(mesh_scene_files, InsideOutClosedMeshIsTurnedOutward) {
  // The cube of assets/cube.obj with every triangle reversed.
  std::ifstream in(kAssets + "cube.obj");
  std::ofstream out(dir_ / "inverted.obj");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("f ", 0) == 0) {
      int a = 0, b = 0, c = 0;
      std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c);
      out << "f " << a << " " << c << " " << b << "\n";
    } else {
      out << line << "\n";
    }
  }
  out.close();
  const LoadResult r = LoadHere("guidesim: 1\nduration: 1\nbodies:\n"
                                "  - name: a\n    shape: {mesh: {file: inverted.obj}}\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const TriMesh& mesh = *r.model->bodies[0].shape.mesh.triangles;
  double six_v = 0;
  for (const auto& t : mesh.triangles) {
    six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  EXPECT_NEAR(six_v / 6, 1.0, 1e-12);
}

}  // namespace
}  // namespace guidesim
