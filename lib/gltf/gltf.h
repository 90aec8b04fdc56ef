#pragma once
// glTF 2.0 export of a shot (docs/export.md): one node per body with the mesh the renderer
// draws, a PBR material per scene material, the camera (a followed body baked frame by
// frame), the lights (KHR_lights_punctual), one animation with a translation and a rotation
// key per body per frame, and the deformable bodies' per-frame surfaces as morph targets.
// Written with tinygltf, which stays inside lib/gltf: no tinygltf type in this header.
//
// Use: Begin(model), then AddFrame for every frame of the shot in order from frame 0
// (SkipFrame for frames before the first exported one: the camera rig needs them), then
// Write (or Finish for the bytes). The same frames give the same bytes.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/status.h"
#include "math/types.h"
#include "scene/model.h"
#include "snapshot/snapshot.h"

namespace guidesim {

// Limits of an export (named in their error messages).
// Bytes of geometry and animation data in the file's one buffer: tinygltf writes buffer
// offsets as 32-bit ints, and the whole file is held in memory (twice) while written.
inline constexpr std::size_t kMaxGltfBufferBytes = std::size_t{1} << 30;  // 1 GiB
// Morph targets (frames with a deformed surface) of one deformable body.
inline constexpr int kMaxGltfMorphTargets = 10'000;

struct GltfOptions {
  // true: a .glb (binary container, the buffer in its BIN chunk); false: a .gltf (JSON) with
  // the buffer embedded as a base64 data URI. Either way one self-contained file.
  bool binary = true;
  std::string generator = "guidesim";   // asset.generator
};

struct GltfStats {
  std::int64_t frames = 0;       // frames in the animation
  int bodies = 0;                // body nodes
  int morph_targets = 0;         // over all deformable bodies
  std::size_t buffer_bytes = 0;  // binary data (geometry, animation)
  std::size_t file_bytes = 0;    // the written file
};

class GltfExporter {
 public:
  GltfExporter();
  ~GltfExporter();
  GltfExporter(const GltfExporter&) = delete;
  GltfExporter& operator=(const GltfExporter&) = delete;

  // Tessellates every body (as lib/render does). `model` must outlive the exporter. Fails on
  // a mesh whose geometry was not loaded ("body 'x': mesh 'a.obj' has no triangles ...").
  Status Begin(const Model& model, const GltfOptions& options);
  // A frame before the first exported one: only advances the camera rig.
  Status SkipFrame(const FrameSnapshot& frame);
  // The next frame of the animation. Frames come in order, each the one after the previous
  // call's (SkipFrame or AddFrame). Fails on a frame out of order, a pose count that is not
  // the body count, a per-frame mesh of a body that is not deformable, listed twice or out of
  // order, or whose vertex or triangle count differs from the rest mesh ("frame 12: body
  // 'blob': per-frame mesh has 2398 vertices, the rest mesh 2400"), past the limits above.
  Status AddFrame(const FrameSnapshot& frame);
  // The file's bytes (.glb or .gltf per options.binary). Fails when no frame was added.
  Status Finish(std::string* bytes, GltfStats* stats);
  // Finish, then the bytes written to `path` atomically (core/atomic_file.h).
  Status Write(const std::string& path, GltfStats* stats);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The mapping's formulas, public for the tests and docs/export.md.
// sRGB transfer function inverse (IEC 61966-2-1), c in [0, 1].
double GltfSrgbToLinear(double c);
// PBR roughness from a Blinn-Phong exponent n: (2 / (n + 2))^(1/4). The Blinn-Phong lobe of
// exponent n matches a microfacet lobe of width alpha = sqrt(2 / (n + 2)) (Walter et al. 2007),
// and glTF's alpha is roughness^2 (docs/export.md). In (0, 1]; n = 32 gives 0.49.
double GltfRoughnessFromShininess(double shininess);
// worldFromNode rotation of a glTF camera at `eye` looking at `target` with `up` as the up
// hint: the node's -Z towards the target, +Y the image's up (the renderer's look-at).
Quat GltfLookRotation(const Vec3& eye, const Vec3& target, const Vec3& up);
// glTF light intensity (directional: lux; point: candela) for a scene light's intensity:
// pi x intensity, so the Lambert term (albedo / pi) E n.l of a glTF renderer is the
// renderer's albedo x intensity x n.l.
double GltfLightIntensity(double scene_intensity);

}  // namespace guidesim
