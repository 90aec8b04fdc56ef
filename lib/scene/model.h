#pragma once
// The Model: what the scene file said, validated and with defaults filled in. Immutable
// once loaded; everything that changes during a run lives in sim::State (MuJoCo's
// mjModel / mjData split). Units are SI; angles are stored in radians (the file has degrees).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "math/trimesh.h"
#include "math/types.h"

namespace guidesim {

// Limits of what a scene may ask for (docs/scene-format.md, "Limits"). Past them the scene is
// refused at the value's line with the limit and the number found: counts that would run for
// days or overflow, and values that cannot be simulated in double precision (1e300 sizes
// overflow the inertia, 1e-300 ones make a massless body that ignores gravity).
namespace limits {
inline constexpr int kMaxNameLength = 64;                 // scene and body names (characters)
inline constexpr std::int64_t kMaxFrames = 1'000'000;     // floor(duration * fps) + 1
inline constexpr std::int64_t kMaxTimesteps = 10'000'000;  // ceil(duration / timestep)
inline constexpr int kMaxSubsteps = 1000;                  // substeps per timestep
inline constexpr std::int64_t kMaxSubstepsTotal = 200'000'000;  // timesteps x substeps
inline constexpr std::int64_t kMaxBodies = 100'000;
inline constexpr std::int64_t kMaxCsvRows = 10'000'000;    // (timesteps + 1) x bodies, --csv
inline constexpr double kMinLength = 1e-6;     // sizes, radii, lengths, distances (unit: m)
inline constexpr double kMaxLength = 1e6;
inline constexpr double kMaxCoordinate = 1e6;  // |x|, |y|, |z| of positions and points (m)
inline constexpr double kMinMass = 1e-9;       // a dynamic body's mass, given or computed (kg)
inline constexpr double kMaxMass = 1e12;
inline constexpr double kMaxSpeed = 1e5;            // |velocity| (unit: m/s)
inline constexpr double kMaxAngularSpeed = 1e6;     // |angular_velocity| (unit: degrees/s)
inline constexpr double kMaxForce = 1e12;           // max_force (unit: N)
inline constexpr double kMaxTorque = 1e12;          // max_torque (unit: N m)
inline constexpr double kMaxGravity = 1e4;          // |gravity| (unit: m/s^2)
// Sync groups and scripts (docs/scene-format.md, "sync_groups" and "scripts").
inline constexpr int kMaxSyncGroups = 1000;
inline constexpr int kMaxSyncMembers = 1000;        // members of one sync group
inline constexpr double kMaxSyncValue = 1e6;        // tolerance, |offset|, rate, beats (key units)
inline constexpr int kMaxScripts = 1000;
inline constexpr int kMaxScriptStates = 1000;       // states of one script
}  // namespace limits

// An sRGB colour, components in [0, 1] (as written in the file).
struct Color {
  double r = 0, g = 0, b = 0;
};

struct Material {
  std::string name;              // empty for an inline material
  Color color{0.8, 0.8, 0.8};    // sRGB base colour
  double specular = 0.2;         // strength of the specular highlight, [0, 1]
  double shininess = 32;         // Blinn-Phong exponent, > 0
  bool checker = false;          // a checkerboard of `color` and `checker_color`
  Color checker_color{0.6, 0.6, 0.6};
  double checker_size = 1.0;     // edge of one square (unit: m)
};

enum class ShapeKind { kSphere, kBox, kCapsule, kCylinder, kPlane, kMesh, kCompound };

struct MeshRef {
  std::string file;              // the file found: the scene's folder, then the asset folders
  Vec3 scale{1, 1, 1};
  enum class Collision { kHull, kMesh } collision = Collision::kHull;
  // Geometry read from `file` when the scene is loaded, scaled, in the body (or visual) frame.
  std::shared_ptr<const TriMesh> triangles;
  // Its convex hull (qhull), for `collision: hull` shapes; null otherwise.
  std::shared_ptr<const TriMesh> hull;
};

struct ShapeChild;

struct Shape {
  ShapeKind kind = ShapeKind::kSphere;
  double radius = 0;             // sphere, capsule, cylinder (unit: m)
  Vec3 size{0, 0, 0};            // box: full edge lengths (unit: m)
  double length = 0;             // capsule: between cap centres; cylinder: height; along local Y (m)
  Vec3 normal{0, 1, 0};          // plane: unit normal; the half-space n.x <= offset is solid
  double offset = 0;             // plane (unit: m)
  MeshRef mesh;                  // mesh
  std::vector<ShapeChild> children;  // compound
  FileLoc loc;                   // the shape's node in the file
};

struct ShapeChild {
  Shape shape;
  Vec3 position{0, 0, 0};        // in the body frame (unit: m)
  Quat rotation = Quat::Identity();  // bodyFromChild
};

struct TranslationActuator {
  double max_force = 0;          // |F| <= max_force (unit: N)
  double alpha = 0.2;            // fraction of the gap closed per timestep, (0, 1]
  double basic_distance = 0;     // distance kept between body and target (unit: m)
  bool compensate = true;        // sensor-based compensation of lasting external actions
  double tension = 0;            // Cardinal spline tension, [0, 1)
  bool loop = false;
  std::vector<Vec3> keys;        // world positions the path passes through
  // Not a scene key: set by `render --compare timed` (shot/compare.h). When set, the target
  // is the classic keyframe drive's, moved along the path by the clock (control/target.h,
  // TimedTranslationParam) with this travel time T (unit: s, from the body's spawn_time to
  // the last key; a loop: one lap), and never waits. Unset: the guided target.
  std::optional<double> timed_arrival;
  // Scene key `enabled` (default true): false makes the actuator apply nothing and its target
  // wait at the path's start until a script's `enable` action (docs/guidance.md, "Scripts").
  bool enabled = true;
  FileLoc loc;
};

// Where a rotation target takes its progress from (scene key `sync`, docs/guidance.md,
// "Synchronisation"): its own basic angle (the paper's), or the body's translation target.
enum class RotationSync { kNone, kTranslation };

// An orientation derived from the translation path (scene key `face_path`, docs/guidance.md,
// "Synchronisation"): the body's `forward` along the path's tangent at the translation target,
// its `up` towards the world's up (against gravity), rolled into turns by `bank` times the
// bank angle of a coordinated turn at the cruise speed.
struct FacePath {
  Vec3 forward{0, 0, 1};         // body frame, unit
  Vec3 up{0, 1, 0};              // body frame, unit, not parallel to forward
  double bank = 0;               // [0, 1]: 0 level, 1 a coordinated turn
  FileLoc loc;
};

struct RotationActuator {
  double max_torque = 0;         // |M| <= max_torque (unit: N m)
  double alpha = 0.2;
  double basic_angle = 0;        // (unit: rad)
  bool compensate = true;
  bool loop = false;
  std::string relative_to;       // empty, or a body name
  int relative_to_index = -1;    // index into Model::bodies, -1 if none
  std::vector<Quat> keys;        // orientations (worldFromBody, or relative)
  // Per key interval (key i to key i + 1; a loop's closing one takes the short way): the
  // rotation vector turned as written when both keys are {axis, angle} about one axis (a 0
  // angle is about any), else zero, the short way (WrittenTurns; unit: rad). Empty: all short.
  std::vector<Vec3> turns;
  std::vector<FileLoc> key_locs; // each key's place in the file (check's notes)
  // sync: translation: key i belongs to translation key i; the target's parameter follows the
  // translation target's (never more than basic_angle ahead of the body).
  RotationSync sync = RotationSync::kNone;
  // face_path: no keys in the file; `keys` then holds the derived orientation at each
  // translation key (for the path's length and the report), and sync is kTranslation.
  std::optional<FacePath> face_path;
  // Not a scene key: set by `render --compare timed`, as TranslationActuator::timed_arrival
  // (TimedRotationParam: uniform in the path's parameter).
  std::optional<double> timed_arrival;
  bool enabled = true;           // as TranslationActuator::enabled
  FileLoc loc;
};

// A rotation key as the file wrote it: {axis, angle} (axis unit, angle in rad); none for a
// {quaternion} key.
struct WrittenRotation {
  Vec3 axis{0, 0, 1};
  double angle = 0;
};

// Rotation keys turn as written about one axis (docs/scene-format.md, "Rotation keys"): per
// interval i (key i to key i + 1, open path), the rotation vector axis x (angle[i + 1] -
// angle[i]) when both keys are written about the same axis (either direction; a key of angle
// 0 is about any axis), else zero: the short way (keys about different axes, quaternions).
std::vector<Vec3> WrittenTurns(const std::vector<std::optional<WrittenRotation>>& keys);

struct Visual {
  MeshRef mesh;
  Vec3 position{0, 0, 0};        // bodyFromVisual translation (unit: m)
  Quat rotation = Quat::Identity();
  FileLoc loc;
};

// An implicit deformable body's flesh (scene key `deformable`, issue 11): a rigid core (the
// shape shrunk by `thickness`) under a layer of flesh whose pressure is stiffness x depth.
struct Deformable {
  double thickness = 0;          // T: the flesh over the core (unit: m), 0 < T < smallest half-size
  double stiffness = 0;          // k: pressure per metre of compression (unit: N/m^3), > 0
  double damping = 0;            // beta: Hunt-Crossley dissipation (unit: s/m), >= 0
  // Display only: the bulge's amplitude over the body's indentation (M / d), and its width w
  // (unit: m). Unset: the volume-preserving amplitude 5/12 - d/(6R) (about 0.41), w = 2 d.
  std::optional<double> bulge;
  std::optional<double> bulge_width;
  FileLoc loc;                   // the `deformable` key
};

struct Body {
  std::string name;
  bool is_static = false;
  Shape shape;
  std::optional<double> mass;    // kg, when given instead of density
  double density = 1000;         // kg/m^3, used when mass is not given
  Vec3 position{0, 0, 0};        // world position of the body frame origin (unit: m)
  Quat rotation = Quat::Identity();  // worldFromBody at t = 0
  Vec3 velocity{0, 0, 0};        // world (unit: m/s)
  Vec3 angular_velocity{0, 0, 0};    // world (unit: rad/s)
  double friction = 0.5;
  double restitution = 0.2;
  double damping = 0;            // velocities decay as exp(-damping t): air drag (unit: 1/s)
  int material = -1;             // index into Model::materials
  double spawn_time = 0;         // (unit: s)
  std::optional<FileLoc> spawn_time_loc;  // set when the file gives spawn_time
  // `spawn_time: script`: the body appears only when a script's `spawn` action names it
  // (spawn_time is then 0, unused).
  bool spawn_by_script = false;
  std::optional<Visual> visual;
  std::optional<TranslationActuator> translation;
  std::optional<RotationActuator> rotation_actuator;
  std::optional<FileLoc> actuators_loc;
  std::optional<Deformable> deformable;   // an implicit deformable body (else rigid)
  FileLoc loc;
};

enum class JointType { kHinge, kBall, kFixed };

struct Joint {
  std::string name;              // scene key `name` (optional): what `break_joint` names
  JointType type = JointType::kHinge;
  std::array<int, 2> bodies{-1, -1};  // parent, child: indices into Model::bodies
  std::optional<Vec3> anchor;    // world at t = 0 (unit: m)
  std::optional<Vec3> axis;      // hinge, world at t = 0, unit
  std::optional<std::array<double, 2>> limits;  // hinge (unit: rad)
  std::optional<double> cone;    // ball swing limit (unit: rad)
  FileLoc loc;
};

enum class LightType { kAmbient, kDirectional, kPoint };

struct Light {
  LightType type = LightType::kAmbient;
  Color color{1, 1, 1};
  double intensity = 1.0;
  Vec3 direction{-0.4, -1, -0.3};  // directional: the way the light travels (unit vector)
  Vec3 position{0, 5, 0};          // point (unit: m)
  bool shadows = true;             // directional only
};

enum class Overlay { kPaths, kTargets, kTrails, kForces, kContacts };

struct RenderSettings {
  int width = 1280;              // pixels, 16..8192
  int height = 720;
  int samples = 4;               // 1, 2 or 4
  Color background_top{0.659, 0.784, 0.910};     // "#a8c8e8"
  Color background_bottom{0.659, 0.784, 0.910};  // same as top unless a gradient is given
  bool shadows = true;
  std::vector<Overlay> overlay;
  std::optional<FileLoc> overlay_loc;
};

struct Camera {
  Vec3 position{0, 3, 12};
  Vec3 look_at{0, 0, 0};
  std::string follow;            // empty, or the body to aim at every frame
  int follow_index = -1;
  // `follow: {body, offset, smoothing}`: the camera also moves with the body, at
  // body position + offset (world axes), aiming at the body. `follow: NAME` only aims.
  bool follow_moves = false;
  Vec3 follow_offset{0, 0, 0};   // (unit: m); from the file, or position - body's position
  double follow_smoothing = 0;   // time constant of the camera's lag (unit: s); 0: rigid
  Vec3 up{0, 1, 0};
  double fov = DegToRad(45);     // vertical field of view (unit: rad)
};

// --- Synchronisation (docs/guidance.md, "Synchronisation" and "Scripts") ---------------------

enum class ActuatorKind { kTranslation, kRotation };

// One actuator of one body, as sync groups and scripts name it: `{body: NAME, actuator:
// translation | rotation}` (actuator defaults to translation).
struct ActuatorRef {
  int body = -1;                 // index into Model::bodies; the body has that actuator
  ActuatorKind kind = ActuatorKind::kTranslation;
};

// A member of a sync group. Its progress is p = u / rate + offset, u its target's parameter
// (key units). Scene keys: body, actuator, offset, and one of rate or beats (a looped
// actuator: rate = beats x its key count, so `beats` whole loops per group key interval).
struct SyncMember {
  ActuatorRef actuator;
  double offset = 0;             // key units added to the progress: 1 = one key behind
  double rate = 1;               // the member's key units per unit of group progress, > 0
  FileLoc loc;
};

// Scene key `sync_groups`: actuators whose targets advance together. Each timestep, after
// every member's own advance (section 3), no target may be more than `tolerance` ahead of the
// slowest member's progress: u <= rate (p_min + tolerance - offset), never backwards. Members
// whose body has not appeared, whose actuator is disabled, or whose open path is done hold
// nobody back. The timed drive (render --compare timed) ignores groups.
struct SyncGroup {
  std::string name;
  double tolerance = 0.1;        // group key units, > 0
  std::vector<SyncMember> members;  // at least 2, each actuator in at most one group
  FileLoc loc;
};

// What a script transition waits for (the `when:` mapping, exactly one key).
struct ScriptEvent {
  enum class Kind {
    kKeyReached,   // key_reached: {body, actuator, key}: the target's parameter >= key
    kPathEnd,      // path_end: NAME or {body, actuator}: an open path's target at its last key
    kContact,      // contact: [A, B]: a contact between A and B started in the last timestep
    kTime,         // time: t: the simulation time >= t (unit: s)
    kAfter,        // after: d: d seconds since the script entered this state (unit: s)
    kPathDist,     // path_dist: {body, above, for}: the body's path_dist > above for `for` s
  };
  Kind kind = Kind::kTime;
  ActuatorRef actuator;          // key_reached, path_end; path_dist: translation
  int key = 0;                   // key_reached
  std::array<int, 2> bodies{-1, -1};  // contact: indices into Model::bodies, a != b
  double seconds = 0;            // time, after; path_dist: the duration (for)
  double above = 0;              // path_dist threshold (unit: m)
  FileLoc loc;
};

// What entering a state does (the `enter:` list, one key per item).
struct ScriptAction {
  enum class Kind {
    kSetPath,      // set_path: {body, actuator, keys, tension?, loop?}: a new path, target at 0
    kSet,          // set: {body, actuator, max_force|max_torque, basic_distance|basic_angle}
    kEnable,       // enable: NAME or {body, actuator}
    kDisable,      // disable: NAME or {body, actuator}
    kSpawn,        // spawn: NAME: the body appears now (if it has not yet)
    kBreakJoint,   // break_joint: NAME: the joint stops acting, for good
  };
  Kind kind = Kind::kEnable;
  ActuatorRef actuator;          // set_path, set, enable, disable
  // set_path: the keys (translation: world points; rotation: orientations, relative_to as
  // the actuator's), tension and loop (default: the actuator's), and its slot: index into
  // CompiledModel::script_paths / script_rotation_paths, in file order.
  std::vector<Vec3> keys;
  std::vector<Quat> rotation_keys;
  std::vector<Vec3> rotation_turns;  // as RotationActuator::turns
  double tension = 0;
  bool loop = false;
  int slot = -1;
  std::optional<double> limit;   // set: max_force (N) or max_torque (N m)
  std::optional<double> basic;   // set: basic_distance (m) or basic_angle (rad)
  int body = -1;                 // spawn
  int joint = -1;                // break_joint: index into Model::joints
  FileLoc loc;
};

struct ScriptTransition {
  ScriptEvent when;
  int to = -1;                   // index into Script::states
  FileLoc loc;
};

struct ScriptStateDef {
  std::string name;
  std::vector<ScriptAction> enter;
  std::vector<ScriptTransition> transitions;  // tried in file order; the first that holds fires
  FileLoc loc;
};

// Scene key `scripts`: a finite-state graph (the paper's conclusion: "a finite-state graph
// layer to add synchronization constraints"). One state at a time; every timestep, before
// the guidance, the scripts are run in file order: a transition whose event holds enters its
// state (its `enter` actions, in order), whose transitions are tried at once too (a chain of
// transitions in one timestep; cycles without an `after` delay are refused).
struct Script {
  std::string name;
  int initial = 0;               // index into states (scene key `initial`; default the first)
  std::vector<ScriptStateDef> states;
  FileLoc loc;
};

struct Model {
  std::string file;              // the scene file as given on the command line
  std::string name;
  double duration = 0;           // (unit: s)
  double timestep = 0.02;        // control step dt of the paper (unit: s)
  int substeps = 10;             // physics substeps per timestep
  double fps = 30;
  Vec3 gravity{0, -9.81, 0};     // (unit: m/s^2)
  RenderSettings render;
  Camera camera;
  std::vector<Light> lights;
  std::vector<Material> materials;  // named materials first, then inline ones, then the default
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  std::vector<SyncGroup> sync_groups;
  std::vector<Script> scripts;
  // The number of set_path actions of each actuator kind (their slots are 0 .. n-1).
  int script_path_count = 0, script_rotation_path_count = 0;
  FileLoc duration_loc;          // the `duration` value, where count limits are reported
  std::optional<FileLoc> timestep_loc;  // the `timestep` value, when the file gives it

