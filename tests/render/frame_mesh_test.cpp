// Per-frame meshes (FrameSnapshot::meshes, the surfaces of bodies whose shape changes): drawn
// for their frame only, in place of the body's static mesh, placed by the body's pose, with
// shadows; the pixels follow the mesh frame by frame; a surface equal to the static mesh
// gives the very same bytes as none; a bad surface is an error naming the body, never a crash.
// All tests sit in the suite `render_frame_mesh` (`ctest -R render` selects them).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "scenes.h"

namespace guidesim {
namespace {

using testing::AddBody;
using testing::AddMaterial;
using testing::Hex;
using testing::MakeMaterial;

constexpr int kWidth = 160, kHeight = 120;
constexpr double kDistance = 8;         // camera to the plane z = 0 (unit: m)
constexpr double kFovDeg = 30;

// A flat-lit red body in front of a blue sky, one sample per pixel and no shadows: every
// pixel is either the body or the sky. The camera looks down -Z at the origin from z = 8.
Model SheetScene(const Shape& static_shape) {
  Model model;
  model.name = "sheet";
  model.render.width = kWidth;
  model.render.height = kHeight;
  model.render.samples = 1;
  model.render.shadows = false;
  model.render.background_top = model.render.background_bottom = Hex("#2040c0");
  model.camera.position = Vec3(0, 0, kDistance);
  model.camera.look_at = Vec3(0, 0, 0);
  model.camera.fov = DegToRad(kFovDeg);
  Light ambient;
  ambient.type = LightType::kAmbient;
  ambient.intensity = 1.0;
  model.lights = {ambient};
  const int red = AddMaterial(&model, MakeMaterial("#e02020", 0.0, 8));
  AddBody(&model, "sheet", static_shape, Vec3::Zero(), red);
  return model;
}

// A square of side `side` in the body's XY plane, centred on its origin, facing +Z.
TriMesh Square(double side) {
  const double h = 0.5 * side;
  TriMesh mesh;
  mesh.vertices = {Vec3(-h, -h, 0), Vec3(h, -h, 0), Vec3(h, h, 0), Vec3(-h, h, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// A closed box of the given size, centred on the body's origin (CCW seen from outside).
TriMesh BoxMesh(const Vec3& size) {
  const Vec3 h = 0.5 * size;
  TriMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                               (i & 4) ? h.z() : -h.z());
  }
  mesh.triangles = {{0, 2, 3}, {0, 3, 1},   // -z
                    {4, 5, 7}, {4, 7, 6},   // +z
                    {0, 1, 5}, {0, 5, 4},   // -y
                    {2, 6, 7}, {2, 7, 3},   // +y
                    {0, 4, 6}, {0, 6, 2},   // -x
                    {1, 3, 7}, {1, 7, 5}};  // +x
  return mesh;
}

Shape MeshShape(const TriMesh& mesh) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh.file = "generated";
  s.mesh.triangles = std::make_shared<const TriMesh>(mesh);
  return s;
}

std::unique_ptr<Renderer> MakeRenderer(const Model& model) {
  std::unique_ptr<Renderer> renderer;
  const Status s = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  EXPECT_TRUE(s.ok()) << s.message();
  return renderer;
}

FrameSnapshot WithMesh(std::vector<BodyPose> poses, std::int64_t frame, int body,
                       const TriMesh& mesh) {
  FrameSnapshot snapshot = testing::Snapshot(std::move(poses), frame);
  snapshot.meshes.push_back({body, mesh});
  return snapshot;
}

bool IsBody(const std::uint8_t* p) { return p[0] > 120 && p[1] < 80 && p[2] < 80; }

struct Coverage {
  int count = 0;
  double cx = 0, cy = 0;  // centroid (pixel coordinates, rows top to bottom)
};
Coverage Covered(const Image& image) {
  Coverage c;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!IsBody(image.Pixel(x, y))) continue;
      ++c.count;
      c.cx += x + 0.5;
      c.cy += y + 0.5;
    }
  }
  if (c.count > 0) {
    c.cx /= c.count;
    c.cy /= c.count;
  }
  return c;
}

