#pragma once
// Offscreen frame renderer: OSMesa (llvmpipe), OpenGL 3.3 core. OSMesa and GL types never
// leave lib/render.
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "math/pose.h"
#include "math/types.h"
#include "scene/model.h"

namespace guidesim {

// Size and quality of the frames; defaults come from the scene's `render` block and the
// command line may override them.
struct RenderOptions {
  int width = 1280;
  int height = 720;
  int samples = 4;               // 1, 2 or 4
  bool shadows = true;
  std::vector<Overlay> overlays;  // which parts of OverlayData to draw
  static RenderOptions FromModel(const Model& model);
};

// Not thread-safe: one Renderer must not be used by two threads at once. Render() makes the
// renderer's own OSMesa context current on the calling thread, so a Renderer may move between
// threads, and several Renderers (one per thread) may render in parallel.
// Debug drawing over a frame (render.overlay, --overlay), in world coordinates, in colours
// that stand out; the paper's Figure 1. Which parts are drawn is RenderOptions::overlays.
struct OverlayData {
  struct Arrow {
    Vec3 origin{0, 0, 0};
    Vec3 vector{0, 0, 0};        // already scaled to metres
  };
  std::vector<std::vector<Vec3>> paths;   // each actuator's translation path, as a polyline
  std::vector<Vec3> targets;              // the current translation targets
  std::vector<std::vector<Vec3>> trails;  // past positions of each guided body, oldest first
  std::vector<Arrow> forces;              // actuator forces, scaled by max_force
  std::vector<Arrow> contacts;            // contact points and normals
};

class Renderer {
 public:
  // Creates the offscreen context, compiles the shaders and builds a mesh for every body.
  // Returns null and sets *error on failure. `model` must outlive the renderer.
  static std::unique_ptr<Renderer> Create(const Model& model, const RenderOptions& options,
                                          std::string* error);
  virtual ~Renderer() = default;

  // Draws the next frame, with the bodies at `poses` (one per Model::bodies entry), into *out
  // (options.width x options.height, 8-bit sRGB, rows top to bottom). Each call is one frame:
  // the first is frame 0. A camera that follows a body with smoothing (render/camera.h)
  // depends on the earlier frames, so every frame that is not drawn must be passed to
  // AdvanceCamera instead, in order; for any other camera the pixels depend on `poses` only.
  virtual bool Render(const std::vector<BodyPose>& poses, Image* out, std::string* error) = 0;

  // Moves the camera on by one frame without drawing (a frame before --frames A, or one kept
  // by --resume), so that the next Render shows what a full render would.
  virtual void AdvanceCamera(const std::vector<BodyPose>& poses) = 0;

  // Sets what the overlays of the following frames show (kept until set again).
  virtual void SetOverlay(const OverlayData& overlay) = 0;
};

}  // namespace guidesim
