// Renderer tests: a golden image with a tolerance, camera projection, shadows, visibility,
// determinism, sizes, PNG round trip, background gradient, sample counts, point light
// falloff and error reporting. Scenes are built in C++ (scenes.h), not loaded from YAML.
//
// Golden images: tests/golden/render/*.png. To (re)generate them after an intended change
// of the look, run the test with GUIDESIM_UPDATE_GOLDEN=1 in the environment, look at the
// new PNG, and commit it:
//   GUIDESIM_UPDATE_GOLDEN=1 ctest --test-dir build -R render.Golden
// (All tests sit in one suite named after the module, so `ctest -R render` selects them.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "image_compare.h"
#include "io/png.h"
#include "render/renderer.h"
#include "scenes.h"

namespace guidesim {
namespace {

using testing::AddBody;
using testing::AddGround;
using testing::AddMaterial;
using testing::Hex;
using testing::MakeMaterial;

Image RenderOrDie(const Model& model, const RenderOptions& options,
                  const std::vector<BodyPose>& poses) {
  std::unique_ptr<Renderer> renderer;
  const Status created = Renderer::Create(model, options, &renderer);
  EXPECT_TRUE(created.ok()) << created.message();
  Image image;
  if (renderer) {
    const Status s = renderer->Render(testing::Snapshot(poses), &image);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  return image;
}
Image RenderOrDie(const Model& model) {
  return RenderOrDie(model, RenderOptions::FromModel(model), testing::InitialPoses(model));
}

// Where a world point lands in the image, computed here from the camera's definition
// (independently of the renderer): pinhole camera at `position` aimed at `target`, vertical
// field of view `fov`, aspect width/height, image rows top to bottom.
struct Projection {
  double x = 0, y = 0;        // pixel coordinates (continuous; pixel centres at +0.5)
  double depth = 0;           // along the view direction (unit: m)
  double pixels_per_metre = 0;  // at that depth
};
Projection Project(const Camera& camera, const Vec3& target, int width, int height,
                   const Vec3& point) {
  const Vec3 forward = (target - camera.position).normalized();
  const Vec3 right = forward.cross(camera.up).normalized();
  const Vec3 up = right.cross(forward);
  const Vec3 d = point - camera.position;
  const double tan_half = std::tan(0.5 * camera.fov);
  const double aspect = static_cast<double>(width) / height;
  Projection p;
  p.depth = d.dot(forward);
  const double ndc_x = d.dot(right) / (p.depth * tan_half * aspect);
  const double ndc_y = d.dot(up) / (p.depth * tan_half);
  p.x = 0.5 * (ndc_x + 1) * width;
  p.y = 0.5 * (1 - ndc_y) * height;
  p.pixels_per_metre = 0.5 * height / (tan_half * p.depth);
  return p;
}

struct Rgb {
  int r, g, b;
  int Sum() const { return r + g + b; }
};
Rgb At(const Image& image, double x, double y) {
  const int ix = std::clamp(static_cast<int>(std::floor(x)), 0, image.width - 1);
  const int iy = std::clamp(static_cast<int>(std::floor(y)), 0, image.height - 1);
  const std::uint8_t* p = image.Pixel(ix, iy);
  return {p[0], p[1], p[2]};
}
::testing::AssertionResult Near(const Rgb& a, const Color& c, int tolerance) {
  const int r = static_cast<int>(std::lround(c.r * 255)), g = static_cast<int>(std::lround(c.g * 255)),
            b = static_cast<int>(std::lround(c.b * 255));
  if (std::abs(a.r - r) <= tolerance && std::abs(a.g - g) <= tolerance &&
      std::abs(a.b - b) <= tolerance) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "pixel (" << a.r << ", " << a.g << ", " << a.b
                                       << ") is not within " << tolerance << " of (" << r
                                       << ", " << g << ", " << b << ")";
}

std::string OutputPath(const std::string& name) {
  const std::string dir = std::string(GUIDESIM_BINARY_DIR) + "/render_test_output";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

// --- Golden image -----------------------------------------------------------------------

TEST(render, GoldenBasic160x90) {
  const Model model = testing::BasicScene(160, 90, 4);
  RenderOptions options = RenderOptions::FromModel(model);
  ASSERT_EQ(options.samples, 4);
  ASSERT_TRUE(options.shadows);
  const Image image = RenderOrDie(model, options, testing::InitialPoses(model));
  ASSERT_EQ(image.width, 160);
  const std::string golden_path =
      std::string(GUIDESIM_SOURCE_DIR) + "/tests/golden/render/basic_160x90.png";
  const char* update = std::getenv("GUIDESIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    ASSERT_TRUE(WritePng(golden_path, image).ok());
    GTEST_SKIP() << "wrote the golden image " << golden_path;
  }
  ASSERT_TRUE(std::filesystem::exists(golden_path))
      << "golden image " << golden_path
      << " is missing: run this test with GUIDESIM_UPDATE_GOLDEN=1 to create it";
  Image golden;
  ASSERT_TRUE(ReadPng(golden_path, &golden).ok());
  const testing::ImageDiff diff = testing::CompareImages(image, golden, 8);
  const std::string actual_path = OutputPath("basic_160x90.actual.png");
  if (diff.max_channel_diff > 0) {
    EXPECT_TRUE(WritePng(actual_path, image).ok());
  }
  ASSERT_TRUE(diff.same_size) << diff.ToString();
  EXPECT_LE(diff.max_channel_diff, 64) << diff.ToString() << "; actual: " << actual_path;
  EXPECT_LT(diff.fraction_over, 0.005) << diff.ToString() << "; actual: " << actual_path;
}

// --- Geometry and camera ----------------------------------------------------------------

Model SingleSphereScene(const Vec3& centre, double radius) {
  Model model;
  model.render.width = 320;
  model.render.height = 180;
  model.render.background_top = model.render.background_bottom = Hex("#a8c8e8");
  model.camera.position = Vec3(0, 2, 6);
  model.camera.look_at = Vec3(0, 1, 0);
  model.camera.fov = DegToRad(40);
  model.lights = testing::DefaultLights();
  const int red = AddMaterial(&model, MakeMaterial("#dd2222", 0.2, 32));
  AddBody(&model, "ball", testing::Sphere(radius), centre, red);
  return model;
}

TEST(render, SphereAppearsWhereTheCameraProjectsIt) {
  // Up and to the right of the image centre, so a flipped axis would show.
  const Vec3 centre(1.6, 2.0, -0.5);
  const double radius = 0.4;
  const Model model = SingleSphereScene(centre, radius);
  const Image image = RenderOrDie(model);
  const Projection p = Project(model.camera, model.camera.look_at, 320, 180, centre);
  ASSERT_GT(p.x, 180);  // the set-up really is off-centre
  ASSERT_LT(p.y, 80);
  const Rgb c = At(image, p.x, p.y);
  EXPECT_GT(c.r, c.g + 60) << "centre pixel " << c.r << "," << c.g << "," << c.b;
  EXPECT_GT(c.r, c.b + 60);
  const double r_px = radius * p.pixels_per_metre;
  ASSERT_GT(r_px, 8);
  // Just inside the projected outline in the four directions: still the sphere.
  for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    const Rgb inside = At(image, p.x + 0.7 * r_px * dx, p.y + 0.7 * r_px * dy);
    EXPECT_GT(inside.r, inside.b + 30) << "inside at " << dx << "," << dy;
  }
  // Well outside: background.
  const Color bg = model.render.background_top;
  for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    EXPECT_TRUE(Near(At(image, p.x + 2.0 * r_px * dx, p.y + 2.0 * r_px * dy), bg, 1))
        << "outside at " << dx << "," << dy;
  }
  // The mirror images of the centre are background too.
  EXPECT_TRUE(Near(At(image, 320 - p.x, p.y), bg, 1));
  EXPECT_TRUE(Near(At(image, p.x, 180 - p.y), bg, 1));
}

TEST(render, FollowCameraAimsAtTheBodyEveryFrame) {
  Model model = SingleSphereScene(Vec3(-2, 0.5, 1), 0.3);
  model.camera.follow = "ball";
  model.camera.follow_index = 0;
  std::unique_ptr<Renderer> renderer;
  const Status created = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  ASSERT_TRUE(created.ok()) << created.message();
  for (const Vec3& where : {Vec3(-2, 0.5, 1), Vec3(2.5, 3, -1)}) {
    Image image;
    const Status s = renderer->Render(testing::Snapshot({{where, Quat::Identity(), true}}), &image);
    ASSERT_TRUE(s.ok()) << s.message();
    const Rgb c = At(image, 160, 90);
    EXPECT_GT(c.r, c.g + 60) << "body at " << where.transpose() << " not at the centre";
    EXPECT_TRUE(Near(At(image, 10, 10), model.render.background_top, 1));
  }
}

// --- Shadows and visibility -------------------------------------------------------------

// A blue box floating over a plain grey ground, lit straight from above.
Model OverheadLightScene() {
  Model model;
  model.render.width = 200;
  model.render.height = 150;
  model.camera.position = Vec3(0, 5, 5);
  model.camera.look_at = Vec3(0, 0, 0);
  Light ambient;
  ambient.type = LightType::kAmbient;
  ambient.intensity = 0.3;
  Light sun;
  sun.type = LightType::kDirectional;
  sun.direction = Vec3(0, -1, 0);
  sun.intensity = 1.0;
  model.lights = {ambient, sun};
  const int grey = AddMaterial(&model, MakeMaterial("#bbbbbb", 0.0, 8));
  const int blue = AddMaterial(&model, MakeMaterial("#2244cc"));
  AddGround(&model, grey);
  AddBody(&model, "box", testing::Box(Vec3(0.8, 0.8, 0.8)), Vec3(0, 1.2, 0), blue);
  return model;
}

TEST(render, ShadowDarkensTheGroundBeneathABody) {
  const Model model = OverheadLightScene();
  RenderOptions with = RenderOptions::FromModel(model), without = with;
  without.shadows = false;
  const std::vector<BodyPose> poses = testing::InitialPoses(model);
  const Image lit = RenderOrDie(model, without, poses);
  const Image shadowed = RenderOrDie(model, with, poses);
  const Vec3 target = model.camera.look_at;
  // The ground under the box (visible: the camera looks past the box's near side).
  const Projection under = Project(model.camera, target, 200, 150, Vec3(0, 0, 0));
  const Rgb a = At(lit, under.x, under.y), b = At(shadowed, under.x, under.y);
  EXPECT_LT(b.Sum(), 0.7 * a.Sum()) << "under the box: lit " << a.Sum() << ", shadowed "
                                    << b.Sum();
  // Ground well away from the shadow is unchanged, pixel for pixel (also: no shadow acne).
  for (const Vec3& far : {Vec3(2.5, 0, 0), Vec3(-2.5, 0, 0.5), Vec3(1.5, 0, 2), Vec3(-1.5, 0, -2)}) {
    const Projection q = Project(model.camera, target, 200, 150, far);
    const Rgb c = At(lit, q.x, q.y), d = At(shadowed, q.x, q.y);
    EXPECT_EQ(c.Sum(), d.Sum()) << "at " << far.transpose();
    EXPECT_GT(c.Sum(), b.Sum() + 100) << "at " << far.transpose();
  }
}

TEST(render, InvisibleBodiesAreNotDrawnAndCastNoShadow) {
  const Model model = OverheadLightScene();
  const RenderOptions options = RenderOptions::FromModel(model);
  std::vector<BodyPose> poses = testing::InitialPoses(model);
  const Image with_box = RenderOrDie(model, options, poses);
  poses[1].visible = false;
  const Image without_box = RenderOrDie(model, options, poses);
  RenderOptions no_shadows = options;
  no_shadows.shadows = false;
  const Image reference = RenderOrDie(model, no_shadows, poses);  // ground only, unshadowed
  const Vec3 target = model.camera.look_at;
  const Projection box = Project(model.camera, target, 200, 150, Vec3(0, 1.2, 0));
  const Rgb drawn = At(with_box, box.x, box.y), hidden = At(without_box, box.x, box.y);
  EXPECT_GT(drawn.b, drawn.r + 40) << "the box should be drawn blue";
  EXPECT_LT(std::abs(hidden.r - hidden.b), 6) << "the hidden box should show grey ground";
  const Projection under = Project(model.camera, target, 200, 150, Vec3(0, 0, 0));
  EXPECT_EQ(At(without_box, under.x, under.y).Sum(), At(reference, under.x, under.y).Sum());
  EXPECT_EQ(testing::CompareImages(without_box, reference, 0).max_channel_diff, 0);
}

TEST(render, PointLightFallsOffWithDistance) {
  Model model = OverheadLightScene();
  model.bodies.pop_back();  // ground only
  Light point;
  point.type = LightType::kPoint;
  point.position = Vec3(0, 2, 0);
  point.intensity = 2.0;
  model.lights = {point};
  const Image image = RenderOrDie(model);
  int previous = 1 << 30;
  for (double x : {0.0, 1.0, 2.0, 3.0}) {
    const Projection p = Project(model.camera, model.camera.look_at, 200, 150, Vec3(x, 0, 0));
    const int v = At(image, p.x, p.y).Sum();
    EXPECT_LT(v, previous) << "at x = " << x;
    previous = v;
  }
  const Projection below = Project(model.camera, model.camera.look_at, 200, 150, Vec3::Zero());
  EXPECT_GT(At(image, below.x, below.y).Sum(), 300);
}

// --- Determinism, sizes, files ----------------------------------------------------------

TEST(render, SamePosesGiveBitIdenticalImages) {
  const Model model = testing::BasicScene(160, 90);
  std::unique_ptr<Renderer> renderer;
  const Status created = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  ASSERT_TRUE(created.ok()) << created.message();
  std::vector<BodyPose> poses = testing::InitialPoses(model);
  Image first, moved, again;
  ASSERT_TRUE(renderer->Render(testing::Snapshot(poses), &first).ok());
  std::vector<BodyPose> other = poses;
  other[1].position += Vec3(0.3, 0.5, 0);
  ASSERT_TRUE(renderer->Render(testing::Snapshot(other), &moved).ok());
  ASSERT_TRUE(renderer->Render(testing::Snapshot(poses), &again).ok());
  EXPECT_EQ(first.rgb, again.rgb);
  EXPECT_NE(first.rgb, moved.rgb);
  // And a second renderer of the same scene agrees too.
  const Image fresh = RenderOrDie(model, RenderOptions::FromModel(model), poses);
  EXPECT_EQ(first.rgb, fresh.rgb);
}

TEST(render, ImagesHaveTheRequestedSize) {
  for (const auto& [w, h] : {std::pair{64, 48}, {200, 100}}) {
    const Model model = testing::BasicScene(w, h);
    const Image image = RenderOrDie(model);
    EXPECT_EQ(image.width, w);
    EXPECT_EQ(image.height, h);
    EXPECT_EQ(image.rgb.size(), static_cast<size_t>(w) * h * 3);
  }
}

TEST(render, PngRoundTripKeepsTheBytes) {
  const Model model = testing::BasicScene(200, 100);
  const Image image = RenderOrDie(model);
  const std::string path = OutputPath("roundtrip_200x100.png");
  ASSERT_TRUE(WritePng(path, image).ok());
  Image back;
  ASSERT_TRUE(ReadPng(path, &back).ok());
  EXPECT_EQ(back.width, 200);
  EXPECT_EQ(back.height, 100);
  EXPECT_EQ(back.rgb, image.rgb);
}

// --- Background, sampling ---------------------------------------------------------------

TEST(render, BackgroundIsAVerticalGradient) {
  Model model;
  model.render.width = 96;
  model.render.height = 64;
  model.render.background_top = Hex("#204080");
  model.render.background_bottom = Hex("#e0c0a0");
  model.lights = testing::DefaultLights();
  const Image image = RenderOrDie(model);
  for (int x : {0, 47, 95}) {
    EXPECT_TRUE(Near(At(image, x, 0), model.render.background_top, 3)) << "top, x " << x;
    EXPECT_TRUE(Near(At(image, x, 63), model.render.background_bottom, 3)) << "bottom, x " << x;
  }
  // Monotonic in between: red rises from 0x20 to 0xe0 top to bottom.
  int previous = -1;
  for (int y = 0; y < 64; ++y) {
    const int r = At(image, 10, y).r;
    EXPECT_GE(r, previous) << "row " << y;
    previous = r;
  }
  EXPECT_NEAR(At(image, 10, 32).r, (0x20 + 0xe0) / 2, 6);
}

TEST(render, AllSampleCountsWork) {
  Image reference;
  std::vector<Image> images;
  for (int samples : {1, 2, 4}) {
    const Model model = testing::BasicScene(160, 90, samples);
    const Image image = RenderOrDie(model);
    ASSERT_EQ(image.width, 160) << samples << " samples";
    images.push_back(image);
  }
  // Same picture, different edges: few pixels differ much, and multisampling changes some.
  for (size_t i = 0; i < 2; ++i) {
    const testing::ImageDiff diff = testing::CompareImages(images[i], images[2], 8);
    EXPECT_LT(diff.fraction_over, 0.08) << diff.ToString();
  }
  EXPECT_NE(images[0].rgb, images[2].rgb) << "4x multisampling should smooth some edges";
}

// --- Options and errors -----------------------------------------------------------------

TEST(render, OptionsFromModelCopyTheRenderBlock) {
  Model model;
  model.render.width = 320;
  model.render.height = 200;
  model.render.samples = 2;
  model.render.shadows = false;
  const RenderOptions options = RenderOptions::FromModel(model);
  EXPECT_EQ(options.width, 320);
  EXPECT_EQ(options.height, 200);
  EXPECT_EQ(options.samples, 2);
  EXPECT_FALSE(options.shadows);
}

TEST(render, RejectsMeshShapesWithoutGeometry) {
  Model model = SingleSphereScene(Vec3::Zero(), 1);
  Shape mesh;
  mesh.kind = ShapeKind::kMesh;
  mesh.mesh.file = "bunny.obj";
  AddBody(&model, "bunny", mesh, Vec3::Zero(), 0);
  std::unique_ptr<Renderer> renderer;
  const Status s = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(renderer, nullptr);
  EXPECT_EQ(s.message(),
            "body 'bunny': mesh 'bunny.obj' has no triangles (its file was not loaded)");
}

TEST(render, RejectsBadOptionsAndPoseCounts) {
  const Model model = SingleSphereScene(Vec3::Zero(), 1);
  RenderOptions options = RenderOptions::FromModel(model);
  options.samples = 3;
  std::unique_ptr<Renderer> renderer;
  Status s = Renderer::Create(model, options, &renderer);
  EXPECT_EQ(s.message(), "render samples must be 1, 2 or 4, not 3");
  EXPECT_EQ(renderer, nullptr);
  options.samples = 1;
  s = Renderer::Create(model, options, &renderer);
  ASSERT_TRUE(s.ok()) << s.message();
  Image image;
  s = renderer->Render(testing::Snapshot({}), &image);
  EXPECT_EQ(s.message(), "the renderer got 0 poses for 1 bodies");
  EXPECT_EQ(image.width, 0) << "a failed Render leaves the image alone";
}

}  // namespace
}  // namespace guidesim