// Pixels per metre on the plane z = 0, seen from the camera of SheetScene.
double PixelsPerMetre() {
  return 0.5 * kHeight / (kDistance * std::tan(0.5 * DegToRad(kFovDeg)));
}

TEST(render_frame_mesh, GrowingSquareCoversItsProjectedArea) {
  // The static shape is a small sphere; every frame streams a square whose side grows, on a
  // body moved off-centre and turned about the view axis (which keeps the projected area).
  const Model model = SheetScene(testing::Sphere(0.1));
  auto renderer = MakeRenderer(model);
  ASSERT_NE(renderer, nullptr);
  const Vec3 where(0.4, -0.3, 0);
  const BodyPose pose{where, testing::AxisAngle(25, Vec3::UnitZ()), true};
  const double ppm = PixelsPerMetre();  // 27.99 px/m
  std::vector<Image> frames;
  for (int f = 0; f < 6; ++f) {
    const double side = 0.6 + 0.35 * f;  // 0.6 .. 2.35 m: 16.8 .. 65.8 px
    Image image;
    const Status s = renderer->Render(WithMesh({pose}, f, 0, Square(side)), &image);
    ASSERT_TRUE(s.ok()) << s.message();
    const Coverage c = Covered(image);
    // The square at depth 8 m projects to a square of side L = side * ppm pixels (a plane
    // facing the camera is only scaled by the perspective): L^2 pixels, give or take the
    // pixels its tilted edges cut (measured: within 5 px; allowed: an eighth of a pixel per
    // pixel of outline).
    const double l = side * ppm;
    EXPECT_NEAR(c.count, l * l, 0.5 * l) << "frame " << f << ", side " << side << " m";
    // Centred where the pose puts it.
    EXPECT_NEAR(c.cx, 0.5 * kWidth + where.x() * ppm, 0.25) << "frame " << f;
    EXPECT_NEAR(c.cy, 0.5 * kHeight - where.y() * ppm, 0.25) << "frame " << f;
    if (!frames.empty()) {
      EXPECT_GT(c.count, Covered(frames.back()).count) << "frame " << f;
      EXPECT_NE(image.rgb, frames.back().rgb) << "frame " << f;
    }
    frames.push_back(image);
  }
  // The same surface again: the same bytes (the stream buffer shrank and was refilled).
  Image again;
  ASSERT_TRUE(renderer->Render(WithMesh({pose}, 6, 0, Square(0.6)), &again).ok());
  EXPECT_EQ(again.rgb, frames[0].rgb);
  // A frame without a surface shows the static sphere again, as a renderer that never
  // streamed anything draws it.
  Image plain;
  ASSERT_TRUE(renderer->Render(testing::Snapshot({pose}, 7), &plain).ok());
  auto fresh = MakeRenderer(model);
  ASSERT_NE(fresh, nullptr);
  Image reference;
  ASSERT_TRUE(fresh->Render(testing::Snapshot({pose}), &reference).ok());
  EXPECT_EQ(plain.rgb, reference.rgb);
  const double sphere_px = 0.1 * ppm;
  EXPECT_NEAR(Covered(plain).count, kPi * sphere_px * sphere_px, 2 * kPi * sphere_px + 4);
}

