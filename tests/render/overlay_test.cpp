// Debug overlay tests (paths, targets, trails, forces, contacts; the paper's Figure 1):
// where the overlays land in the image, their colours, which kinds are drawn, depth, line
// width, determinism, and that no overlay leaves the image bit-identical. Scenes are built
// in C++ (scenes.h). Expected pixels come from the camera's definition, independently of
// the renderer.
//
// A preview of all overlays at 1280x720 (not run by default):
//   build/tests/render/render_overlay_test --gtest_also_run_disabled_tests
//       --gtest_filter='*Preview*'     (writes /tmp/overlay_preview.png)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "io/png.h"
#include "render/overlay.h"
#include "render/renderer.h"
#include "scenes.h"

namespace guidesim {
namespace {

using testing::AddBody;
using testing::AddMaterial;
using testing::Hex;
using testing::MakeMaterial;

struct Rgb {
  int r, g, b;
};
// The documented overlay colours (lib/render/overlay.h).
constexpr Rgb kPath{0xff, 0xbe, 0x00};
constexpr Rgb kTrail{0x00, 0xe6, 0xff};
constexpr Rgb kContact{0x28, 0xe6, 0x46};
constexpr Rgb kForce{0xf0, 0x1e, 0x1e};
constexpr Rgb kTarget{0xff, 0x00, 0xdc};
constexpr int kTolerance = 12;  // per channel, for a pixel to count as "that colour"

const std::vector<Overlay> kAllOverlays = {Overlay::kPaths, Overlay::kTargets, Overlay::kTrails,
                                           Overlay::kForces, Overlay::kContacts};

// Pixel coordinates (continuous, rows top to bottom) of a world point, from the camera's
// definition: pinhole at `position` aimed at `look_at`, vertical field of view `fov`.
struct Pixel {
  double x = 0, y = 0;
};
Pixel Project(const Camera& camera, int width, int height, const Vec3& point) {
  const Vec3 forward = (camera.look_at - camera.position).normalized();
  const Vec3 right = forward.cross(camera.up).normalized();
  const Vec3 up = right.cross(forward);
  const Vec3 d = point - camera.position;
  const double depth = d.dot(forward);
  const double tan_half = std::tan(0.5 * camera.fov);
  const double aspect = static_cast<double>(width) / height;
  return {0.5 * (d.dot(right) / (depth * tan_half * aspect) + 1) * width,
          0.5 * (1 - d.dot(up) / (depth * tan_half)) * height};
}

Rgb At(const Image& image, int x, int y) {
  const std::uint8_t* p = image.Pixel(std::clamp(x, 0, image.width - 1),
                                      std::clamp(y, 0, image.height - 1));
  return {p[0], p[1], p[2]};
}
int Distance(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}
// The smallest colour distance to `c` in the (2 radius + 1)^2 window around (x, y).
int BestDistance(const Image& image, double x, double y, int radius, const Rgb& c) {
  const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
  int best = std::numeric_limits<int>::max();
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      best = std::min(best, Distance(At(image, cx + dx, cy + dy), c));
    }
  }
  return best;
}
bool Shows(const Image& image, const Pixel& p, const Rgb& c, int radius = 1) {
  return BestDistance(image, p.x, p.y, radius, c) <= kTolerance;
}
int CountColor(const Image& image, const Rgb& c) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) n += Distance(At(image, x, y), c) <= kTolerance;
  }
  return n;
}
// Pixels of colour c in column x.
int CountInColumn(const Image& image, int x, const Rgb& c) {
  int n = 0;
  for (int y = 0; y < image.height; ++y) n += Distance(At(image, x, y), c) <= kTolerance;
  return n;
}

// A plain sky, optionally a grey ground and a body; the camera looks at (0, 1, 0).
Model OverlayScene(int width, int height, bool ground = false) {
  Model model;
  model.name = "overlay";
  model.render.width = width;
  model.render.height = height;
  model.render.background_top = model.render.background_bottom = Hex("#a8c8e8");
  model.camera.position = Vec3(0, 2, 6);
  model.camera.look_at = Vec3(0, 1, 0);
  model.camera.fov = DegToRad(40);
  model.lights = testing::DefaultLights();
  if (ground) {
    const int grey = AddMaterial(&model, testing::CheckerMaterial());
    testing::AddGround(&model, grey);
  }
  return model;
}

