// Mesh shapes and visual meshes in the renderer: a cube mesh looks like the box shape, a
// sphere mesh is shaded smooth, and a visual mesh is drawn instead of the body's shape.
// All tests sit in the suite `render_mesh` (`ctest -R render` selects them).
// The images are written to BUILD/render_test_output/mesh_*.png for a look.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "image_compare.h"
#include "io/mesh.h"
#include "io/png.h"
#include "render/renderer.h"
#include "scenes.h"

namespace guidesim {
namespace {

using testing::AddBody;
using testing::AddMaterial;
using testing::MakeMaterial;

std::shared_ptr<const TriMesh> Asset(const std::string& name, const Vec3& scale = Vec3::Ones()) {
  auto mesh = std::make_shared<TriMesh>();
  const Status s =
      ReadMeshFile(std::string(GUIDESIM_SOURCE_DIR) + "/assets/" + name, scale, mesh.get());
  EXPECT_TRUE(s.ok()) << s.message();
  return mesh;
}

Shape MeshShape(std::shared_ptr<const TriMesh> triangles, const std::string& file) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.file = file;
  s.mesh.triangles = std::move(triangles);
  return s;
}

// A camera looking down at one body over a checker floor, default lights with shadows.
Model OneBodyScene(const Shape& shape, const Vec3& position, const Quat& rotation) {
  Model model;
  model.render.width = 240;
  model.render.height = 160;
  model.render.samples = 4;
  model.render.background_top = testing::Hex("#8fb4dc");
  model.render.background_bottom = testing::Hex("#dfe9f3");
  model.camera.position = Vec3(1.6, 2.2, 3.4);
  model.camera.look_at = Vec3(0, 0.4, 0);
  model.camera.fov = DegToRad(40);
  model.lights = testing::DefaultLights();
  const int floor = AddMaterial(&model, testing::CheckerMaterial());
  const int blue = AddMaterial(&model, MakeMaterial("#3366cc", 0.4, 64));
  testing::AddGround(&model, floor);
  AddBody(&model, "thing", shape, position, blue, rotation);
  return model;
}

Image Render(const Model& model, const std::string& name) {
  std::unique_ptr<Renderer> renderer;
  const Status created = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  EXPECT_TRUE(created.ok()) << created.message();
  Image image;
  if (renderer) {
    const Status s = renderer->Render(testing::InitialSnapshot(model), &image);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  const std::string dir = std::string(GUIDESIM_BINARY_DIR) + "/render_test_output";
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(WritePng(dir + "/mesh_" + name + ".png", image).ok());
  return image;
}

const Quat kTurn = testing::AxisAngle(30, Vec3(0, 1, 0)) * testing::AxisAngle(10, Vec3(1, 0, 0));

TEST(render_mesh, CubeMeshLooksLikeTheBoxShape) {
  const Image box = Render(OneBodyScene(testing::Box(Vec3::Ones()), Vec3(0, 0.6, 0), kTurn), "box");
  const Image cube =
      Render(OneBodyScene(MeshShape(Asset("cube.obj"), "cube.obj"), Vec3(0, 0.6, 0), kTurn),
             "cube");
  const testing::ImageDiff diff = testing::CompareImages(box, cube, 8);
  ASSERT_TRUE(diff.same_size);
  // Flat faces with sharp edges, like the box: only a few edge pixels may differ (the faces'
  // diagonals run differently).
  EXPECT_LT(diff.fraction_over, 0.002) << diff.ToString();
}

// The sphere close up, filling most of the frame.
Model CloseUp(const Shape& shape) {
  Model model = OneBodyScene(shape, Vec3(0, 0.6, 0), kTurn);
  model.camera.position = Vec3(0.5, 1.1, 1.5);
  model.camera.look_at = Vec3(0, 0.6, 0);
  return model;
}

TEST(render_mesh, SphereMeshIsShadedSmooth) {
  const Image sphere = Render(CloseUp(testing::Sphere(0.5)), "sphere");
  const Image ico = Render(CloseUp(MeshShape(Asset("sphere.stl"), "sphere.stl")), "icosphere");
  const testing::ImageDiff smooth = testing::CompareImages(sphere, ico, 4);
  ASSERT_TRUE(smooth.same_size);
  EXPECT_LT(smooth.fraction_over, 0.02) << smooth.ToString();

  // With every edge sharp (crease angle 0 would need a parameter; instead: unweld the mesh so
  // no triangle shares a vertex) the facets show, and the image is clearly different.
  auto faceted = std::make_shared<TriMesh>();
  const std::shared_ptr<const TriMesh> source = Asset("sphere.stl");
  const TriMesh& src = *source;
  for (const auto& t : src.triangles) {
    const int base = static_cast<int>(faceted->vertices.size());
    for (int k : t) faceted->vertices.push_back(src.vertices[k]);
    faceted->triangles.push_back({base, base + 1, base + 2});
  }
  const Image flat = Render(CloseUp(MeshShape(faceted, "faceted")), "faceted");
  const testing::ImageDiff facets = testing::CompareImages(sphere, flat, 4);
  EXPECT_GT(facets.fraction_over, 5 * smooth.fraction_over + 0.02)
      << facets.ToString() << " vs smooth: " << smooth.ToString();
}

TEST(render_mesh, VisualMeshReplacesTheShape) {
  // A body whose shape is a small sphere and whose visual is a turned, raised cube mesh...
  Model with_visual = OneBodyScene(testing::Sphere(0.1), Vec3(0, 0.1, 0), Quat::Identity());
  Visual visual;
  visual.mesh.file = "cube.obj";
  visual.mesh.triangles = Asset("cube.obj", Vec3(1, 0.6, 0.8));
  visual.position = Vec3(0, 0.5, 0);
  visual.rotation = kTurn;
  with_visual.bodies.back().visual = visual;
  const Image drawn = Render(with_visual, "visual");

  // ... looks exactly like a body made of that cube, placed the same way.
  Shape compound;
  compound.kind = ShapeKind::kCompound;
  ShapeChild child;
  child.shape = MeshShape(visual.mesh.triangles, "cube.obj");
  child.position = visual.position;
  child.rotation = visual.rotation;
  compound.children.push_back(child);
  const Image same = Render(OneBodyScene(compound, Vec3(0, 0.1, 0), Quat::Identity()), "visual_ref");
  const testing::ImageDiff diff = testing::CompareImages(drawn, same, 0);
  EXPECT_EQ(diff.max_channel_diff, 0) << diff.ToString();

  // And not like the shape it replaces.
  const Image shape_only =
      Render(OneBodyScene(testing::Sphere(0.1), Vec3(0, 0.1, 0), Quat::Identity()), "shape");
  EXPECT_GT(testing::CompareImages(drawn, shape_only, 16).fraction_over, 0.05);
}

TEST(render_mesh, VisualWithoutGeometryIsAnError) {
  Model model = OneBodyScene(testing::Sphere(0.5), Vec3(0, 0.6, 0), Quat::Identity());
  Visual visual;
  visual.mesh.file = "bird.obj";
  model.bodies.back().visual = visual;
  std::unique_ptr<Renderer> renderer;
  const Status s = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  EXPECT_EQ(renderer, nullptr);
  EXPECT_EQ(s.message(),
            "body 'thing': visual mesh 'bird.obj' has no triangles (its file was not loaded)");
}

}  // namespace
}  // namespace guidesim
