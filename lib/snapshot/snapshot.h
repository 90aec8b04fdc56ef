#pragma once
// The frame-snapshot stage between simulation and rendering: everything one frame shows.
// The simulation (sim/frames.h) makes one FrameSnapshot per frame; the simulation cache
// (cache/) stores them; the renderer (render/) draws them and nothing else. Plain data, no
// behaviour, so that a snapshot read back from a cache is the same, bit for bit, as the one
// the simulation made (and the frame drawn from it the same, byte for byte).
#include <cstdint>
#include <vector>

#include "math/pose.h"
#include "math/trimesh.h"
#include "math/types.h"

namespace guidesim {

// The overlay marks of one body with a translation actuator (the paper's Figure 1).
struct GuideMark {
  int body = -1;                 // index in Model::bodies
  bool active = false;           // spawned; the marks below mean nothing before
  Vec3 target{0, 0, 0};          // the translation target (unit: m)
  Vec3 force{0, 0, 0};           // the actuator force divided by max_force (dimensionless)
  // The body frame origin at the end of every control timestep since the previous snapshot
  // (the first snapshot: since t = 0, the initial position included), oldest first: the
  // trail is the concatenation of these over the frames so far, then the frame's own pose.
  std::vector<Vec3> trail;
};

// A contact point touching at the frame (speculative contacts still apart are left out).
struct ContactMark {
  Vec3 point{0, 0, 0};           // midway between the two surfaces (unit: m)
  Vec3 normal{0, 1, 0};          // unit, from the first body towards the second
  int body_a = -1;               // the first and the second body (index in Model::bodies)
  int body_b = -1;
};

// One guided body (a body with a translation or a rotation actuator) at the end of one
// control timestep: the guidance columns of the telemetry CSV (docs/telemetry.md), the same
// numbers bit for bit. For the report and the export; not drawn.
struct GuideSample {
  int body = -1;                 // index in Model::bodies
  double time = 0;               // the state's time, step x timestep (unit: s)
  Vec3 position{0, 0, 0};        // frame origin (px, py, pz; unit: m)
  Quat rotation = Quat::Identity();  // worldFromBody (qw..qz)
  bool has_translation = false;  // the fields down to external_force are set only then
  double target_u = 0;           // the translation target's path parameter (key units)
  Vec3 target{0, 0, 0};          // the target point (unit: m)
  double path_dist = 0;          // distance of the guided point to the path (unit: m)
  Vec3 force{0, 0, 0};           // actuator force after clamping (unit: N)
  bool force_saturated = false;  // clamped to max_force
  Vec3 external_force{0, 0, 0};  // the sensor's estimate of the external force (unit: N)
  bool has_rotation = false;     // the fields below are set only then
  double target_ru = 0;          // the rotation target's parameter (key units)
  double rot_err = 0;            // angle to the rotation target (unit: rad)
  Vec3 torque{0, 0, 0};          // actuator torque after clamping (unit: N m)
  bool torque_saturated = false; // clamped to max_torque
  bool in_contact = false;       // pushed by a contact during the timestep ending here
  // The actuator was disabled (`enabled: false`, a script's disable) during the timestep
  // that follows: it applies nothing, its target waits (docs/guidance.md, "Scripts").
  bool translation_off = false, rotation_off = false;
};

// The surface of a body whose shape changes (deformable bodies), this frame, in the body
// frame: it replaces the body's static mesh for this frame only.
struct BodyMesh {
  int body = -1;                 // index in Model::bodies
  TriMesh mesh;                  // vertices in the body frame (unit: m), CCW triangles
};

struct FrameSnapshot {
  std::int64_t frame = 0;        // 0-based frame index
  double time = 0;               // frame / fps (unit: s)
  std::vector<BodyPose> poses;   // one per Model::bodies entry
  std::vector<GuideMark> guides; // one per body with a translation actuator, in body order
  std::vector<ContactMark> contacts;  // touching contacts, in detection order
  std::vector<BodyMesh> meshes;  // per-frame surfaces, in body order; empty for rigid scenes
  // Every active guided body at the end of every control timestep since the previous
  // snapshot up to this frame's time, included (the first snapshot: t = 0), in time order,
  // then body order: the concatenation over all frames is the telemetry of the guided
  // bodies up to the last frame's time.
  std::vector<GuideSample> samples;
};

}  // namespace guidesim