RenderOptions Options(const Model& model, const std::vector<Overlay>& overlays) {
  RenderOptions options = RenderOptions::FromModel(model);
  options.overlays = overlays;
  return options;
}

// Renders one frame; `overlay` null means SetOverlay is never called.
Image RenderWith(const Model& model, const RenderOptions& options, const OverlayData* overlay) {
  std::unique_ptr<Renderer> renderer;
  const Status created = Renderer::Create(model, options, &renderer);
  EXPECT_TRUE(created.ok()) << created.message();
  Image image;
  if (!renderer) return image;
  if (overlay != nullptr) renderer->SetOverlay(*overlay);
  const Status s = renderer->Render(testing::InitialSnapshot(model), &image);
  EXPECT_TRUE(s.ok()) << s.message();
  return image;
}

std::vector<Vec3> HorizontalLine(double y, double z, double x0, double x1, int points) {
  std::vector<Vec3> line;
  for (int i = 0; i < points; ++i) line.emplace_back(x0 + (x1 - x0) * i / (points - 1), y, z);
  return line;
}

// One of each kind, apart from one another in the image.
OverlayData EveryKind() {
  OverlayData data;
  data.paths.push_back(HorizontalLine(1.6, 0, -2.5, 2.5, 11));
  data.trails.push_back(HorizontalLine(0.5, 0, -2.5, 2.5, 7));
  data.targets.push_back(Vec3(-1.5, 1.1, 0));
  data.forces.push_back({Vec3(0.3, 1.1, 0), Vec3(1.2, 0, 0)});
  data.contacts.push_back({Vec3(-0.5, 0.9, 0), Vec3(0, 0.25, 0)});
  return data;
}

TEST(render_overlay, FromModelCopiesTheOverlayList) {
  Model model = OverlayScene(160, 90);
  model.render.overlay = {Overlay::kTargets, Overlay::kForces};
  const RenderOptions options = RenderOptions::FromModel(model);
  EXPECT_EQ(options.overlays, model.render.overlay);
}