TEST(render_frame_mesh, StretchingBoxFollowsItsWidth) {
  // A box mesh stretched along X frame by frame, seen face on: its front face is x by y.
  const Model model = SheetScene(testing::Box(Vec3(0.5, 0.5, 0.5)));
  auto renderer = MakeRenderer(model);
  ASSERT_NE(renderer, nullptr);
  const double ppm = PixelsPerMetre();
  int previous = 0;
  for (int f = 0; f < 4; ++f) {
    const Vec3 size(0.8 + 0.5 * f, 1.0, 0.4);
    Image image;
    const Status s =
        renderer->Render(WithMesh(testing::InitialPoses(model), f, 0, BoxMesh(size)), &image);
    ASSERT_TRUE(s.ok()) << s.message();
    // Only the front face shows, at z = 0.2, 7.8 m from the camera: the camera on the Z axis
    // sees the four sides and the back face from behind, and they are culled.
    const double scale = ppm * kDistance / (kDistance - 0.5 * size.z());
    const double w = size.x() * scale, h = size.y() * scale;
    const int count = Covered(image).count;
    // An axis-aligned w x h rectangle centred on the image covers the pixels whose centres
    // lie inside it: n(w) n(h), with n(s) the pixel centres within s / 2 of the middle.
    auto centres = [](double extent, int pixels) {
      int n = 0;
      for (int i = 0; i < pixels; ++i) n += std::abs(i + 0.5 - 0.5 * pixels) < 0.5 * extent;
      return n;
    };
    const int expected = centres(w, kWidth) * centres(h, kHeight);
    EXPECT_NEAR(count, expected, 2) << "frame " << f << ": " << w << " x " << h << " px";
    EXPECT_NEAR(count, w * h, w + h + 1) << "frame " << f;
    EXPECT_GT(count, previous);
    previous = count;
  }
}

TEST(render_frame_mesh, SurfaceEqualToTheStaticMeshGivesTheSameBytes) {
  // A mesh body over a ground, lit with shadows and 4x multisampling, turned and lifted:
  // streaming its own static mesh changes nothing, shadow included.
  Model model = testing::BasicScene(200, 120, 4);
  const TriMesh box = BoxMesh(Vec3(0.7, 0.5, 0.9));
  AddBody(&model, "blob", MeshShape(box), Vec3(0.6, 1.4, 0.8), 2,
          testing::AxisAngle(35, Vec3(0.2, 1, 0.4)));
  const int blob = static_cast<int>(model.bodies.size()) - 1;
  auto renderer = MakeRenderer(model);
  ASSERT_NE(renderer, nullptr);
  const std::vector<BodyPose> poses = testing::InitialPoses(model);
  Image none, streamed, none_again;
  ASSERT_TRUE(renderer->Render(testing::Snapshot(poses, 0), &none).ok());
  const Status s = renderer->Render(WithMesh(poses, 1, blob, box), &streamed);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_TRUE(renderer->Render(testing::Snapshot(poses, 2), &none_again).ok());
  EXPECT_EQ(streamed.rgb, none.rgb);
  EXPECT_EQ(none_again.rgb, none.rgb);
  // And a different surface does show: a box twice as wide.
  Image wider;
  ASSERT_TRUE(
      renderer->Render(WithMesh(poses, 3, blob, BoxMesh(Vec3(1.4, 0.5, 0.9))), &wider).ok());
  EXPECT_NE(wider.rgb, none.rgb);
}

