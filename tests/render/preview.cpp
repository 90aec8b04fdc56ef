// render_preview OUT_DIR: writes 1280x720 (and 160x90) renders of the test scenes as PNGs,
// to look at by eye. Not a test.
#include <cstdio>
#include <memory>
#include <string>

#include "io/png.h"
#include "render/renderer.h"
#include "scenes.h"

using namespace guidesim;

static bool RenderTo(const Model& model, const std::string& path) {
  std::unique_ptr<Renderer> renderer;
  Image image;
  Status s = Renderer::Create(model, RenderOptions::FromModel(model), &renderer);
  if (s.ok()) s = renderer->Render(testing::InitialSnapshot(model), &image);
  if (s.ok()) s = WritePng(path, image);
  if (!s.ok()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message().c_str());
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  bool ok = RenderTo(testing::BasicScene(1280, 720), dir + "/basic_1280x720.png");
  ok = RenderTo(testing::BasicScene(160, 90), dir + "/basic_160x90.png") && ok;
  ok = RenderTo(testing::ManyPrimitivesScene(1280, 720), dir + "/many_1280x720.png") && ok;
  Model closeup = testing::BasicScene(1280, 720);
  closeup.camera.position = Vec3(-2.2, 1.4, 2.6);
  closeup.camera.look_at = Vec3(-1.2, 0.4, 0.3);
  ok = RenderTo(closeup, dir + "/closeup_1280x720.png") && ok;
  // A wall plane, checkered moving bodies, a point light and a gradient sky.
  Model extras = testing::BasicScene(1280, 720);
  extras.render.background_top = testing::Hex("#30508a");
  extras.render.background_bottom = testing::Hex("#e8d8c0");
  Light lamp;
  lamp.type = LightType::kPoint;
  lamp.position = Vec3(1.5, 2.5, 2.5);
  lamp.color = testing::Hex("#ffeecc");
  lamp.intensity = 6;
  extras.lights.push_back(lamp);
  const int wall = testing::AddMaterial(&extras, testing::CheckerMaterial("#c8d0e0", "#a0a8b8", 0.5));
  testing::AddBody(&extras, "wall", testing::Plane(Vec3::UnitZ(), -3), Vec3::Zero(), wall)
      .is_static = true;
  extras.bodies[2].material = wall;   // the box: a checkerboard in its own frame
  extras.bodies[1].material = testing::AddMaterial(&extras, testing::CheckerMaterial("#dd3333", "#ffffff", 0.25));
  ok = RenderTo(extras, dir + "/extras_1280x720.png") && ok;
  return ok ? 0 : 1;
}