  // Frames i = 0 .. floor(duration * fps); frame i shows time i / fps. Computed in double
  // and saturated (a loaded model has at most limits::kMaxFrames).
  int FrameCount() const;
  std::int64_t FrameCount64() const;
  // Control timesteps to reach `duration`: ceil(duration / timestep - 1e-9), at least 0,
  // saturated at INT64_MAX (a loaded model has at most limits::kMaxTimesteps).
  std::int64_t StepCount() const;
  double FrameTime(int i) const { return i / fps; }
  // Index of the body called `name`, or -1.
  int FindBody(const std::string& body_name) const;
};

// The formulas behind FrameCount() and StepCount(), in double and not saturated, for the
// limit checks and their messages (the loader's included): one place for each formula.
// floor(duration * fps + 1e-9) + 1 (the epsilon keeps 0.7 s * 30 fps at 21 frames, not 20).
double FramesFor(double duration, double fps);
// ceil(duration / timestep - 1e-9); 0 unless timestep > 0.
double StepsFor(double duration, double timestep);

// The error for `simulate --csv` when the telemetry would have more than limits::kMaxCsvRows
// rows ((StepCount() + 1) x bodies), at the `duration` value; nullopt when within the limit.
std::optional<Diagnostic> CheckCsvRows(const Model& model);

// A count for messages: the whole number when it fits (1234567), else like "1.2e+300".
std::string FormatCount(double count);

}  // namespace guidesim
