#pragma once
// Offscreen frame renderer: OSMesa (llvmpipe), OpenGL 3.3 core. OSMesa and GL types never
// leave lib/render.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/status.h"
#include "math/pose.h"
#include "math/types.h"
#include "scene/model.h"
#include "snapshot/snapshot.h"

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

// Most triangles the per-frame meshes (BodyMesh) of one FrameSnapshot may hold in all, as
// kMaxMeshTriangles for a mesh file; a deformable body's surface has some thousands.
inline constexpr std::size_t kMaxFrameMeshTriangles = 10'000'000;
// Most vertices they may hold in all.
inline constexpr std::size_t kMaxFrameMeshVertices = 10'000'000;

// Not thread-safe: one Renderer must not be used by two threads at once. Render() makes the
// renderer's own OSMesa context current on the calling thread, so a Renderer may move between
// threads, and several Renderers (one per thread) may render in parallel.
class Renderer {
 public:
  // Creates the offscreen context, compiles the shaders and uploads the static mesh of every
  // body, once. Fails (*out null) on bad options (size, samples), a mesh whose geometry was
  // not loaded, or a GL failure. `model` must outlive the renderer.
  static Status Create(const Model& model, const RenderOptions& options,
                       std::unique_ptr<Renderer>* out);
  virtual ~Renderer() = default;

  // Draws `frame` into *out (options.width x options.height, 8-bit sRGB, rows top to
  // bottom): the bodies at frame.poses (one per Model::bodies entry; invisible ones are
  // neither drawn nor cast shadows). A body listed in frame.meshes is drawn, for this frame
  // only, with that surface (body frame, placed by its pose, normals made from its
  // triangles as for a static mesh, casting shadows, back faces culled) instead of its
  // static mesh; the surfaces are streamed into one dynamic buffer each frame.
  // Frames are given in order, each to Render or to AdvanceCamera: a camera that follows a
  // body with smoothing (render/camera.h) depends on every earlier frame, so for it
  // frame.frame must be the frame after the previous call's (an error otherwise); for any
  // other camera the pixels depend on this frame only. Fails (image untouched) on a pose
  // count that is not the body count, a BodyMesh of a body out of range, listed twice or out
  // of body order, with a non-finite or out-of-range vertex or index ("frame 12: body
  // 'blob': per-frame mesh: vertex 3 is not finite (nan, 0, 1)"; the limits of CheckTriMesh,
  // render/tessellate.h), past kMaxFrameMeshTriangles or kMaxFrameMeshVertices, or a GL
  // failure; the renderer stays usable. The same snapshot gives the same bytes.
  virtual Status Render(const FrameSnapshot& frame, Image* out) = 0;

  // Moves the camera on by one frame without drawing (a frame before --frames A, or one kept
  // by --resume), so that the next Render shows what a full render would. A frame out of
  // order for a smoothed follow camera is reported by the next Render.
  virtual void AdvanceCamera(const FrameSnapshot& frame) = 0;

  // Sets what the overlays of the following frames show (kept until set again).
  virtual void SetOverlay(const OverlayData& overlay) = 0;
};

}  // namespace guidesim