TEST(render_overlay, PathCoversItsProjectedLineAtBothSizes) {
  for (const auto& [w, h] : {std::pair{320, 180}, std::pair{160, 90}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const Model model = OverlayScene(w, h);
    OverlayData data;
    data.paths.push_back(HorizontalLine(1.0, 0, -2.5, 2.5, 11));
    const RenderOptions options = Options(model, {Overlay::kPaths});
    const Image with = RenderWith(model, options, &data);
    const Image without = RenderWith(model, options, nullptr);
    ASSERT_EQ(with.width, w);
    for (double x = -2.0; x <= 2.0; x += 0.25) {
      const Pixel p = Project(model.camera, w, h, Vec3(x, 1.0, 0));
      EXPECT_TRUE(Shows(with, p, kPath)) << "no path colour near x = " << x;
      EXPECT_GT(BestDistance(without, p.x, p.y, 1, kPath), 60) << "x = " << x;
    }
    // Away from the line: background.
    const Pixel above = Project(model.camera, w, h, Vec3(0, 1.5, 0));
    EXPECT_GT(BestDistance(with, above.x, above.y, 1, kPath), 60);
  }
}

TEST(render_overlay, LinesAreAFewPixelsWideScaledWithTheHeight) {
  for (const auto& [w, h, lo, hi] : {std::tuple{320, 180, 1, 3}, std::tuple{1280, 720, 2, 5}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const Model model = OverlayScene(w, h);
    OverlayData data;
    data.paths.push_back(HorizontalLine(1.0, 0, -2.5, 2.5, 3));
    const Image image = RenderWith(model, Options(model, {Overlay::kPaths}), &data);
    const int n = CountInColumn(image, w / 2 + 3, kPath);
    EXPECT_GE(n, lo);
    EXPECT_LE(n, hi);
  }
}

TEST(render_overlay, TargetMarkerSitsAtItsProjectedPixel) {
  const Model model = OverlayScene(320, 180);
  const Vec3 target(0.7, 1.3, 0.5);
  OverlayData data;
  data.targets.push_back(target);
  const Image image = RenderWith(model, Options(model, {Overlay::kTargets}), &data);
  const Pixel p = Project(model.camera, 320, 180, target);
  EXPECT_TRUE(Shows(image, p, kTarget, 0));
  // A few pixels wide, not a huge blob.
  EXPECT_TRUE(Shows(image, {p.x + 1.5, p.y}, kTarget, 0));
  EXPECT_GT(BestDistance(image, p.x + 12, p.y, 0, kTarget), 60);
  EXPECT_GT(BestDistance(image, p.x, p.y - 12, 0, kTarget), 60);
  const int area = CountColor(image, kTarget);
  EXPECT_GE(area, 12);
  EXPECT_LE(area, 120);
}

TEST(render_overlay, ForceArrowRunsFromItsOriginAlongItsVector) {
  const Model model = OverlayScene(320, 180);
  const Vec3 origin(-1, 1, 0), vector(2, 0.5, 0);
  OverlayData data;
  data.forces.push_back({origin, vector});
  const Image image = RenderWith(model, Options(model, {Overlay::kForces}), &data);
  for (double f = 0.05; f <= 0.95; f += 0.1) {
    EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, origin + f * vector), kForce))
        << "no red at fraction " << f;
  }
  // Nothing behind the origin or past the tip.
  EXPECT_GT(BestDistance(image, Project(model.camera, 320, 180, origin - 0.2 * vector).x,
                         Project(model.camera, 320, 180, origin - 0.2 * vector).y, 1, kForce),
            60);
  const Pixel past = Project(model.camera, 320, 180, origin + 1.15 * vector);
  EXPECT_GT(BestDistance(image, past.x, past.y, 1, kForce), 60);
  // The head is wider than the shaft (at 720p: an 18 px head, a 4 px shaft).
  Model big = model;
  big.render.width = 1280;
  big.render.height = 720;
  const Image large = RenderWith(big, Options(big, {Overlay::kForces}), &data);
  const Pixel mid = Project(big.camera, 1280, 720, origin + 0.5 * vector);
  const Pixel tip = Project(big.camera, 1280, 720, origin + vector);
  const int shaft = CountInColumn(large, static_cast<int>(mid.x), kForce);
  const int head = CountInColumn(large, static_cast<int>(tip.x) - 10, kForce);
  EXPECT_GE(shaft, 3);
  EXPECT_LE(shaft, 6);
  EXPECT_GT(head, shaft + 2);
}

TEST(render_overlay, TrailsAndContactsAppear) {
  const Model model = OverlayScene(320, 180);
  OverlayData data;
  data.trails.push_back({Vec3(-2, 0.6, 0), Vec3(-1, 0.8, 0), Vec3(0, 0.7, 0), Vec3(1, 0.9, 0)});
  const Vec3 contact(1.5, 1.4, 0);
  data.contacts.push_back({contact, Vec3(0, 0.3, 0)});
  const Image image =
      RenderWith(model, Options(model, {Overlay::kTrails, Overlay::kContacts}), &data);
  for (double x = -1.8; x <= 0.9; x += 0.3) {
    // On the trail's polyline: interpolate its y.
    const double y = x < -1 ? 0.6 + 0.2 * (x + 2) : x < 0 ? 0.8 - 0.1 * (x + 1) : 0.7 + 0.2 * x;
    EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, Vec3(x, y, 0)), kTrail))
        << "no trail at x = " << x;
  }
  EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, contact), kContact, 0));
  // The normal line.
  EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, contact + Vec3(0, 0.2, 0)), kContact));
  EXPECT_GT(BestDistance(image, Project(model.camera, 320, 180, contact - Vec3(0, 0.2, 0)).x,
                         Project(model.camera, 320, 180, contact - Vec3(0, 0.2, 0)).y, 1,
                         kContact),
            60);
}