TEST(render_frame_mesh, StreamedSurfacesCastShadows) {
  // Light straight from above; the body's static mesh is a small sphere 2 m up, its surface
  // this frame a slab 3 m x 3 m: its shadow covers the ground |x|, |z| < 1.5. The camera,
  // looking down at 45 degrees from (0, 6, 6), sees the ground point (0.5, 0, 0.8) past the
  // slab's near edge (its ray crosses y = 2 at z = 2.53 > 1.5).
  Model model;
  model.render.width = 200;
  model.render.height = 150;
  model.render.samples = 1;
  model.camera.position = Vec3(0, 6, 6);
  model.camera.look_at = Vec3(0, 0, 0);
  Light ambient;
  ambient.type = LightType::kAmbient;
  ambient.intensity = 0.3;
  Light sun;
  sun.type = LightType::kDirectional;
  sun.direction = Vec3(0, -1, 0);
  sun.intensity = 1.0;
  sun.shadows = true;
  model.lights = {ambient, sun};
  const int grey = AddMaterial(&model, MakeMaterial("#bbbbbb", 0.0, 8));
  const int blue = AddMaterial(&model, MakeMaterial("#2244cc"));
  testing::AddGround(&model, grey);
  AddBody(&model, "slab", testing::Sphere(0.1), Vec3(0, 2, 0), blue);
  auto renderer = MakeRenderer(model);
  ASSERT_NE(renderer, nullptr);
  const std::vector<BodyPose> poses = testing::InitialPoses(model);
  Image without, with;
  ASSERT_TRUE(renderer->Render(testing::Snapshot(poses, 0), &without).ok());
  ASSERT_TRUE(renderer->Render(WithMesh(poses, 1, 1, BoxMesh(Vec3(3, 0.1, 3))), &with).ok());
  // Where the ground point lands, from the camera's definition.
  const Vec3 forward = (model.camera.look_at - model.camera.position).normalized();
  const Vec3 right = forward.cross(model.camera.up).normalized();
  const Vec3 up = right.cross(forward);
  const Vec3 d = Vec3(0.5, 0, 0.8) - model.camera.position;
  const double depth = d.dot(forward), t = std::tan(0.5 * model.camera.fov);
  const int x = static_cast<int>(0.5 * (d.dot(right) / (depth * t * 200.0 / 150.0) + 1) * 200);
  const int y = static_cast<int>(0.5 * (1 - d.dot(up) / (depth * t)) * 150);
  const std::uint8_t* lit = without.Pixel(x, y);
  const std::uint8_t* shaded = with.Pixel(x, y);
  // The pixel shows the grey ground in both (not the blue slab) ...
  EXPECT_LT(std::abs(lit[0] - lit[2]), 8);
  EXPECT_LT(std::abs(shaded[0] - shaded[2]), 8) << "the slab covers the test pixel";
  // ... lit without the surface, in its shadow with it.
  EXPECT_LT(shaded[0] + shaded[1] + shaded[2], 0.7 * (lit[0] + lit[1] + lit[2]));
}

TEST(render_frame_mesh, EmptySurfaceDrawsNothing) {
  // A surface without triangles hides the body for that frame, as an invisible pose does.
  const Model model = SheetScene(testing::Sphere(0.5));
  auto renderer = MakeRenderer(model);
  ASSERT_NE(renderer, nullptr);
  Image empty, hidden;
  const Status s =
      renderer->Render(WithMesh(testing::InitialPoses(model), 0, 0, TriMesh{}), &empty);
  ASSERT_TRUE(s.ok()) << s.message();
  std::vector<BodyPose> poses = testing::InitialPoses(model);
  poses[0].visible = false;
  ASSERT_TRUE(renderer->Render(testing::Snapshot(poses, 1), &hidden).ok());
  EXPECT_EQ(empty.rgb, hidden.rgb);
  EXPECT_EQ(Covered(empty).count, 0);
}

// --- Bad surfaces -------------------------------------------------------------------------

class BadMesh : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = SheetScene(testing::Sphere(0.1));
    AddBody(&model_, "other", testing::Sphere(0.1), Vec3(1, 0, 0), 0);
    renderer_ = MakeRenderer(model_);
    ASSERT_NE(renderer_, nullptr);
  }
  // Renders frame 3 with `meshes`; returns the error (the image must stay untouched).
  std::string ErrorOf(const std::vector<BodyMesh>& meshes) {
    FrameSnapshot snapshot = testing::Snapshot(testing::InitialPoses(model_), 3);
    snapshot.meshes = meshes;
    Image image;
    const Status s = renderer_->Render(snapshot, &image);
    EXPECT_FALSE(s.ok());
    EXPECT_EQ(image.width, 0) << "a failed Render must leave the image alone";
    return s.message();
  }
  Model model_;
  std::unique_ptr<Renderer> renderer_;
};