TEST(render_overlay, KindsNotListedAreNotDrawn) {
  const Model model = OverlayScene(320, 180);
  const OverlayData data = EveryKind();
  const Image all = RenderWith(model, Options(model, kAllOverlays), &data);
  const Image paths_only = RenderWith(model, Options(model, {Overlay::kPaths}), &data);
  const Image none = RenderWith(model, Options(model, {}), nullptr);
  const struct {
    Rgb color;
    Overlay kind;
  } kinds[] = {{kPath, Overlay::kPaths},     {kTrail, Overlay::kTrails},
               {kTarget, Overlay::kTargets}, {kForce, Overlay::kForces},
               {kContact, Overlay::kContacts}};
  for (const auto& k : kinds) {
    SCOPED_TRACE(static_cast<int>(k.kind));
    EXPECT_GT(CountColor(all, k.color), 5);
    EXPECT_EQ(CountColor(none, k.color), 0);
    if (k.kind == Overlay::kPaths) {
      EXPECT_GT(CountColor(paths_only, k.color), 5);
    } else {
      EXPECT_EQ(CountColor(paths_only, k.color), 0);
    }
    // Each kind alone draws only itself.
    const Image alone = RenderWith(model, Options(model, {k.kind}), &data);
    for (const auto& other : kinds) {
      if (other.kind == k.kind) continue;
      EXPECT_EQ(CountColor(alone, other.color), 0) << "kind " << static_cast<int>(other.kind);
    }
  }
  // Data only of kinds that are not listed: bit-identical to no overlay.
  OverlayData targets_only;
  targets_only.targets = data.targets;
  const Image unlisted = RenderWith(model, Options(model, {Overlay::kPaths}), &targets_only);
  EXPECT_EQ(unlisted.rgb, none.rgb);
}

TEST(render_overlay, EmptyOverlaysLeaveTheImageBitIdentical) {
  Model model = testing::BasicScene(320, 180);
  const Image plain = RenderWith(model, Options(model, kAllOverlays), nullptr);
  const OverlayData empty;
  EXPECT_EQ(RenderWith(model, Options(model, kAllOverlays), &empty).rgb, plain.rgb);
  const OverlayData data = EveryKind();
  EXPECT_EQ(RenderWith(model, Options(model, {}), &data).rgb, plain.rgb);
  // Empty polylines, a single point, and non-finite points draw nothing either.
  OverlayData degenerate;
  degenerate.paths = {{}, {Vec3(0, 1, 0)}};
  degenerate.trails = {{Vec3(0, 1, 0), Vec3(0, 1, 0)}};
  degenerate.targets = {Vec3(std::nan(""), 0, 0)};
  degenerate.forces = {{Vec3(0, 1, 0), Vec3(0, 0, 0)}};
  EXPECT_EQ(RenderWith(model, Options(model, kAllOverlays), &degenerate).rgb, plain.rgb);
  // Set, then cleared: back to the plain image.
  std::unique_ptr<Renderer> renderer;
  ASSERT_TRUE(Renderer::Create(model, Options(model, kAllOverlays), &renderer).ok());
  Image image;
  renderer->SetOverlay(data);
  ASSERT_TRUE(renderer->Render(testing::InitialSnapshot(model), &image).ok());
  EXPECT_NE(image.rgb, plain.rgb);
  renderer->SetOverlay(empty);
  ASSERT_TRUE(renderer->Render(testing::InitialSnapshot(model), &image).ok());
  EXPECT_EQ(image.rgb, plain.rgb);
}

TEST(render_overlay, SameOverlayGivesIdenticalBytes) {
  const Model model = OverlayScene(320, 180, /*ground=*/true);
  const OverlayData data = EveryKind();
  const RenderOptions options = Options(model, kAllOverlays);
  std::unique_ptr<Renderer> renderer;
  ASSERT_TRUE(Renderer::Create(model, options, &renderer).ok());
  Image a, b;
  renderer->SetOverlay(data);
  ASSERT_TRUE(renderer->Render(testing::InitialSnapshot(model), &a).ok());
  ASSERT_TRUE(renderer->Render(testing::InitialSnapshot(model), &b).ok());
  EXPECT_EQ(a.rgb, b.rgb);
  renderer->SetOverlay(data);  // uploaded again
  ASSERT_TRUE(renderer->Render(testing::InitialSnapshot(model), &b).ok());
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(RenderWith(model, options, &data).rgb, a.rgb);  // a fresh renderer
}