TEST_F(BadMesh, NonFiniteVertexNamesTheBody) {
  TriMesh mesh = Square(1);
  mesh.vertices[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ErrorOf({{0, mesh}}),
            "frame 3: body 'sheet': per-frame mesh: vertex 2 is not finite (nan, 0.5, 0)");
  mesh = Square(1);
  mesh.vertices[1].z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ErrorOf({{1, mesh}}),
            "frame 3: body 'other': per-frame mesh: vertex 1 is not finite (0.5, -0.5, inf)");
}

TEST_F(BadMesh, CoordinatePastTheLimit) {
  TriMesh mesh = Square(1);
  mesh.vertices[0].y() = -2e6;
  EXPECT_EQ(ErrorOf({{0, mesh}}),
            "frame 3: body 'sheet': per-frame mesh: vertex 0 has a coordinate past the limit "
            "of 1000000 m (-0.5, -2e+06, 0)");
}

TEST_F(BadMesh, IndexOutOfRange) {
  TriMesh mesh = Square(1);
  mesh.triangles[1] = {0, 7, 3};
  EXPECT_EQ(ErrorOf({{0, mesh}}),
            "frame 3: body 'sheet': per-frame mesh: triangle 1 refers to vertex 7, but the "
            "mesh has 4 vertices");
  mesh.triangles[1] = {0, 2, -1};
  EXPECT_EQ(ErrorOf({{0, mesh}}),
            "frame 3: body 'sheet': per-frame mesh: triangle 1 refers to vertex -1, but the "
            "mesh has 4 vertices");
}

TEST_F(BadMesh, BodyOutOfRangeTwiceOrOutOfOrder) {
  EXPECT_EQ(ErrorOf({{2, Square(1)}}),
            "frame 3: a per-frame mesh names body 2, but the scene has 2 bodies");
  EXPECT_EQ(ErrorOf({{-1, Square(1)}}),
            "frame 3: a per-frame mesh names body -1, but the scene has 2 bodies");
  EXPECT_EQ(ErrorOf({{0, Square(1)}, {0, Square(2)}}),
            "frame 3: body 'sheet' has two per-frame meshes");
  EXPECT_EQ(ErrorOf({{1, Square(1)}, {0, Square(2)}}),
            "frame 3: the per-frame meshes are not in body order (body 'sheet' after body "
            "'other')");
}

TEST_F(BadMesh, TooManyTriangles) {
  // Two surfaces of 5,000,001 triangles each (60 MB apiece, built in place): refused on
  // their total, before any of them is looked at.
  FrameSnapshot snapshot = testing::Snapshot(testing::InitialPoses(model_), 3);
  snapshot.meshes.resize(2);
  for (int b = 0; b < 2; ++b) {
    snapshot.meshes[static_cast<size_t>(b)].body = b;
    TriMesh& mesh = snapshot.meshes[static_cast<size_t>(b)].mesh;
    mesh.vertices = {Vec3::Zero()};
    mesh.triangles.resize(kMaxFrameMeshTriangles / 2 + 1);  // zeros: valid indices
  }
  Image image;
  EXPECT_EQ(renderer_->Render(snapshot, &image).message(),
            "frame 3: the per-frame meshes hold 10000002 triangles in all; the limit is "
            "10000000");
}

TEST_F(BadMesh, TheRendererStillWorksAfterwards) {
  TriMesh bad = Square(1);
  bad.triangles[0] = {0, 1, 99};
  ErrorOf({{0, bad}});
  Image after;
  const Status s = renderer_->Render(WithMesh(testing::InitialPoses(model_), 4, 0, Square(1)),
                                     &after);
  ASSERT_TRUE(s.ok()) << s.message();
  auto fresh = MakeRenderer(model_);
  ASSERT_NE(fresh, nullptr);
  Image reference;
  ASSERT_TRUE(fresh->Render(WithMesh(testing::InitialPoses(model_), 0, 0, Square(1)),
                            &reference).ok());
  EXPECT_EQ(after.rgb, reference.rgb);
}

}  // namespace
}  // namespace guidesim