TEST(render_overlay, BodiesHidePathsButNotTargetsOrForces) {
  Model model = OverlayScene(320, 180);
  const int red = AddMaterial(&model, MakeMaterial("#3366cc"));
  AddBody(&model, "ball", testing::Sphere(0.4), Vec3(0, 1, 1), red);  // in front of the path
  OverlayData data;
  data.paths.push_back(HorizontalLine(1.0, 0, -2.5, 2.5, 11));
  data.targets.push_back(Vec3(0.1, 1.05, -0.5));  // behind the ball
  const Image image =
      RenderWith(model, Options(model, {Overlay::kPaths, Overlay::kTargets}), &data);
  // The line of sight to these path points passes through the ball.
  for (double x : {-0.2, 0.0, 0.2}) {
    const Pixel p = Project(model.camera, 320, 180, Vec3(x, 1, 0));
    EXPECT_GT(BestDistance(image, p.x, p.y, 1, kPath), 60) << "path drawn through the ball";
  }
  EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, Vec3(-1.5, 1, 0)), kPath));
  EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, data.targets[0]), kTarget, 0));
}

TEST(render_overlay, PathOnTheGroundIsVisible) {
  // Lying on the ground plane: the depth bias keeps it whole, as if there were no ground.
  OverlayData data;
  data.paths.push_back(HorizontalLine(0.0, 1.0, -2, 2, 9));
  const Model ground = OverlayScene(320, 180, /*ground=*/true);
  const Image image = RenderWith(ground, Options(ground, {Overlay::kPaths}), &data);
  const Model sky = OverlayScene(320, 180, /*ground=*/false);
  const Image reference = RenderWith(sky, Options(sky, {Overlay::kPaths}), &data);
  for (double x = -1.5; x <= 1.5; x += 0.5) {
    EXPECT_TRUE(Shows(image, Project(ground.camera, 320, 180, Vec3(x, 0, 1.0)), kPath))
        << "x = " << x;
  }
  EXPECT_GE(CountColor(image, kPath), 0.95 * CountColor(reference, kPath));
}

TEST(render_overlay, PathPassingBehindTheCameraIsClipped) {
  const Model model = OverlayScene(320, 180);
  OverlayData data;
  // Runs from in front of the camera (z = 6) to well behind it, under it.
  data.paths.push_back({Vec3(0.5, 1.5, -4), Vec3(0.5, 1.5, 0), Vec3(0.5, 1.5, 20)});
  const Image image = RenderWith(model, Options(model, {Overlay::kPaths}), &data);
  EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, Vec3(0.5, 1.5, -2)), kPath));
  EXPECT_TRUE(Shows(image, Project(model.camera, 320, 180, Vec3(0.5, 1.5, 3)), kPath));
  // A thin band, not a smear over the image.
  EXPECT_LT(CountColor(image, kPath), 320 * 180 / 10);
}

TEST(render_overlay, GeometryHoldsOnlyTheListedKinds) {
  const OverlayData data = EveryKind();
  EXPECT_TRUE(render::BuildOverlayGeometry(data, {}, 720).empty());
  EXPECT_TRUE(render::BuildOverlayGeometry(OverlayData{}, kAllOverlays, 720).empty());
  const render::OverlayGeometry paths = render::BuildOverlayGeometry(data, {Overlay::kPaths}, 720);
  EXPECT_EQ(paths.lines.size(), 2u * 10 * 6);  // outline + colour, 10 segments, 2 triangles
  EXPECT_TRUE(paths.sprites.empty());
  const render::OverlayGeometry targets =
      render::BuildOverlayGeometry(data, {Overlay::kTargets}, 720);
  EXPECT_TRUE(targets.lines.empty());
  EXPECT_FALSE(targets.sprites.empty());
}

// --- Preview ------------------------------------------------------------------------------

}  // namespace
}  // namespace guidesim
