// The scene file reader: format v1 (docs/scene-format.md), fully validated.
//
// Every problem is reported (not just the first), each at the 1-based line and column of the
// offending value, as `PREFIX: PATH must be ... (got X)` where PREFIX names the item
// (`body 'ball'`, `bodies[2]`, `lights[0]`, `joints[1]`, `material 'red'`) and PATH the key
// inside it. Errors are emitted in file order. The Model is returned only when there are none.
#include "scene/loader.h"

#include "math/path_frame.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <system_error>

#include "core/regular_file.h"
#include "core/status.h"
#include "io/mesh.h"
#include "io/mesh_isolation.h"
#include "scene/yaml_reader.h"

namespace guidesim {
namespace {

using scene_internal::DidYouMean;  // prefer r_.DidYouMean: it has a work budget
using scene_internal::MapView;
using scene_internal::Range;
using scene_internal::Reader;
using scene_internal::Val;

namespace fs = std::filesystem;

const Vec3 kDefaultLightDirection{-0.4, -1, -0.3};

bool IsValidName(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// The value of the `name` key of the map `n` when it is a valid name of at most
// limits::kMaxNameLength characters; "" otherwise (read without changing the node).
std::string ValidNameIn(const YAML::Node& n) {
  if (!n.IsMap()) return "";
  for (const auto& kv : n) {
    if (kv.first.IsScalar() && kv.first.Scalar() == "name") {
      const bool ok = kv.second.IsScalar() && IsValidName(kv.second.Scalar()) &&
                      kv.second.Scalar().size() <= static_cast<size_t>(limits::kMaxNameLength);
      return ok ? kv.second.Scalar() : std::string();
    }
  }
  return "";
}

// "%g" of a number, for messages.
std::string G(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// An angle given in degrees that looks like one written in radians: within 0.25% of a
// multiple k pi/12 (k = 1..24: 0.2618, 0.5236, 0.7854, ..., 1.5708, ..., 3.1416, ..., 6.2832),
// and not a whole or half number (30, 2.5 and 5.5 are ordinary degrees). Returns k, or 0.
int RadianMultiple(double deg) {
  const double a = std::abs(deg);
  constexpr double kStep = kPi / 12;
  if (!(a > 0) || a > 24.5 * kStep) return 0;
  if (std::abs(2 * a - std::round(2 * a)) < 1e-9) return 0;
  const double k = std::round(a / kStep);
  if (k < 1 || k > 24 || std::abs(a - k * kStep) > 0.0025 * k * kStep) return 0;
  return static_cast<int>(k);
}

// Volume of a shape (m^3) as lib/sim's mass properties count it: compound children add up,
// a mesh with collision: hull weighs as its hull. 0 when unknown (e.g. a mesh not read).
double ShapeVolume(const Shape& s) {
  const double r = s.radius;
  switch (s.kind) {
    case ShapeKind::kSphere: return 4.0 / 3.0 * kPi * r * r * r;
    case ShapeKind::kBox: return s.size.x() * s.size.y() * s.size.z();
    case ShapeKind::kCylinder: return kPi * r * r * s.length;
    case ShapeKind::kCapsule: return kPi * r * r * s.length + 4.0 / 3.0 * kPi * r * r * r;
    case ShapeKind::kCompound: {
      double v = 0;
      for (const ShapeChild& c : s.children) v += ShapeVolume(c.shape);
      return v;
    }
    case ShapeKind::kMesh: {
      const TriMesh* solid = s.mesh.collision == MeshRef::Collision::kHull && s.mesh.hull
                                 ? s.mesh.hull.get()
                                 : s.mesh.triangles.get();
      return solid ? std::abs(SignedVolume(*solid)) : 0;
    }
    case ShapeKind::kPlane: return 0;
  }
  return 0;
}

// ---- deformable bodies (scene key `deformable`, issue 11) ----------------------------------

// Limits of the `deformable` key (docs/scene-format.md, "Limits").
constexpr double kMaxStiffness = 1e12;      // deformable.stiffness (unit: N/m^3)
constexpr double kMaxFleshDamping = 1e3;    // deformable.damping (unit: s/m)
constexpr double kMaxBulge = 100;           // deformable.bulge (M / indentation)

// The shape form named under a body's `shape` (its first known key), or "" when there is none.
std::string ShapeFormOf(const MapView::Entry* shape) {
  if (!shape || !shape->value.node.IsMap()) return "";
  static const std::vector<std::string> kForms = {"sphere", "box",  "capsule", "cylinder",
                                                  "plane",  "mesh", "compound"};
  for (const auto& kv : shape->value.node) {
    if (!kv.first.IsScalar()) continue;
    if (std::find(kForms.begin(), kForms.end(), kv.first.Scalar()) != kForms.end()) {
      return kv.first.Scalar();
    }
  }
  return "";
}

// The smallest half-size of a sphere, capsule, box or cylinder (m), which a deformable body's
// thickness must stay under (its core is the shape shrunk by the thickness), and what it is.
struct HalfSize {
  double value = 0;
  std::string what;
};
HalfSize SmallestHalfSize(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::kSphere: return {s.radius, "the sphere's radius"};
    case ShapeKind::kCapsule: return {s.radius, "the capsule's radius"};
    case ShapeKind::kBox: return {s.size.minCoeff() / 2, "half the box's smallest edge"};
    case ShapeKind::kCylinder:
      if (s.radius <= s.length / 2) return {s.radius, "the cylinder's radius"};
      return {s.length / 2, "half the cylinder's length"};
    default: return {0, ""};
  }
}

// Reads one scene document into a Model.
class SceneReader {
 public:
  SceneReader(Reader& r, Model& model, std::string base_dir)
      : r_(r), m_(model), base_dir_(std::move(base_dir)) {}
  // Folders searched for relative mesh files after base_dir_ (LoadOptions::asset_dirs).
  void SetAssetDirs(std::vector<std::string> dirs) { asset_dirs_ = std::move(dirs); }

  void Read(const Val& root);
  // The warnings found (valid input that is probably not what was meant), in file order.
  std::vector<Diagnostic> TakeWarnings();

 private:
  // What a shape may be, given where it is.
  struct ShapeContext {
    bool is_static = false;
    bool type_known = true;  // false when the body's `type` was invalid: skip type checks
    bool in_compound = false;
  };

  void ReadRender(const Val& v);
  void ReadCamera(const Val& v);
  void ReadLights(const Val& v);
  void ReadLight(const Val& v);
  void ReadMaterials(const Val& v);
  bool ReadMaterialFields(const Val& v, Material& mat);
  void ReadBodies(const Val& v);
  void ReadBody(const Val& v, size_t index);
  bool ReadShape(const Val& v, const ShapeContext& ctx, Shape& out);
  // `mesh_loc`: the `mesh` key, where problems with the file's geometry are reported.
  bool ReadMesh(const Val& v, const FileLoc& mesh_loc, bool allow_collision,
                const ShapeContext& ctx, MeshRef& out);
  // Reads the geometry of `out.file` (scaled) into out.triangles, and out.hull for collision
  // hull shapes; reports unreadable, empty and flat meshes, and open meshes on dynamic bodies.
  bool LoadMeshGeometry(const Val& v, const FileLoc& mesh_loc, const std::string& file,
                        bool is_visual, const ShapeContext& ctx, MeshRef& out);
  // `written` (if given): the {axis, angle} as written, or none for a quaternion.
  bool ReadRotation(const Val& v, Quat& out, std::optional<WrittenRotation>* written = nullptr);
  void ReadVisual(const Val& v, const FileLoc& key_loc, Body& body);
  void ReadActuators(const Val& v, Body& body, size_t body_index);
  // `loop`: the rotation's own `loop` key, if given (it must be the translation's).
  void ReadFacePath(const Val& v, const FileLoc& key_loc, const Body& body,
                    const std::optional<Val>& loop, RotationActuator& a);
  // The body's `deformable` key `e` (of the body's map `body_map`) into body.deformable;
  // `shape_ok`: body.shape was read without error (its size is then checked against).
  void ReadDeformable(const MapView& body_map, const MapView::Entry& e, bool shape_ok, Body& body);
  void ReadJoints(const Val& v);
  void ReadJoint(const Val& v, size_t index);

  // Sync groups and scripts (docs/guidance.md, "Synchronisation" and "Scripts"), read after
  // the bodies and joints they name.
  void ReadSyncGroups(const Val& v);
  bool ReadSyncMember(const Val& v, SyncMember& out);
  void ReadScripts(const Val& v);
  void ReadScript(const Val& v, std::map<std::string, int>& script_lines);
  // A script's state names (index and line of the first of each), for `to` and `initial`.
  struct StateNames {
    std::map<std::string, std::pair<size_t, int>> index;
    std::vector<std::string> names;  // in file order, for messages
  };
  void ReadScriptState(const Val& v, size_t index, const StateNames& names,
                       ScriptStateDef& out);
  bool ReadAction(const Val& v, ScriptAction& out);
  bool ReadSetPath(const Val& v, ScriptAction& out);
  bool ReadSet(const Val& v, ScriptAction& out);
  bool ReadEvent(const Val& v, ScriptEvent& out);
  // A state named `name`'s index, or -1 after "names an unknown state" at `v`.
  int ResolveState(const Val& v, const std::string& name, const StateNames& names);
  // Unreachable states (warnings) and cycles of transitions without `after` (an error) of a
  // script read without errors; `state_prefixes`: how messages name each state.
  void CheckScriptGraph(const Script& s, const std::vector<std::string>& state_prefixes);
  // `map` with exactly one of its known keys (`what`: "an action", "an event"); reports
  // 0 or 2+ keys at the map and returns false.
  bool ExactlyOneKey(const MapView& map, const char* what, const std::vector<std::string>& keys);
  // NAME (the body's translation) or {body, actuator} at `v`, into `out`, the body having that
  // actuator. `for_script`: a missing actuator's message suggests a disabled one.
  bool ReadActuatorRef(const Val& v, bool for_script, ActuatorRef& out);
  // The `body` (required) and `actuator` (default translation) keys of `map`, as above.
  bool ReadActuatorKeys(MapView& map, bool for_script, ActuatorRef& out);
  // Reports at `at` when the body of `ref` has no such actuator.
  bool CheckHasActuator(const Val& at, const ActuatorRef& ref, bool for_script);
  // "the translation actuator of body 'ball'".
  std::string ActuatorName(const ActuatorRef& ref) const;
  // Index of the body `name`, reporting "names an unknown body" at `v` when there is none.
  int ResolveBody(const Val& v, const std::string& name);

  // "a and b are given together; give only one" at the later of the two keys.
  void ErrorTogether(const MapView& map, const MapView::Entry& a, const MapView::Entry& b);

  // Limits (model.h, limits::): typed reads that also refuse values that cannot be simulated.
  // A length (size, radius, distance) in [kMinLength, kMaxLength] m.
  bool Length(const Val& v, double& out);
  // A point or position: a vector whose components are within +-kMaxCoordinate m.
  bool Point(const Val& v, Vec3& out);
  // `what` (e.g. "a speed") of magnitude |x| at most `max` `unit`; reports at v otherwise.
  bool MaxNorm(const Val& v, const Vec3& x, double max, const char* unit, const char* what);
  // A number in (0, max] `unit`.
  bool PositiveUpTo(const Val& v, double& out, double max, const char* unit);
  // The scene name: an identifier of at most kMaxNameLength characters.
  bool CheckName(const Val& v, const std::string& name, const char* what);
  // The mass of a dynamic body (given, or density x volume) within [kMinMass, kMaxMass].
  void CheckMass(const MapView& map, const Body& b);
  // Frames, timesteps and substeps within their limits (at the end of Read).
  void CheckCounts();

  // Warnings: `LABEL TEXT` at the value.
  void Warn(const Val& v, const std::string& text);
  // Warns when an angle in degrees looks like radians (RadianMultiple).
  void WarnIfRadians(const Val& v, double deg);

  Reader& r_;
  Model& m_;
  std::string base_dir_;
  std::map<std::string, size_t> material_index_;  // named materials
  std::map<std::string, size_t> body_index_;       // valid, unique body names
  std::vector<std::string> body_names_;
  std::vector<std::string> material_names_;
  // Cross references resolved once every body is known.
  struct PendingRelative {
    size_t body;
    Val value;
    std::string name;
  };
  std::vector<PendingRelative> pending_relative_;
  // The actuators the file gives (body index, ActuatorKind), read with errors or not: a
  // reference to one that failed to read is not reported again as missing.
  std::set<std::pair<size_t, int>> actuator_given_;
  // Named joints: index into Model::joints of the first joint of each name, and the line of
  // the first joint item of each name (for duplicates).
  std::map<std::string, size_t> joint_index_;
  std::map<std::string, std::pair<size_t, int>> joint_first_;  // name -> (item index, line)
  std::vector<std::string> joint_names_;
  // Bodies with `spawn_time: script` (index, the value), and which a `spawn` action names.
  struct ScriptSpawned {
    size_t body;
    Val value;
  };
  std::vector<ScriptSpawned> spawn_by_script_;
  std::set<int> spawned_;
  std::vector<Diagnostic> warnings_;
  // Top-level values the count limits are checked against (set when read without error).
  std::optional<Val> duration_val_, timestep_val_, substeps_val_, fps_val_;
  bool counts_ok_ = true;  // false when one of them had an error (no count checks then)
  // Meshes read so far, by resolved file and scale: a file used by many bodies is read, checked
  // and hulled once, and its geometry shared.
  struct CachedMesh {
    Status read;  // from ReadMeshFileIsolated
    std::shared_ptr<const TriMesh> triangles;
    MeshTopology topology;
    bool hull_done = false;
    Status hull;  // from ConvexHull
    std::shared_ptr<const TriMesh> hull_mesh;
  };
  std::map<std::pair<std::string, std::array<double, 3>>, CachedMesh> mesh_cache_;
  std::vector<std::string> asset_dirs_;  // searched after base_dir_ for relative mesh files
};

void SceneReader::ErrorTogether(const MapView& map, const MapView::Entry& a,
                                const MapView::Entry& b) {
  const bool a_first = a.key_loc.line != b.key_loc.line ? a.key_loc.line < b.key_loc.line
                                                        : a.key_loc.col < b.key_loc.col;
  const MapView::Entry& first = a_first ? a : b;
  const MapView::Entry& second = a_first ? b : a;
  r_.ErrorInItem(map.self(), second.key_loc,
                 map.KeyPath(first.key) + " and " + map.KeyPath(second.key) +
                     " are given together; give only one");
}

void SceneReader::Read(const Val& root) {
  MapView top(r_, root,
              {"guidesim", "name", "duration", "timestep", "substeps", "fps", "gravity", "render",
               "camera", "lights", "materials", "bodies", "joints", "sync_groups", "scripts"});
  if (!top.ok()) return;

  if (auto v = top.Require("guidesim")) {
    int version = 0;
    if (r_.Integer(*v, version) && version != 1) {
      r_.Error(*v, "must be 1: this program reads scene format version 1 (got " +
                       r_.Describe(v->node) + ")");
    }
  }
  if (auto v = top.Get("name")) {
    // Used as the output folder out/NAME: an identifier, never a path.
    std::string name;
    if (r_.String(*v, name) && CheckName(*v, name, "a scene name")) m_.name = name;
  }
  if (auto v = top.Require("duration")) {
    m_.duration_loc = v->loc;
    duration_val_.emplace(*v);
    counts_ok_ = r_.Number(*v, m_.duration, Range::Positive()) && counts_ok_;
  } else {
    counts_ok_ = false;
  }
  if (auto v = top.Get("timestep")) {
    m_.timestep_loc = v->loc;
    timestep_val_.emplace(*v);
    counts_ok_ = r_.Number(*v, m_.timestep, Range::Positive()) && counts_ok_;
  }
  if (auto v = top.Get("substeps")) {
    substeps_val_.emplace(*v);
    int n = 0;
    bool ok = false;
    if (r_.Integer(*v, n)) {
      if (n >= 1 && n <= limits::kMaxSubsteps) {
        m_.substeps = n;
        ok = true;
      } else if (n > limits::kMaxSubsteps) {
        r_.Error(*v, "must be at most " + std::to_string(limits::kMaxSubsteps) +
                         " substeps per timestep (got " + r_.Describe(v->node) + ")");
      } else {
        r_.Error(*v, "must be an integer >= 1 (got " + r_.Describe(v->node) + ")");
      }
    }
    counts_ok_ = ok && counts_ok_;
  }
  if (auto v = top.Get("fps")) {
    fps_val_.emplace(*v);
    counts_ok_ = r_.Number(*v, m_.fps, Range::Positive()) && counts_ok_;
  }
  if (auto v = top.Get("gravity")) {
    Vec3 g;
    if (r_.Vector(*v, g) && MaxNorm(*v, g, limits::kMaxGravity, "m/s^2", "an acceleration")) {
      m_.gravity = g;
    }
  }
  CheckCounts();

  // Materials before bodies (bodies name them); bodies before camera and joints (they name
  // bodies). Errors are sorted into file order at the end, so the order here is free.
  if (auto v = top.Get("materials")) ReadMaterials(*v);
  if (auto v = top.Get("bodies")) ReadBodies(*v);
  if (auto v = top.Get("render")) ReadRender(*v);
  if (auto v = top.Get("camera")) ReadCamera(*v);
  if (auto v = top.Get("lights")) {
    ReadLights(*v);
  } else {
    Light ambient;
    ambient.type = LightType::kAmbient;
    ambient.intensity = 0.3;
    Light sun;
    sun.type = LightType::kDirectional;
    sun.direction = kDefaultLightDirection.normalized();
    sun.intensity = 1.0;
    sun.shadows = true;
    m_.lights = {ambient, sun};
  }
  if (auto v = top.Get("joints")) ReadJoints(*v);
  // After bodies and joints: groups and scripts name them.
  if (auto v = top.Get("sync_groups")) ReadSyncGroups(*v);
  const size_t errors_before_scripts = r_.ErrorCount();
  if (auto v = top.Get("scripts")) ReadScripts(*v);
  // A body that waits for a script that never comes (not said when the scripts had errors:
  // the spawn may be in an action that failed to read).
  if (r_.ErrorCount() == errors_before_scripts) {
    for (const ScriptSpawned& b : spawn_by_script_) {
      if (!spawned_.count(static_cast<int>(b.body))) {
        Warn(b.value, "is script, but the body never appears: no script spawns it");
      }
    }
  }
}

std::vector<Diagnostic> SceneReader::TakeWarnings() {
  std::stable_sort(warnings_.begin(), warnings_.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     if (a.loc.line != b.loc.line) return a.loc.line < b.loc.line;
                     return a.loc.col < b.loc.col;
                   });
  return std::move(warnings_);
}

// ---- limits and warnings ------------------------------------------------------------------

bool SceneReader::Length(const Val& v, double& out) {
  double x = 0;
  if (!r_.Number(v, x, Range::Positive())) return false;
  if (x < limits::kMinLength || x > limits::kMaxLength) {
    r_.Error(v, "must be between " + G(limits::kMinLength) + " and " + G(limits::kMaxLength) +
                    " m (got " + r_.Describe(v.node) +
                    "): lengths outside this range cannot be simulated in double precision");
    return false;
  }
  out = x;
  return true;
}

bool SceneReader::Point(const Val& v, Vec3& out) {
  Vec3 x;
  if (!r_.Vector(v, x)) return false;
  bool ok = true;
  for (size_t i = 0; i < 3; ++i) {
    if (std::abs(x[static_cast<Eigen::Index>(i)]) > limits::kMaxCoordinate) {
      const Val c = v.Item(i, v.node[i]);
      r_.Error(c, "must be within +-" + G(limits::kMaxCoordinate) + " m (got " +
                      r_.Describe(c.node) +
                      "): coordinates past this are too coarse to simulate in double precision");
      ok = false;
    }
  }
  if (ok) out = x;
  return ok;
}

bool SceneReader::MaxNorm(const Val& v, const Vec3& x, double max, const char* unit,
                          const char* what) {
  const double n = x.stableNorm();  // no overflow to inf for components near 1e300
  if (n <= max) return true;
  r_.Error(v, std::string("is ") + what + " of magnitude " + G(n) + " " + unit +
                  "; the limit is " + G(max) + " " + unit);
  return false;
}

bool SceneReader::PositiveUpTo(const Val& v, double& out, double max, const char* unit) {
  double x = 0;
  if (!r_.Number(v, x, Range::Positive())) return false;
  if (x > max) {
    r_.Error(v, "must be at most " + G(max) + " " + unit + " (got " + r_.Describe(v.node) + ")");
    return false;
  }
  out = x;
  return true;
}

bool SceneReader::CheckName(const Val& v, const std::string& name, const char* what) {
  if (!IsValidName(name)) {
    r_.Error(v, std::string("must be ") + what + " of only letters, digits, _ and - (got " +
                    r_.Describe(v.node) + ")");
    return false;
  }
  if (name.size() > static_cast<size_t>(limits::kMaxNameLength)) {
    r_.Error(v, "must be at most " + std::to_string(limits::kMaxNameLength) +
                    " characters long (got " + std::to_string(name.size()) + ")");
    return false;
  }
  return true;
}

void SceneReader::CheckMass(const MapView& map, const Body& b) {
  const double volume = ShapeVolume(b.shape);
  if (b.mass || !(volume > 0)) return;  // a given mass is range-checked where it is read
  const double mass = b.density * volume;
  if (mass >= limits::kMinMass && mass <= limits::kMaxMass) return;
  const MapView::Entry* density = map.Find("density");
  const MapView::Entry* shape = map.Find("shape");
  const std::string text =
      "the mass from density " + G(b.density) + " kg/m^3 and the shape's volume " + G(volume) +
      " m^3 is " + G(mass) + " kg, outside the limits " + G(limits::kMinMass) + " .. " +
      G(limits::kMaxMass) + " kg; give a density or a mass in range";
  r_.ErrorInItem(map.self(), density ? density->key_loc : shape->key_loc, text);
}

void SceneReader::CheckCounts() {
  if (!counts_ok_) return;
  const Val& at = *duration_val_;
  const double frames = FramesFor(m_.duration, m_.fps);
  if (frames > static_cast<double>(limits::kMaxFrames)) {
    r_.Error(at, "gives " + FormatCount(frames) + " frames (duration " + G(m_.duration) +
                     " s at " + G(m_.fps) + " fps); the limit is " +
                     FormatCount(limits::kMaxFrames) + " frames");
  }
  if (m_.timestep > m_.duration) {
    if (timestep_val_) {
      r_.Error(*timestep_val_, "must not be longer than duration (got timestep " +
                                   G(m_.timestep) + " s, duration " + G(m_.duration) + " s)");
    } else {
      r_.Error(at, "must not be shorter than the default timestep " + G(m_.timestep) +
                       " s (got " + G(m_.duration) + " s); set timestep");
    }
    return;
  }
  const double steps = StepsFor(m_.duration, m_.timestep);
  if (steps > static_cast<double>(limits::kMaxTimesteps)) {
    r_.Error(at, "gives " + FormatCount(steps) + " timesteps (duration " + G(m_.duration) +
                     " s / timestep " + G(m_.timestep) + " s); the limit is " +
                     FormatCount(limits::kMaxTimesteps) + " timesteps");
    return;
  }
  const double substeps = steps * m_.substeps;
  if (substeps > static_cast<double>(limits::kMaxSubstepsTotal)) {
    r_.Error(at, "gives " + FormatCount(substeps) + " physics substeps (" + FormatCount(steps) +
                     " timesteps x " + std::to_string(m_.substeps) + " substeps); the limit is " +
                     FormatCount(limits::kMaxSubstepsTotal) + " substeps");
  }
}

void SceneReader::Warn(const Val& v, const std::string& text) {
  const std::string label = v.Label();
  warnings_.push_back(Diagnostic{v.loc, label.empty() ? text : label + " " + text});
}

void SceneReader::WarnIfRadians(const Val& v, double deg) {
  const int k = RadianMultiple(deg);
  if (k == 0) return;
  Warn(v, "is " + r_.Describe(v.node) + " degrees, which looks like an angle in radians (" +
              r_.Describe(v.node) + " rad = " + std::string(deg < 0 ? "-" : "") +
              std::to_string(15 * k) + " degrees); angles in scene files are in degrees");
}

// ---- render, camera, lights --------------------------------------------------------------

void SceneReader::ReadRender(const Val& v) {
  MapView map(r_, v, {"width", "height", "samples", "background", "shadows", "overlay"});
  if (!map.ok()) return;
  RenderSettings& rs = m_.render;
  for (const char* key : {"width", "height"}) {
    if (auto x = map.Get(key)) {
      int n = 0;
      if (r_.Integer(*x, n)) {
        if (n >= 16 && n <= 8192) {
          (std::string_view(key) == "width" ? rs.width : rs.height) = n;
        } else {
          r_.Error(*x, "must be an integer in 16..8192 (got " + r_.Describe(x->node) + ")");
        }
      }
    }
  }
  if (auto x = map.Get("samples")) {
    int n = 0;
    if (r_.Integer(*x, n)) {
      if (n == 1 || n == 2 || n == 4) {
        rs.samples = n;
      } else {
        r_.Error(*x, "must be 1, 2 or 4 (got " + r_.Describe(x->node) + ")");
      }
    }
  }
  if (auto x = map.Get("background")) {
    if (x->node.IsMap()) {
      MapView grad(r_, *x, {"top", "bottom"});
      Color top = rs.background_top, bottom = rs.background_bottom;
      bool ok = true;
      if (auto t = grad.Require("top")) ok = r_.ColorValue(*t, top) && ok;
      if (auto b = grad.Require("bottom")) ok = r_.ColorValue(*b, bottom) && ok;
      if (ok) {
        rs.background_top = top;
        rs.background_bottom = bottom;
      }
    } else {
      Color c;
      if (r_.ColorValue(*x, c)) rs.background_top = rs.background_bottom = c;
    }
  }
  if (auto x = map.Get("shadows")) r_.Bool(*x, rs.shadows);
  if (auto x = map.Get("overlay")) {
    rs.overlay_loc = x->loc;
    if (auto items = r_.List(*x)) {
      static const std::vector<std::string> kNames = {"paths", "targets", "trails", "forces",
                                                      "contacts"};
      for (const Val& item : *items) {
        const int i = r_.Choice(item, kNames);
        if (i < 0) continue;
        const auto o = static_cast<Overlay>(i);
        if (std::find(rs.overlay.begin(), rs.overlay.end(), o) == rs.overlay.end()) {
          rs.overlay.push_back(o);
        }
      }
    }
  }
}

void SceneReader::ReadCamera(const Val& v) {
  MapView map(r_, v, {"position", "look_at", "follow", "up", "fov"});
  if (!map.ok()) return;
  Camera& cam = m_.camera;
  const MapView::Entry* position = map.Find("position");
  bool position_ok = true;
  if (position) position_ok = Point(position->value, cam.position);
  const MapView::Entry* look = map.Find("look_at");
  const MapView::Entry* follow = map.Find("follow");
  bool look_ok = true;
  if (look && follow) ErrorTogether(map, *look, *follow);
  if (look) look_ok = Point(look->value, cam.look_at);
  // A moving follow camera: where it starts, and the value that set it (for messages).
  std::optional<Val> offset_at;
  bool offset_ok = false;
  if (follow && follow->value.node.IsMap()) {
    // follow: {body, offset, smoothing}: the camera moves with the body.
    MapView fm(r_, follow->value, {"body", "offset", "smoothing"});
    if (fm.ok()) {
      cam.follow_moves = true;
      if (auto b = fm.Require("body"); b && r_.String(*b, cam.follow)) {
        cam.follow_index = ResolveBody(*b, cam.follow);
      }
      if (const MapView::Entry* o = fm.Find("offset")) {
        if (position) {
          r_.ErrorInItem(map.self(), o->key_loc,
                         "camera.follow.offset and camera.position are given together; give "
                         "only one (the camera starts at the body's position + offset)");
        } else if (Point(o->value, cam.follow_offset)) {
          offset_at.emplace(o->value);
          offset_ok = true;
        }
      } else if (cam.follow_index >= 0 && position_ok) {
        // Default: the file's camera position, kept relative to the body.
        cam.follow_offset =
            cam.position - m_.bodies[static_cast<size_t>(cam.follow_index)].position;
        offset_at.emplace(position ? position->value : follow->value);
        offset_ok = true;
      }
      if (auto s = fm.Get("smoothing")) {
        r_.Number(*s, cam.follow_smoothing, Range::NonNegative());
      }
      if (offset_ok && cam.follow_offset.norm() < 1e-9) {
        offset_ok = false;
        r_.Error(*offset_at, fm.Find("offset")
                                 ? "must not be zero: the camera would sit at the body's origin"
                                 : "is the followed body's initial position: the camera would "
                                   "sit at its origin; move it or give follow.offset");
      }
    }
  } else if (follow && r_.String(follow->value, cam.follow)) {
    cam.follow_index = ResolveBody(follow->value, cam.follow);
  }
  bool up_ok = true;
  std::optional<Val> up_val = map.Get("up");
  if (up_val) up_ok = r_.Direction(*up_val, cam.up);
  if (auto x = map.Get("fov")) {
    double deg = 0;
    if (r_.Number(*x, deg, Range::Interval(0, 180, true, true))) {
      cam.fov = DegToRad(deg);
      if (deg < 5) {
        Warn(*x, "is " + r_.Describe(x->node) +
                     " degrees, which looks like an angle in radians (" + r_.Describe(x->node) +
                     " rad = " + G(std::round(RadToDeg(deg) * 10) / 10) +
                     " degrees); fov is in degrees");
      }
    }
  }
  // A moving camera starts looking along -offset.
  if (offset_ok && up_ok &&
      cam.up.normalized().cross(cam.follow_offset.normalized()).norm() < 1e-6) {
    r_.Error(up_val ? *up_val : *offset_at,
             up_val ? "must not be parallel to the view direction (-camera.follow.offset)"
                    : "gives a view direction parallel to camera.up [0, 1, 0]; set camera.up");
  }
  // The view direction is known here only for look_at (a followed body moves).
  if (!follow && look_ok && up_ok && position_ok) {
    const Vec3 dir = cam.look_at - cam.position;
    if (dir.norm() < 1e-12) {
      const Val& at = look ? look->value : map.self();
      r_.Error(at, look ? "must differ from camera.position"
                        : "needs look_at or follow: the default look_at [0, 0, 0] is the position");
    } else if (cam.up.normalized().cross(dir.normalized()).norm() < 1e-6) {
      if (up_val) {
        r_.Error(*up_val, "must not be parallel to the view direction (look_at - position)");
      } else {
        r_.Error(look ? look->value : map.self(),
                 std::string(look ? "" : "(default [0, 0, 0]) ") +
                     "gives a view direction parallel to camera.up [0, 1, 0]; set camera.up");
      }
    }
  }
}

void SceneReader::ReadLights(const Val& v) {
  auto items = r_.List(v);
  if (!items) return;
  for (const Val& item : *items) ReadLight(item.AsItem(item.path));
}

void SceneReader::ReadLight(const Val& v) {
  static const std::vector<std::string> kAll = {"type",      "color",    "intensity",
                                                "direction", "position", "shadows"};
  MapView map(r_, v, kAll);
  if (!map.ok()) return;
  Light light;
  int type = -1;
  if (auto x = map.Require("type")) type = r_.Choice(*x, {"ambient", "directional", "point"});
  if (type >= 0) light.type = static_cast<LightType>(type);
  static const char* const kTypeNames[] = {"ambient", "directional", "point"};
  auto allowed = [&](std::string_view key) {
    if (type < 0) return true;
    if (key == "direction" || key == "shadows") return light.type == LightType::kDirectional;
    if (key == "position") return light.type == LightType::kPoint;
    return true;
  };
  for (const auto& e : map.entries()) {
    if (!allowed(e.key)) {
      r_.ErrorInItem(map.self(), e.key_loc,
                     "key '" + e.key + "' is not used by " + kTypeNames[type] + " lights");
    }
  }
  if (auto x = map.Get("color")) r_.ColorValue(*x, light.color);
  if (auto x = map.Get("intensity")) r_.Number(*x, light.intensity, Range::NonNegative());
  light.direction = kDefaultLightDirection.normalized();
  if (auto x = map.Get("direction"); x && allowed("direction")) r_.Direction(*x, light.direction);
  if (auto x = map.Get("position"); x && allowed("position")) Point(*x, light.position);
  if (auto x = map.Get("shadows"); x && allowed("shadows")) r_.Bool(*x, light.shadows);
  if (light.type != LightType::kDirectional) light.shadows = false;
  m_.lights.push_back(light);
}

// ---- materials ----------------------------------------------------------------------------

bool SceneReader::ReadMaterialFields(const Val& v, Material& mat) {
  MapView map(r_, v, {"color", "specular", "shininess", "checker"});
  if (!map.ok()) return false;
  if (auto x = map.Get("color")) r_.ColorValue(*x, mat.color);
  if (auto x = map.Get("specular")) r_.Number(*x, mat.specular, Range::Closed(0, 1));
  if (auto x = map.Get("shininess")) r_.Number(*x, mat.shininess, Range::Positive());
  if (auto x = map.Get("checker")) {
    MapView checker(r_, *x, {"color", "size"});
    if (checker.ok()) {
      mat.checker = true;
      if (auto c = checker.Get("color")) r_.ColorValue(*c, mat.checker_color);
      if (auto s = checker.Get("size")) Length(*s, mat.checker_size);
    }
  }
  return true;
}

void SceneReader::ReadMaterials(const Val& v) {
  MapView map(r_, v, {}, /*any_key=*/true);
  if (!map.ok()) return;
  for (const auto& e : map.entries()) {
    Material mat;
    mat.name = e.key;
    ReadMaterialFields(e.value.AsItem("material '" + e.key + "'"), mat);
    material_index_[e.key] = m_.materials.size();
    material_names_.push_back(e.key);
    m_.materials.push_back(mat);
  }
}

// ---- bodies -----------------------------------------------------------------------------

void SceneReader::ReadBodies(const Val& v) {
  auto items = r_.List(v);
  if (!items) return;
  if (items->size() > static_cast<size_t>(limits::kMaxBodies)) {
    r_.Error(v, "has " + std::to_string(items->size()) + " bodies; the limit is " +
                    std::to_string(limits::kMaxBodies) + " bodies");
    return;
  }
  // Names first, so that messages can say `body 'ball'` and references may point forward.
  std::vector<std::string> prefixes(items->size());
  for (size_t i = 0; i < items->size(); ++i) {
    const YAML::Node& n = (*items)[i].node;
    prefixes[i] = (*items)[i].path;  // "bodies[i]"
    if (!n.IsMap()) continue;
    for (const auto& kv : n) {
      if (kv.first.IsScalar() && kv.first.Scalar() == "name") {
        if (kv.second.IsScalar() && IsValidName(kv.second.Scalar()) &&
            kv.second.Scalar().size() <= static_cast<size_t>(limits::kMaxNameLength) &&
            !body_index_.count(kv.second.Scalar())) {
          body_index_[kv.second.Scalar()] = i;
          body_names_.push_back(kv.second.Scalar());
          prefixes[i] = "body '" + kv.second.Scalar() + "'";
        }
        break;  // a duplicate `name` key is reported by MapView
      }
    }
  }
  bool needs_default_material = false;
  for (size_t i = 0; i < items->size(); ++i) {
    ReadBody((*items)[i].AsItem(prefixes[i]), i);
    if (m_.bodies.back().material < 0) needs_default_material = true;
  }
  if (needs_default_material) {
    const int index = static_cast<int>(m_.materials.size());
    m_.materials.push_back(Material{});  // the default: #cccccc, specular 0.2, shininess 32
    for (Body& b : m_.bodies) {
      if (b.material < 0) b.material = index;
    }
  }
  for (const PendingRelative& p : pending_relative_) {
    Body& b = m_.bodies[p.body];
    const int target = ResolveBody(p.value, p.name);
    if (target < 0) continue;
    if (static_cast<size_t>(target) == p.body) {
      r_.Error(p.value, "must name another body, not the body itself (got " + p.name + ")");
      continue;
    }
    if (b.rotation_actuator) b.rotation_actuator->relative_to_index = target;
  }
}

int SceneReader::ResolveBody(const Val& v, const std::string& name) {
  auto it = body_index_.find(name);
  if (it != body_index_.end()) return static_cast<int>(it->second);
  r_.Error(v, "names an unknown body '" + name + "'" + r_.DidYouMean(name, body_names_));
  return -1;
}

void SceneReader::ReadBody(const Val& v, size_t index) {
  m_.bodies.emplace_back();
  Body& b = m_.bodies.back();
  b.loc = v.loc;
  MapView map(r_, v,
              {"name", "type", "shape", "density", "mass", "position", "rotation", "velocity",
               "angular_velocity", "friction", "restitution", "damping", "material", "spawn_time",
               "visual", "actuators", "deformable"});
  if (!map.ok()) return;

  if (auto x = map.Require("name")) {
    if (r_.String(*x, b.name)) {
      if (!IsValidName(b.name)) {
        r_.Error(*x, "must use only letters, digits, _ and - (got " + r_.Describe(x->node) + ")");
      } else if (b.name.size() > static_cast<size_t>(limits::kMaxNameLength)) {
        CheckName(*x, b.name, "a body name");
      } else if (auto it = body_index_.find(b.name); it != body_index_.end() && it->second != index) {
        r_.Error(*x, "'" + b.name + "' is already used by another body (first at line " +
                         std::to_string(m_.bodies[it->second].loc.line) + ")");
      }
    }
  }
  ShapeContext ctx;
  if (auto x = map.Get("type")) {
    const int t = r_.Choice(*x, {"dynamic", "static"});
    if (t < 0) ctx.type_known = false;
    b.is_static = t == 1;
  }
  ctx.is_static = b.is_static;

  auto refuse_on_static = [&](const char* key) {
    const MapView::Entry* e = map.Find(key);
    if (e && ctx.type_known && b.is_static) {
      r_.ErrorInItem(map.self(), e->key_loc,
                     std::string(key) + " is not allowed on a static body (static bodies never move)");
      return true;
    }
    return false;
  };

  bool shape_ok = false;
  if (auto x = map.Require("shape")) shape_ok = ReadShape(*x, ctx, b.shape);
  const bool is_plane = b.shape.kind == ShapeKind::kPlane;

  // Mass properties: density or mass, dynamic bodies only.
  const MapView::Entry* density = map.Find("density");
  const MapView::Entry* mass = map.Find("mass");
  const bool density_refused = refuse_on_static("density");
  const bool mass_refused = refuse_on_static("mass");
  if (density && mass && !density_refused && !mass_refused) ErrorTogether(map, *density, *mass);
  bool mass_ok = !(density && mass);
  if (density && !density_refused) {
    mass_ok = r_.Number(density->value, b.density, Range::Positive()) && mass_ok;
  }
  if (mass && !mass_refused) {
    double kg = 0;
    mass_ok = r_.Number(mass->value, kg, Range::Positive()) && mass_ok;
    if (mass_ok && (kg < limits::kMinMass || kg > limits::kMaxMass)) {
      r_.Error(mass->value, "must be between " + G(limits::kMinMass) + " and " +
                                G(limits::kMaxMass) + " kg (got " +
                                r_.Describe(mass->value.node) +
                                "): masses outside this range cannot be simulated");
      mass_ok = false;
    }
    if (mass_ok) b.mass = kg;
  }
  if (shape_ok && mass_ok && ctx.type_known && !b.is_static && !density_refused &&
      !mass_refused) {
    CheckMass(map, b);
  }

  for (const char* key : {"position", "rotation"}) {
    const MapView::Entry* e = map.Find(key);
    if (e && is_plane) {
      r_.ErrorInItem(map.self(), e->key_loc,
                     std::string(key) +
                         " is not allowed on a body with a plane shape (the plane is given in "
                         "world coordinates by its normal and offset)");
    }
  }
  if (auto x = map.Get("position"); x && !is_plane) Point(*x, b.position);
  if (auto x = map.Get("rotation"); x && !is_plane) ReadRotation(*x, b.rotation);

  if (auto x = map.Get("velocity"); x && !refuse_on_static("velocity")) {
    Vec3 vel;
    if (r_.Vector(*x, vel) && MaxNorm(*x, vel, limits::kMaxSpeed, "m/s", "a speed")) {
      b.velocity = vel;
    }
  }
  if (auto x = map.Get("angular_velocity"); x && !refuse_on_static("angular_velocity")) {
    Vec3 deg_per_s;
    if (r_.Vector(*x, deg_per_s) &&
        MaxNorm(*x, deg_per_s, limits::kMaxAngularSpeed, "degrees/s", "an angular speed")) {
      b.angular_velocity = deg_per_s * (kPi / 180.0);
    }
  }
  if (auto x = map.Get("friction")) r_.Number(*x, b.friction, Range::NonNegative());
  if (auto x = map.Get("restitution")) r_.Number(*x, b.restitution, Range::Closed(0, 1));
  if (auto x = map.Get("damping"); x && !refuse_on_static("damping")) {
    r_.Number(*x, b.damping, Range::NonNegative());
  }

  if (auto x = map.Get("material")) {
    if (x->node.IsMap()) {
      Material mat;  // inline: no name
      if (ReadMaterialFields(*x, mat)) {
        b.material = static_cast<int>(m_.materials.size());
        m_.materials.push_back(mat);
      }
    } else if (!x->node.IsScalar()) {
      r_.Error(*x, "must be a name from materials or a map {color, specular, shininess, checker} "
                   "(got " + r_.Describe(x->node) + ")");
    } else {
      std::string name;
      if (r_.String(*x, name)) {
        auto it = material_index_.find(name);
        if (it != material_index_.end()) {
          b.material = static_cast<int>(it->second);
        } else {
          r_.Error(*x, "names an unknown material '" + name + "'" +
                           r_.DidYouMean(name, material_names_) +
                           (material_names_.empty() ? "; define it under materials" : ""));
        }
      }
    }
  }
  if (const MapView::Entry* e = map.Find("spawn_time")) {
    b.spawn_time_loc = e->key_loc;
    if (e->value.node.IsScalar() && e->value.node.Scalar() == "script") {
      // The body appears when a script's `spawn` action names it.
      b.spawn_by_script = true;
      spawn_by_script_.push_back(ScriptSpawned{index, e->value});
    } else {
      r_.Number(e->value, b.spawn_time, Range::NonNegative());
    }
  }
  if (const MapView::Entry* e = map.Find("visual")) ReadVisual(e->value, e->key_loc, b);
  if (const MapView::Entry* e = map.Find("actuators")) {
    b.actuators_loc = e->key_loc;
    if (ctx.type_known && b.is_static) {
      r_.ErrorInItem(map.self(), e->key_loc,
                     "actuators are only allowed on dynamic bodies (this body is static)");
    } else {
      ReadActuators(e->value, b, index);
    }
  }
  if (const MapView::Entry* e = map.Find("deformable")) ReadDeformable(map, *e, shape_ok, b);
}

void SceneReader::ReadDeformable(const MapView& body_map, const MapView::Entry& e, bool shape_ok,
                                 Body& body) {
  // Only shapes with a core (the shape shrunk by the thickness): sphere, capsule, box, cylinder.
  const std::string form = ShapeFormOf(body_map.Find("shape"));
  const bool has_core = form != "plane" && form != "mesh" && form != "compound";
  if (!has_core) {
    r_.ErrorInItem(body_map.self(), e.key_loc,
                   "deformable is not allowed on a body with a " + form +
                       " shape: a deformable body's shape must be a sphere, capsule, box or "
                       "cylinder (its core is the shape shrunk by the thickness)");
  }
  if (body_map.Find("visual")) {
    r_.ErrorInItem(body_map.self(), e.key_loc,
                   "deformable cannot go with visual: a deformable body is drawn from its own "
                   "surface, the shape's, deformed every frame (remove visual or deformable)");
  }
  MapView map(r_, e.value, {"thickness", "stiffness", "damping", "bulge", "bulge_width"});
  if (!map.ok()) return;
  Deformable d;
  d.loc = e.key_loc;
  if (auto x = map.Require("thickness")) {
    double t = 0;
    if (Length(*x, t)) {
      d.thickness = t;
      // The core exists only under the smallest half-size (unknown when the shape had errors).
      if (has_core && shape_ok) {
        const HalfSize h = SmallestHalfSize(body.shape);
        if (!(t < h.value)) {
          r_.Error(*x, "must be less than the shape's smallest half-size, here " + h.what + " " +
                           G(h.value) + " m (got " + r_.Describe(x->node) +
                           "): the core is the shape shrunk by the thickness");
        }
      }
    }
  }
  if (auto x = map.Require("stiffness")) PositiveUpTo(*x, d.stiffness, kMaxStiffness, "N/m^3");
  if (auto x = map.Get("damping")) {
    double beta = 0;
    if (r_.Number(*x, beta, Range::NonNegative())) {
      if (beta > kMaxFleshDamping) {
        r_.Error(*x, "must be at most " + G(kMaxFleshDamping) + " s/m (got " +
                         r_.Describe(x->node) + ")");
      } else {
        d.damping = beta;
      }
    }
  }
  if (auto x = map.Get("bulge")) {
    double ratio = 0;
    if (r_.Number(*x, ratio, Range::NonNegative())) {
      if (ratio > kMaxBulge) {
        r_.Error(*x, "must be at most " + G(kMaxBulge) + " (got " + r_.Describe(x->node) +
                         "): the bulge's height over the indentation");
      } else if (!map.Find("bulge_width") && ratio != 0 &&
                 !(3 * ratio >= 1 && 3 * ratio < 2)) {
        // With the default width w = 2 d and M = ratio d: no fold needs M < w/3 (ratio < 2/3),
        // one hump M >= w/6 (ratio >= 1/3).
        r_.Error(*x, "must be 0 or at least 1/3 and less than 2/3 when bulge_width is not given "
                     "(got " + r_.Describe(x->node) +
                     "): with the default width, twice the indentation, the bulge folds over "
                     "from 2/3 and has more than one hump below 1/3");
      } else {
        d.bulge = ratio;
      }
    }
  }
  if (auto x = map.Get("bulge_width")) {
    double w = 0;
    if (Length(*x, w)) d.bulge_width = w;
  }
  body.deformable = d;
}

bool SceneReader::ReadShape(const Val& v, const ShapeContext& ctx, Shape& out) {
  static const std::vector<std::string> kForms = {"sphere", "box",  "capsule", "cylinder",
                                                  "plane",  "mesh", "compound"};
  MapView map(r_, v, kForms);
  if (!map.ok()) return false;
  if (map.entries().empty()) {
    if (!map.had_unknown_key()) {
      r_.Error(v, "must have one form: sphere, box, capsule, cylinder, plane, mesh or compound");
    }
    return false;
  }
  const MapView::Entry& form = map.entries().front();
  for (size_t i = 1; i < map.entries().size(); ++i) {
    const MapView::Entry& extra = map.entries()[i];
    r_.ErrorInItem(map.self(), extra.key_loc,
                   map.self().path + " has more than one form ('" + form.key + "' and '" +
                       extra.key + "'); give exactly one");
  }
  Shape s;
  s.loc = form.key_loc;
  const Val& fv = form.value;
  bool ok = true;
  auto dimension = [&](MapView& dims, const char* key, double& out_value) {
    if (auto x = dims.Require(key)) {
      ok = Length(*x, out_value) && ok;
    } else {
      ok = false;
    }
  };
  if (form.key == "sphere") {
    s.kind = ShapeKind::kSphere;
    MapView dims(r_, fv, {"radius"});
    if (!dims.ok()) return false;
    dimension(dims, "radius", s.radius);
  } else if (form.key == "box") {
    s.kind = ShapeKind::kBox;
    MapView dims(r_, fv, {"size"});
    if (!dims.ok()) return false;
    const Range positive = Range::Positive();
    if (auto x = dims.Require("size")) {
      Vec3 size;
      bool size_ok = r_.Vector(*x, size, &positive);
      if (size_ok) {
        for (size_t i = 0; i < 3; ++i) {
          double edge = 0;
          size_ok = Length(x->Item(i, x->node[i]), edge) && size_ok;
        }
      }
      if (size_ok) s.size = size;
      ok = size_ok && ok;
    } else {
      ok = false;
    }
  } else if (form.key == "capsule" || form.key == "cylinder") {
    s.kind = form.key == "capsule" ? ShapeKind::kCapsule : ShapeKind::kCylinder;
    MapView dims(r_, fv, {"radius", "length"});
    if (!dims.ok()) return false;
    dimension(dims, "radius", s.radius);
    dimension(dims, "length", s.length);
  } else if (form.key == "plane") {
    s.kind = ShapeKind::kPlane;
    if (ctx.in_compound) {
      r_.ErrorInItem(map.self(), form.key_loc,
                     map.KeyPath("plane") + " is not allowed inside a compound");
      return false;
    }
    if (ctx.type_known && !ctx.is_static) {
      r_.ErrorInItem(map.self(), form.key_loc,
                     map.KeyPath("plane") + " is only allowed on static bodies (add type: static)");
      ok = false;
    }
    MapView dims(r_, fv, {"normal", "offset"});
    if (!dims.ok()) return false;
    if (auto x = dims.Get("normal")) ok = r_.Direction(*x, s.normal) && ok;
    if (auto x = dims.Get("offset")) {
      double d = 0;
      bool offset_ok = r_.Number(*x, d);
      if (offset_ok && std::abs(d) > limits::kMaxCoordinate) {
        r_.Error(*x, "must be within +-" + G(limits::kMaxCoordinate) + " m (got " +
                         r_.Describe(x->node) +
                         "): coordinates past this are too coarse to simulate in double precision");
        offset_ok = false;
      }
      if (offset_ok) s.offset = d;
      ok = offset_ok && ok;
    }
  } else if (form.key == "mesh") {
    s.kind = ShapeKind::kMesh;
    ok = ReadMesh(fv, form.key_loc, /*allow_collision=*/true, ctx, s.mesh) && ok;
  } else {  // compound
    s.kind = ShapeKind::kCompound;
    if (ctx.in_compound) {
      r_.ErrorInItem(map.self(), form.key_loc,
                     map.KeyPath("compound") + " is not allowed inside a compound");
      return false;
    }
    auto children = r_.List(fv);
    if (!children) return false;
    if (children->empty()) {
      r_.Error(fv, "must have at least one child {shape, position, rotation}");
      return false;
    }
    ShapeContext child_ctx = ctx;
    child_ctx.in_compound = true;
    for (const Val& c : *children) {
      MapView child(r_, c, {"shape", "position", "rotation"});
      if (!child.ok()) {
        ok = false;
        continue;
      }
      ShapeChild sc;
      if (auto x = child.Require("shape")) {
        ok = ReadShape(*x, child_ctx, sc.shape) && ok;
      } else {
        ok = false;
      }
      if (auto x = child.Get("position")) ok = Point(*x, sc.position) && ok;
      if (auto x = child.Get("rotation")) ok = ReadRotation(*x, sc.rotation) && ok;
      s.children.push_back(std::move(sc));
    }
  }
  out = std::move(s);
  return ok;
}

bool SceneReader::ReadMesh(const Val& v, const FileLoc& mesh_loc, bool allow_collision,
                           const ShapeContext& ctx, MeshRef& out) {
  std::vector<std::string> keys = {"file", "scale"};
  if (allow_collision) keys.push_back("collision");
  MapView map(r_, v, keys);
  if (!map.ok()) return false;
  bool ok = true;
  bool file_ok = false;
  std::string file;
  if (auto x = map.Require("file")) {
    if (r_.String(*x, file, "a file path")) {
      // An absolute path as it is; a relative one in the scene's folder, then in each asset
      // folder in order. The first that exists is taken (if it is a directory or a FIFO,
      // ReadMeshFile says so); none: the error lists every place looked in, in order.
      std::vector<fs::path> candidates;
      const fs::path given(file);
      if (given.is_absolute()) {
        candidates.push_back(given.lexically_normal());
      } else {
        candidates.push_back((base_dir_.empty() ? given : fs::path(base_dir_) / given)
                                 .lexically_normal());
        for (const std::string& dir : asset_dirs_) {
          candidates.push_back((fs::path(dir) / given).lexically_normal());
        }
      }
      std::error_code ec;
      for (const fs::path& c : candidates) {
        if (!file.empty() && fs::exists(c, ec)) {
          out.file = c.string();
          file_ok = true;
          break;
        }
      }
      if (!file_ok) {
        std::string looked;
        for (const fs::path& c : candidates) {
          looked += (looked.empty() ? "" : ", ") + fs::absolute(c, ec).lexically_normal().string();
        }
        r_.Error(*x, "names a file that does not exist: '" + file + "' (looked for " + looked +
                         ")");
        ok = false;
      }
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (auto x = map.Get("scale")) {
    if (x->node.IsSequence()) {
      const Range positive = Range::Positive();
      ok = r_.Vector(*x, out.scale, &positive) && ok;
    } else {
      double k = 1;
      if (r_.Number(*x, k, Range::Positive())) {
        out.scale = Vec3::Constant(k);
      } else {
        ok = false;
      }
    }
  }
  if (auto x = map.Get("collision")) {
    const int c = r_.Choice(*x, {"hull", "mesh"});
    if (c == 1) {
      out.collision = MeshRef::Collision::kMesh;
      if (ctx.type_known && !ctx.is_static) {
        r_.Error(*x, "mesh is only allowed on static bodies (dynamic bodies use collision: hull)");
        ok = false;
      }
    } else if (c < 0) {
      ok = false;
    }
  }
  if (ok && file_ok) {
    ok = LoadMeshGeometry(v, mesh_loc, file, /*is_visual=*/!allow_collision, ctx, out);
  }
  return ok;
}

bool SceneReader::LoadMeshGeometry(const Val& v, const FileLoc& mesh_loc,
                                   const std::string& file, bool is_visual,
                                   const ShapeContext& ctx, MeshRef& out) {
  const std::string what = std::string(is_visual ? "visual mesh '" : "mesh '") + file + "' ";
  const auto key = std::make_pair(out.file, std::array<double, 3>{out.scale.x(), out.scale.y(),
                                                                  out.scale.z()});
  auto [it, is_new] = mesh_cache_.try_emplace(key);
  CachedMesh& cached = it->second;
  if (is_new) {
    auto mesh = std::make_shared<TriMesh>();
    // In a child process: what assimp does on a damaged file (abort, loop, allocate
    // gigabytes) becomes an error about the file (io/mesh_isolation.h).
    cached.read = ReadMeshFileIsolated(out.file, out.scale, mesh.get());
    if (cached.read.ok()) {
      cached.topology = CheckTopology(*mesh);
      if (cached.topology.closed() && SignedVolume(*mesh) < 0) FlipTriangles(mesh.get());
      cached.triangles = std::move(mesh);
    }
  }
  if (!cached.read.ok()) {
    r_.ErrorInItem(v, mesh_loc, what + cached.read.message());
    return false;
  }
  const MeshTopology& topology = cached.topology;
  const bool dynamic = ctx.type_known && !ctx.is_static;
  if (!is_visual && dynamic && !topology.closed()) {
    std::string why;
    if (topology.open_edges > 0) {
      why = std::to_string(topology.open_edges) + " open edge" +
            (topology.open_edges == 1 ? "" : "s");
    }
    if (topology.non_manifold_edges > 0) {
      why += std::string(why.empty() ? "" : ", ") + std::to_string(topology.non_manifold_edges) +
             " edge" + (topology.non_manifold_edges == 1 ? "" : "s") +
             " shared by more than two triangles";
    }
    if (topology.flipped_edges > 0) {
      why += std::string(why.empty() ? "" : ", ") + std::to_string(topology.flipped_edges) +
             " edge" + (topology.flipped_edges == 1 ? "" : "s") +
             " between triangles facing opposite ways";
    }
    r_.ErrorInItem(v, mesh_loc,
                   what + "is not closed (" + why + "); a dynamic body needs a closed mesh");
    return false;
  }
  if (!is_visual && out.collision == MeshRef::Collision::kHull) {
    if (!cached.hull_done) {
      cached.hull_done = true;
      auto hull = std::make_shared<TriMesh>();
      cached.hull = ConvexHull(cached.triangles->vertices, hull.get());
      if (cached.hull.ok()) cached.hull_mesh = std::move(hull);
    }
    if (!cached.hull.ok()) {
      r_.ErrorInItem(v, mesh_loc,
                     what + "cannot be used with collision: hull: " + cached.hull.message() +
                         (dynamic ? "" : "; a static body can use collision: mesh"));
      return false;
    }
    out.hull = cached.hull_mesh;
  }
  out.triangles = cached.triangles;
  return true;
}

bool SceneReader::ReadRotation(const Val& v, Quat& out, std::optional<WrittenRotation>* written) {
  if (written) written->reset();
  MapView map(r_, v, {"axis", "angle", "quaternion"});
  if (!map.ok()) return false;
  const MapView::Entry* axis = map.Find("axis");
  const MapView::Entry* angle = map.Find("angle");
  const MapView::Entry* quat = map.Find("quaternion");
  if (quat && (axis || angle)) {
    ErrorTogether(map, *(axis ? axis : angle), *quat);
    return false;
  }
  if (quat) {
    const YAML::Node& n = quat->value.node;
    if (!n.IsSequence() || n.size() != 4) {
      std::string got = r_.Describe(n);
      if (n.IsSequence()) got = "a list of " + std::to_string(n.size());
      r_.Error(quat->value, "must be a list of 4 numbers [w, x, y, z] (got " + got + ")");
      return false;
    }
    double c[4] = {0, 0, 0, 0};
    bool ok = true;
    size_t i = 0;
    for (const auto& item : n) {
      if (!r_.Number(quat->value.Item(i, item), c[i])) ok = false;
      ++i;
    }
    if (!ok) return false;
    Quat q(c[0], c[1], c[2], c[3]);
    const double len = q.norm();
    if (!(len > 1e-12) || !std::isfinite(len)) {
      r_.Error(quat->value, "must not be zero (got [0, 0, 0, 0])");
      return false;
    }
    q.coeffs() /= len;
    out = q;
    return true;
  }
  if (!axis && !angle) {
    if (!map.had_unknown_key()) {
      r_.Error(v, "must be {axis: [x, y, z], angle: degrees} or {quaternion: [w, x, y, z]}");
    }
    return false;
  }
  std::optional<Val> axis_val = map.Require("axis");
  std::optional<Val> angle_val = map.Require("angle");
  if (!axis_val || !angle_val) return false;
  Vec3 a;
  double deg = 0;
  const bool axis_ok = r_.Direction(*axis_val, a);
  const bool angle_ok = r_.Number(*angle_val, deg);
  if (!axis_ok || !angle_ok) return false;
  WarnIfRadians(*angle_val, deg);
  out = Quat(Eigen::AngleAxisd(DegToRad(deg), a));
  if (written) *written = WrittenRotation{a.normalized(), DegToRad(deg)};
  return true;
}

void SceneReader::ReadVisual(const Val& v, const FileLoc& key_loc, Body& body) {
  MapView map(r_, v, {"mesh", "position", "rotation"});
  if (!map.ok()) return;
  Visual vis;
  vis.loc = key_loc;
  ShapeContext ctx;
  if (auto x = map.Require("mesh")) {
    ReadMesh(*x, map.Find("mesh")->key_loc, /*allow_collision=*/false, ctx, vis.mesh);
  }
  if (auto x = map.Get("position")) r_.Vector(*x, vis.position);
  if (auto x = map.Get("rotation")) ReadRotation(*x, vis.rotation);
  body.visual = vis;
}

void SceneReader::ReadActuators(const Val& v, Body& body, size_t body_index) {
  MapView map(r_, v, {"translation", "rotation"});
  if (!map.ok()) return;
  if (map.entries().empty() && !map.had_unknown_key()) {
    r_.Error(v, "must have translation, rotation or both");
    return;
  }
  const Range alpha_range = Range::Interval(0, 1, true, false);
  if (map.Find("translation")) {
    actuator_given_.emplace(body_index, static_cast<int>(ActuatorKind::kTranslation));
  }
  if (map.Find("rotation")) {
    actuator_given_.emplace(body_index, static_cast<int>(ActuatorKind::kRotation));
  }
  if (const MapView::Entry* e = map.Find("translation")) {
    MapView t(r_, e->value,
              {"max_force", "alpha", "basic_distance", "compensate", "tension", "loop", "keys",
               "enabled"});
    if (t.ok()) {
      TranslationActuator a;
      a.loc = e->key_loc;
      if (auto x = t.Require("max_force")) PositiveUpTo(*x, a.max_force, limits::kMaxForce, "N");
      if (auto x = t.Get("alpha")) r_.Number(*x, a.alpha, alpha_range);
      if (auto x = t.Require("basic_distance")) Length(*x, a.basic_distance);
      if (auto x = t.Get("compensate")) r_.Bool(*x, a.compensate);
      if (auto x = t.Get("tension")) r_.Number(*x, a.tension, Range::Interval(0, 1, false, true));
      if (auto x = t.Get("loop")) r_.Bool(*x, a.loop);
      if (auto x = t.Get("enabled")) r_.Bool(*x, a.enabled);
      if (auto x = t.Require("keys")) {
        if (auto items = r_.List(*x)) {
          if (items->size() < 2) {
            r_.Error(*x, "must have at least 2 points (got " + std::to_string(items->size()) + ")");
          }
          for (const Val& item : *items) {
            Vec3 p;
            if (Point(item, p)) a.keys.push_back(p);
          }
        }
      }
      body.translation = a;
    }
  }
  if (const MapView::Entry* e = map.Find("rotation")) {
    MapView t(r_, e->value,
              {"max_torque", "alpha", "basic_angle", "compensate", "loop", "relative_to", "keys",
               "sync", "face_path", "enabled"});
    if (t.ok()) {
      RotationActuator a;
      a.loc = e->key_loc;
      if (auto x = t.Require("max_torque")) {
        PositiveUpTo(*x, a.max_torque, limits::kMaxTorque, "N m");
      }
      if (auto x = t.Get("alpha")) r_.Number(*x, a.alpha, alpha_range);
      if (auto x = t.Require("basic_angle")) {
        double deg = 0;
        if (r_.Number(*x, deg, Range::Positive())) {
          a.basic_angle = DegToRad(deg);
          WarnIfRadians(*x, deg);
        }
      }
      if (auto x = t.Get("compensate")) r_.Bool(*x, a.compensate);
      if (auto x = t.Get("loop")) r_.Bool(*x, a.loop);
      if (auto x = t.Get("enabled")) r_.Bool(*x, a.enabled);
      if (auto x = t.Get("relative_to"); x && t.Find("face_path")) {
        r_.Error(*x, "cannot go with face_path (its orientations are the path's, in the world)");
      } else if (x) {
        if (r_.String(*x, a.relative_to)) {
          pending_relative_.push_back(PendingRelative{body_index, *x, a.relative_to});
        }
      }
      const MapView::Entry* face_entry = t.Find("face_path");
      if (face_entry && t.Find("keys")) {
        r_.Error(t.Find("keys")->value, "cannot go with face_path, which derives the orientations "
                                        "from the translation path: give one or the other");
      } else if (face_entry) {
        ReadFacePath(face_entry->value, face_entry->key_loc, body, t.Get("loop"), a);
      } else if (auto x = t.Require("keys")) {
        if (auto items = r_.List(*x)) {
          if (items->size() < 2) {
            r_.Error(*x, "must have at least 2 orientations (got " +
                             std::to_string(items->size()) + ")");
          }
          std::vector<std::optional<WrittenRotation>> written;
          for (const Val& item : *items) {
            Quat q = Quat::Identity();
            std::optional<WrittenRotation> w;
            if (ReadRotation(item, q, &w)) {
              a.keys.push_back(q);
              a.key_locs.push_back(item.loc);
              written.push_back(w);
            }
          }
          // Keys about one axis turn as written (docs/scene-format.md, "Rotation keys").
          a.turns = WrittenTurns(written);
        }
      }
      if (auto x = t.Get("sync"); x && a.face_path) {
        if (r_.Choice(*x, {"none", "translation"}) == 0) {
          r_.Error(*x, "is 'none', but face_path takes its progress from the translation target");
        }
      } else if (x) {
        if (r_.Choice(*x, {"none", "translation"}) == 1) {
          a.sync = RotationSync::kTranslation;
          // Rotation key i belongs to translation key i: the same keys' count, the same loop.
          if (!body.translation) {
            r_.Error(*x, "is 'translation', which needs a translation actuator on the same body");
          } else if (const auto keys = t.Find("keys"); keys && a.keys.size() != body.translation->keys.size() &&
                                                     a.keys.size() >= 2) {
            r_.Error(keys->value, "must have as many orientations as the translation has keys "
                                  "with sync: translation (rotation key i belongs to translation "
                                  "key i): got " +
                                      std::to_string(a.keys.size()) + " for " +
                                      std::to_string(body.translation->keys.size()));
          } else if (a.loop != body.translation->loop) {
            r_.Error(*x, std::string("is 'translation', which needs the rotation to loop as the "
                                     "translation does (translation loop: ") +
                             (body.translation->loop ? "true" : "false") + ", rotation loop: " +
                             (a.loop ? "true" : "false") + ")");
          }
        }
      }
      body.rotation_actuator = a;
    }
  }
}

// face_path: {forward, up, bank} instead of rotation keys (docs/guidance.md,
// "Synchronisation"). The orientations at the translation keys become the actuator's keys
// (the orientation path's length, the report); the target itself is derived at every step.
void SceneReader::ReadFacePath(const Val& v, const FileLoc& key_loc, const Body& body,
                               const std::optional<Val>& loop, RotationActuator& a) {
  MapView map(r_, v, {"forward", "up", "bank"});
  if (!map.ok()) return;
  FacePath face;
  face.loc = key_loc;
  bool ok = true;
  if (auto x = map.Get("forward")) ok = r_.Direction(*x, face.forward) && ok;
  if (auto x = map.Get("up")) ok = r_.Direction(*x, face.up) && ok;
  if (auto x = map.Get("bank")) ok = r_.Number(*x, face.bank, Range::Interval(0, 1, false, false)) && ok;
  if (!ok) return;
  if (face.forward.cross(face.up).norm() < 1e-6) {
    r_.Error(map.Get("up") ? *map.Get("up") : v,
             "must not be parallel to face_path.forward (the body's up and forward directions)");
    return;
  }
  if (!body.translation) {
    r_.Error(v, "needs a translation actuator on the same body (the path it faces along)");
    return;
  }
  const TranslationActuator& ta = *body.translation;
  if (ta.keys.size() < 2) return;  // reported with the translation
  if (loop && a.loop != ta.loop) {
    r_.Error(*loop, std::string("must be the translation's with face_path (it follows that "
                                "path): the translation's loop is ") +
                        (ta.loop ? "true" : "false") + "; leave it out");
    return;
  }
  a.face_path = face;
  a.sync = RotationSync::kTranslation;
  a.loop = ta.loop;
  const CardinalSpline path(ta.keys, ta.tension, ta.loop);
  const double g = m_.gravity.norm();
  const Vec3 world_up = g > 0 ? Vec3(-m_.gravity / g) : Vec3::UnitY();
  const double speed = m_.timestep > 0 ? ta.alpha * ta.basic_distance / m_.timestep : 0;
  Quat q = Quat::Identity();
  a.keys.clear();
  for (size_t i = 0; i < ta.keys.size(); ++i) {
    q = PathFrameOrientation(path, static_cast<double>(i), face.forward, face.up, world_up,
                             face.bank, speed, g > 0 ? g : kStandardGravity, q);
    a.keys.push_back(q);
  }
}

// ---- joints -----------------------------------------------------------------------------

void SceneReader::ReadJoints(const Val& v) {
  auto items = r_.List(v);
  if (!items) return;
  // Names first, so that messages can say `joint 'left_root'`.
  std::vector<std::string> prefixes(items->size());
  for (size_t i = 0; i < items->size(); ++i) {
    prefixes[i] = (*items)[i].path;  // "joints[i]"
    const std::string name = ValidNameIn((*items)[i].node);
    if (!name.empty() &&
        joint_first_.emplace(name, std::make_pair(i, (*items)[i].loc.line)).second) {
      joint_names_.push_back(name);
      prefixes[i] = "joint '" + name + "'";
    }
  }
  for (size_t i = 0; i < items->size(); ++i) ReadJoint((*items)[i].AsItem(prefixes[i]), i);
}

void SceneReader::ReadJoint(const Val& v, size_t index) {
  MapView map(r_, v, {"name", "type", "bodies", "anchor", "axis", "limits", "cone"});
  if (!map.ok()) return;
  Joint j;
  j.loc = v.loc;
  bool first_of_name = false;  // the joint that `break_joint: NAME` names
  if (auto x = map.Get("name")) {
    if (r_.String(*x, j.name) && CheckName(*x, j.name, "a joint name")) {
      const auto it = joint_first_.find(j.name);
      if (it != joint_first_.end() && it->second.first != index) {
        r_.Error(*x, "'" + j.name + "' is already used by another joint (first at line " +
                         std::to_string(it->second.second) + ")");
      } else {
        first_of_name = true;
      }
    }
  }
  int type = -1;
  if (auto x = map.Require("type")) type = r_.Choice(*x, {"hinge", "ball", "fixed"});
  if (type >= 0) j.type = static_cast<JointType>(type);
  static const char* const kTypeNames[] = {"hinge", "ball", "fixed"};

  if (auto x = map.Require("bodies")) {
    const YAML::Node& n = x->node;
    if (!n.IsSequence() || n.size() != 2) {
      std::string got = r_.Describe(n);
      if (n.IsSequence()) got = "a list of " + std::to_string(n.size());
      r_.Error(*x, "must be a list of two body names [parent, child] (got " + got + ")");
    } else {
      std::string names[2];
      bool ok[2] = {false, false};
      for (size_t i = 0; i < 2; ++i) {
        const Val item = x->Item(i, n[i]);
        if (r_.String(item, names[i])) {
          j.bodies[i] = ResolveBody(item, names[i]);
          ok[i] = j.bodies[i] >= 0;
        }
      }
      if (ok[0] && ok[1] && j.bodies[0] == j.bodies[1]) {
        r_.Error(*x, "must name two different bodies (got '" + names[0] + "' twice)");
      }
    }
  }
  // Keys that only some joint types use.
  auto only_for = [&](const char* key, JointType t) {
    const MapView::Entry* e = map.Find(key);
    if (!e) return false;
    if (type >= 0 && j.type != t) {
      r_.ErrorInItem(map.self(), e->key_loc,
                     std::string("key '") + key + "' is only used by " +
                         kTypeNames[static_cast<int>(t)] + " joints (this one is " +
                         kTypeNames[type] + ")");
      return false;
    }
    return true;
  };
  const bool needs_anchor = type >= 0 && j.type != JointType::kFixed;
  if (auto x = needs_anchor ? map.Require("anchor") : map.Get("anchor")) {
    Vec3 a;
    if (Point(*x, a)) j.anchor = a;
  }
  if (type >= 0 && j.type == JointType::kHinge) {
    if (auto x = map.Require("axis")) {
      Vec3 a;
      if (r_.Direction(*x, a)) j.axis = a;
    }
  } else {
    only_for("axis", JointType::kHinge);
  }
  if (only_for("limits", JointType::kHinge)) {
    const Val x = *map.Get("limits");
    const YAML::Node& n = x.node;
    if (!n.IsSequence() || n.size() != 2) {
      std::string got = r_.Describe(n);
      if (n.IsSequence()) got = "a list of " + std::to_string(n.size());
      r_.Error(x, "must be a list of 2 angles [lo, hi] in degrees (got " + got + ")");
    } else {
      double lim[2] = {0, 0};
      const bool lo_ok = r_.Number(x.Item(0, n[0]), lim[0]);
      const bool hi_ok = r_.Number(x.Item(1, n[1]), lim[1]);
      if (lo_ok) WarnIfRadians(x.Item(0, n[0]), lim[0]);
      if (hi_ok) WarnIfRadians(x.Item(1, n[1]), lim[1]);
      if (lo_ok && hi_ok) {
        if (lim[0] > lim[1]) {
          r_.Error(x, "must have lo <= hi (got [" + n[0].Scalar() + ", " + n[1].Scalar() + "])");
        } else {
          j.limits = std::array<double, 2>{DegToRad(lim[0]), DegToRad(lim[1])};
        }
      }
    }
  }
  if (only_for("cone", JointType::kBall)) {
    double deg = 0;
    if (r_.Number(map.Find("cone")->value, deg, Range::Interval(0, 180, true, false))) {
      WarnIfRadians(map.Find("cone")->value, deg);
      j.cone = DegToRad(deg);
    }
  }
  if (first_of_name) joint_index_[j.name] = m_.joints.size();
  m_.joints.push_back(j);
}

// ---- sync groups and scripts (docs/guidance.md, "Synchronisation" and "Scripts") ----------

namespace {

const char* KindName(ActuatorKind k) {
  return k == ActuatorKind::kTranslation ? "translation" : "rotation";
}

bool HasActuator(const Body& b, ActuatorKind k) {
  return k == ActuatorKind::kTranslation ? b.translation.has_value()
                                         : b.rotation_actuator.has_value();
}

// The number of keys of an actuator the body has (face_path: the translation's).
size_t KeyCount(const Body& b, ActuatorKind k) {
  return k == ActuatorKind::kTranslation ? b.translation->keys.size()
                                         : b.rotation_actuator->keys.size();
}

bool Loops(const Body& b, ActuatorKind k) {
  return k == ActuatorKind::kTranslation ? b.translation->loop : b.rotation_actuator->loop;
}

// "a, b and c".
std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += (i + 1 == names.size()) ? " and " : ", ";
    out += names[i];
  }
  return out;
}

}  // namespace

std::string SceneReader::ActuatorName(const ActuatorRef& ref) const {
  return std::string("the ") + KindName(ref.kind) + " actuator of body '" +
         m_.bodies[static_cast<size_t>(ref.body)].name + "'";
}

bool SceneReader::CheckHasActuator(const Val& at, const ActuatorRef& ref, bool for_script) {
  const Body& b = m_.bodies[static_cast<size_t>(ref.body)];
  if (HasActuator(b, ref.kind)) return true;
  // Given in the file but not read: its own errors say why.
  if (actuator_given_.count({static_cast<size_t>(ref.body), static_cast<int>(ref.kind)})) {
    return false;
  }
  const std::string kind = KindName(ref.kind);
  r_.Error(at, "names " + ActuatorName(ref) + ", which it does not have" +
                   (for_script ? " (give it a " + kind +
                                     " actuator with enabled: false, for the script to enable)"
                               : std::string()));
  return false;
}

bool SceneReader::ReadActuatorKeys(MapView& map, bool for_script, ActuatorRef& out) {
  ActuatorRef ref;
  bool ok = true;
  if (auto b = map.Require("body")) {
    std::string name;
    if (r_.String(*b, name, "a body name")) ref.body = ResolveBody(*b, name);
  }
  if (ref.body < 0) ok = false;
  if (auto k = map.Get("actuator")) {
    const int kind = r_.Choice(*k, {"translation", "rotation"});
    if (kind < 0) ok = false;
    if (kind >= 0) ref.kind = static_cast<ActuatorKind>(kind);
  }
  if (!ok || !CheckHasActuator(map.self(), ref, for_script)) return false;
  out = ref;
  return true;
}

bool SceneReader::ReadActuatorRef(const Val& v, bool for_script, ActuatorRef& out) {
  if (v.node.IsMap()) {
    MapView map(r_, v, {"body", "actuator"});
    return map.ok() && ReadActuatorKeys(map, for_script, out);
  }
  std::string name;
  if (!r_.String(v, name, "a body name or {body, actuator}")) return false;
  ActuatorRef ref;
  ref.body = ResolveBody(v, name);
  if (ref.body < 0 || !CheckHasActuator(v, ref, for_script)) return false;
  out = ref;
  return true;
}

bool SceneReader::ExactlyOneKey(const MapView& map, const char* what,
                                const std::vector<std::string>& keys) {
  const size_t n = map.entries().size();
  if (n == 1) return true;
  if (n == 0) {
    // An unknown key was reported (with a suggestion) already.
    if (!map.had_unknown_key()) {
      r_.Error(map.self(), std::string("must have one key, ") + what + ": " +
                               JoinNames(keys) + " (got an empty map)");
    }
    return false;
  }
  std::vector<std::string> found;
  for (const MapView::Entry& e : map.entries()) found.push_back(e.key);
  r_.Error(map.self(), "has " + std::to_string(n) + " keys (" + JoinNames(found) + "); " + what +
                           " is a map of exactly one key: give each its own item of the list");
  return false;
}

void SceneReader::ReadSyncGroups(const Val& v) {
  auto items = r_.List(v);
  if (!items) return;
  if (items->size() > static_cast<size_t>(limits::kMaxSyncGroups)) {
    r_.Error(v, "has " + std::to_string(items->size()) + " sync groups; the limit is " +
                    std::to_string(limits::kMaxSyncGroups) + " sync groups");
    return;
  }
  std::map<std::string, int> group_lines;  // name -> line of the first group of that name
  // Every actuator in a group so far (body, kind) -> where.
  struct Place {
    size_t group;        // index into items
    std::string label;   // "sync group 'flock'"
    int line;            // the member's
  };
  std::map<std::pair<int, int>, Place> member_of;
  for (size_t gi = 0; gi < items->size(); ++gi) {
    const Val& item = (*items)[gi];
    const std::string valid_name = ValidNameIn(item.node);
    const std::string prefix = valid_name.empty() ? item.path : "sync group '" + valid_name + "'";
    MapView map(r_, item.AsItem(prefix), {"name", "tolerance", "members"});
    if (!map.ok()) continue;
    SyncGroup g;
    g.loc = item.loc;
    if (auto x = map.Require("name")) {
      if (r_.String(*x, g.name) && CheckName(*x, g.name, "a sync group name")) {
        const auto [it, fresh] = group_lines.emplace(g.name, x->loc.line);
        if (!fresh) {
          r_.Error(*x, "'" + g.name + "' is already used by another sync group (first at line " +
                           std::to_string(it->second) + ")");
        }
      }
    }
    if (auto x = map.Get("tolerance")) {
      PositiveUpTo(*x, g.tolerance, limits::kMaxSyncValue, "key units");
    }
    if (auto x = map.Require("members")) {
      if (auto members = r_.List(*x)) {
        if (members->size() > static_cast<size_t>(limits::kMaxSyncMembers)) {
          r_.Error(*x, "has " + std::to_string(members->size()) + " members; the limit is " +
                           std::to_string(limits::kMaxSyncMembers) + " members per sync group");
          continue;
        }
        if (members->size() < 2) {
          r_.ErrorInItem(map.self(), x->loc,
                         "a sync group needs at least 2 members, found " +
                             std::to_string(members->size()));
        }
        for (const Val& mv : *members) {
          SyncMember member;
          member.loc = mv.loc;
          if (!ReadSyncMember(mv, member)) continue;
          const std::pair<int, int> key{member.actuator.body,
                                        static_cast<int>(member.actuator.kind)};
          const auto [it, fresh] = member_of.emplace(key, Place{gi, prefix, mv.loc.line});
          if (!fresh) {
            const std::string where =
                it->second.group == gi ? std::string("this sync group") : it->second.label;
            r_.Error(mv, "is " + ActuatorName(member.actuator) + ", already a member of " + where +
                             " (line " + std::to_string(it->second.line) +
                             "): an actuator can be in one sync group only, once");
            continue;
          }
          g.members.push_back(member);
        }
      }
    }
    m_.sync_groups.push_back(std::move(g));
  }
}

bool SceneReader::ReadSyncMember(const Val& v, SyncMember& out) {
  if (!v.node.IsMap()) {
    // A plain name: the body's translation.
    std::string name;
    if (!r_.String(v, name, "a body name or a map {body, actuator, offset, rate, beats}")) {
      return false;
    }
    ActuatorRef ref;
    ref.body = ResolveBody(v, name);
    if (ref.body < 0 || !CheckHasActuator(v, ref, /*for_script=*/false)) return false;
    out.actuator = ref;
    return true;
  }
  MapView map(r_, v, {"body", "actuator", "offset", "rate", "beats"});
  if (!map.ok()) return false;
  bool ok = ReadActuatorKeys(map, /*for_script=*/false, out.actuator);
  if (ok && out.actuator.kind == ActuatorKind::kRotation) {
    const RotationActuator& ra =
        *m_.bodies[static_cast<size_t>(out.actuator.body)].rotation_actuator;
    if (ra.sync == RotationSync::kTranslation) {
      const MapView::Entry* k = map.Find("actuator");
      r_.Error(k->value, std::string("is rotation, but that rotation has ") +
                             (ra.face_path ? "face_path" : "sync: translation") +
                             ": its progress already follows its translation: put the "
                             "translation in the group");
      ok = false;
    }
  }
  if (auto x = map.Get("offset")) {
    double d = 0;
    if (r_.Number(*x, d)) {
      if (std::abs(d) > limits::kMaxSyncValue) {
        r_.Error(*x, "must be within +-" + G(limits::kMaxSyncValue) + " key units (got " +
                         r_.Describe(x->node) + ")");
        ok = false;
      } else {
        out.offset = d;
      }
    } else {
      ok = false;
    }
  }
  const MapView::Entry* rate = map.Find("rate");
  const MapView::Entry* beats = map.Find("beats");
  if (rate && beats) {
    ErrorTogether(map, *rate, *beats);
    return false;
  }
  if (rate) ok = PositiveUpTo(rate->value, out.rate, limits::kMaxSyncValue, "key units") && ok;
  if (beats) {
    double n = 0;
    if (!PositiveUpTo(beats->value, n, limits::kMaxSyncValue, "loops")) return false;
    if (!ok) return false;
    const Body& b = m_.bodies[static_cast<size_t>(out.actuator.body)];
    if (!Loops(b, out.actuator.kind)) {
      r_.Error(beats->value, "is only for a looped actuator (rate = beats x its number of keys), "
                             "but " + ActuatorName(out.actuator) +
                                 " is an open path: give rate instead");
      return false;
    }
    out.rate = n * static_cast<double>(KeyCount(b, out.actuator.kind));
  }
  return ok;
}

void SceneReader::ReadScripts(const Val& v) {
  auto items = r_.List(v);
  if (!items) return;
  if (items->size() > static_cast<size_t>(limits::kMaxScripts)) {
    r_.Error(v, "has " + std::to_string(items->size()) + " scripts; the limit is " +
                    std::to_string(limits::kMaxScripts) + " scripts");
    return;
  }
  std::map<std::string, int> script_lines;
  for (const Val& item : *items) {
    const std::string name = ValidNameIn(item.node);
    ReadScript(item.AsItem(name.empty() ? item.path : "script '" + name + "'"), script_lines);
  }
}

void SceneReader::ReadScript(const Val& v, std::map<std::string, int>& script_lines) {
  const size_t errors_before = r_.ErrorCount();
  MapView map(r_, v, {"name", "initial", "states"});
  if (!map.ok()) return;
  Script s;
  s.loc = v.loc;
  if (auto x = map.Require("name")) {
    if (r_.String(*x, s.name) && CheckName(*x, s.name, "a script name")) {
      const auto [it, fresh] = script_lines.emplace(s.name, x->loc.line);
      if (!fresh) {
        r_.Error(*x, "'" + s.name + "' is already used by another script (first at line " +
                         std::to_string(it->second) + ")");
      }
    }
  }
  StateNames names;
  std::vector<std::string> state_prefixes;
  bool states_ok = false;
  if (auto x = map.Require("states")) {
    if (auto states = r_.List(*x)) {
      if (states->empty()) {
        r_.Error(*x, "must have at least 1 state {name, enter, transitions}");
      } else if (states->size() > static_cast<size_t>(limits::kMaxScriptStates)) {
        r_.Error(*x, "has " + std::to_string(states->size()) + " states; the limit is " +
                         std::to_string(limits::kMaxScriptStates) + " states per script");
      } else {
        states_ok = true;
        // Names first: transitions and `initial` may name later states.
        for (size_t i = 0; i < states->size(); ++i) {
          const std::string name = ValidNameIn((*states)[i].node);
          state_prefixes.push_back(v.prefix + ", " +
                                   (name.empty() ? (*states)[i].path : "state '" + name + "'"));
          if (!name.empty() &&
              names.index.emplace(name, std::make_pair(i, (*states)[i].loc.line)).second) {
            names.names.push_back(name);
          }
        }
        s.states.resize(states->size());
        for (size_t i = 0; i < states->size(); ++i) {
          ReadScriptState((*states)[i].AsItem(state_prefixes[i]), i, names, s.states[i]);
        }
      }
    }
  }
  if (auto x = map.Get("initial"); x && states_ok) {
    std::string name;
    if (r_.String(*x, name, "a state name")) {
      const int i = ResolveState(*x, name, names);
      if (i >= 0) s.initial = i;
    }
  }
  if (states_ok && r_.ErrorCount() == errors_before) CheckScriptGraph(s, state_prefixes);
  m_.scripts.push_back(std::move(s));
}

int SceneReader::ResolveState(const Val& v, const std::string& name, const StateNames& names) {
  const auto it = names.index.find(name);
  if (it != names.index.end()) return static_cast<int>(it->second.first);
  r_.Error(v, "names an unknown state '" + name + "'" + r_.DidYouMean(name, names.names) +
                  " (the script's states: " + JoinNames(names.names) + ")");
  return -1;
}

void SceneReader::ReadScriptState(const Val& v, size_t index, const StateNames& names,
                                  ScriptStateDef& out) {
  out.loc = v.loc;
  MapView map(r_, v, {"name", "enter", "transitions"});
  if (!map.ok()) return;
  if (auto x = map.Require("name")) {
    if (r_.String(*x, out.name) && CheckName(*x, out.name, "a state name")) {
      const auto it = names.index.find(out.name);
      if (it != names.index.end() && it->second.first != index) {
        r_.Error(*x, "'" + out.name + "' is already used by another state of this script "
                     "(first at line " + std::to_string(it->second.second) + ")");
      }
    }
  }
  if (auto x = map.Get("enter")) {
    if (auto items = r_.List(*x)) {
      for (const Val& item : *items) {
        ScriptAction a;
        a.loc = item.loc;
        if (ReadAction(item, a)) out.enter.push_back(std::move(a));
      }
    }
  }
  if (auto x = map.Get("transitions")) {
    if (auto items = r_.List(*x)) {
      for (const Val& item : *items) {
        MapView tm(r_, item, {"when", "to"});
        if (!tm.ok()) continue;
        ScriptTransition t;
        t.loc = item.loc;
        bool ok = false;
        if (auto w = tm.Require("when")) {
          t.when.loc = w->loc;
          ok = ReadEvent(*w, t.when);
        }
        if (auto to = tm.Require("to")) {
          std::string name;
          if (r_.String(*to, name, "a state name")) t.to = ResolveState(*to, name, names);
        }
        if (ok && t.to >= 0) out.transitions.push_back(std::move(t));
      }
    }
  }
}

bool SceneReader::ReadAction(const Val& v, ScriptAction& out) {
  // In the order of ScriptAction::Kind.
  static const std::vector<std::string> kKinds = {"set_path", "set",   "enable",
                                                  "disable",  "spawn", "break_joint"};
  MapView map(r_, v, kKinds);
  if (!map.ok() || !ExactlyOneKey(map, "an action", kKinds)) return false;
  const MapView::Entry& e = map.entries().front();
  out.kind = static_cast<ScriptAction::Kind>(
      std::find(kKinds.begin(), kKinds.end(), e.key) - kKinds.begin());
  switch (out.kind) {
    case ScriptAction::Kind::kSetPath: return ReadSetPath(e.value, out);
    case ScriptAction::Kind::kSet: return ReadSet(e.value, out);
    case ScriptAction::Kind::kEnable:
    case ScriptAction::Kind::kDisable:
      return ReadActuatorRef(e.value, /*for_script=*/true, out.actuator);
    case ScriptAction::Kind::kSpawn: {
      std::string name;
      if (!r_.String(e.value, name, "a body name")) return false;
      out.body = ResolveBody(e.value, name);
      if (out.body < 0) return false;
      const Body& b = m_.bodies[static_cast<size_t>(out.body)];
      if (!b.spawn_by_script && !(b.spawn_time > 0)) {
        r_.Error(e.value, "names body '" + name + "', which is there from the start: give it "
                          "spawn_time: script (or a spawn_time > 0) to spawn it");
        return false;
      }
      spawned_.insert(out.body);
      return true;
    }
    case ScriptAction::Kind::kBreakJoint: {
      std::string name;
      if (!r_.String(e.value, name, "a joint name")) return false;
      const auto it = joint_index_.find(name);
      if (it == joint_index_.end()) {
        r_.Error(e.value, "names an unknown joint '" + name + "'" +
                              r_.DidYouMean(name, joint_names_) +
                              (joint_names_.empty() ? "; give the joint a name (joints' key name)"
                                                    : ""));
        return false;
      }
      out.joint = static_cast<int>(it->second);
      return true;
    }
  }
  return false;
}

bool SceneReader::ReadSetPath(const Val& v, ScriptAction& out) {
  MapView map(r_, v, {"body", "actuator", "keys", "tension", "loop"});
  if (!map.ok()) return false;
  ActuatorRef ref;
  if (!ReadActuatorKeys(map, /*for_script=*/true, ref)) return false;
  out.actuator = ref;
  const Body& b = m_.bodies[static_cast<size_t>(ref.body)];
  bool ok = true;
  std::optional<Val> keys = map.Require("keys");
  if (!keys) ok = false;
  if (ref.kind == ActuatorKind::kTranslation) {
    const TranslationActuator& ta = *b.translation;
    out.tension = ta.tension;
    out.loop = ta.loop;
    if (b.rotation_actuator && b.rotation_actuator->sync == RotationSync::kTranslation &&
        !b.rotation_actuator->face_path) {
      r_.Error(v, "gives " + ActuatorName(ref) + " a new path, but its rotation has sync: "
                  "translation, whose keys belong to the old translation keys (use face_path, "
                  "or no sync)");
      return false;
    }
    if (auto x = map.Get("tension")) {
      ok = r_.Number(*x, out.tension, Range::Interval(0, 1, false, true)) && ok;
    }
    if (auto x = map.Get("loop")) ok = r_.Bool(*x, out.loop) && ok;
    if (keys) {
      if (auto items = r_.List(*keys)) {
        if (items->size() < 2) {
          r_.Error(*keys, "must have at least 2 points (got " + std::to_string(items->size()) +
                              ")");
          ok = false;
        }
        for (const Val& item : *items) {
          Vec3 p;
          if (Point(item, p)) {
            out.keys.push_back(p);
          } else {
            ok = false;
          }
        }
      } else {
        ok = false;
      }
    }
    if (ok) out.slot = m_.script_path_count++;
    return ok;
  }
  const RotationActuator& ra = *b.rotation_actuator;
  out.loop = ra.loop;
  if (ra.face_path) {
    r_.Error(v, "gives " + ActuatorName(ref) + " new keys, but its orientations come from "
                "face_path (the translation path): give the translation a new path instead");
    return false;
  }
  if (const MapView::Entry* t = map.Find("tension")) {
    r_.ErrorInItem(map.self(), t->key_loc,
                   map.KeyPath("tension") + " is only for a translation path (a rotation path "
                                            "has no tension)");
    ok = false;
  }
  std::optional<Val> loop = map.Get("loop");
  if (loop) ok = r_.Bool(*loop, out.loop) && ok;
  if (keys) {
    if (auto items = r_.List(*keys)) {
      if (items->size() < 2) {
        r_.Error(*keys, "must have at least 2 orientations (got " +
                            std::to_string(items->size()) + ")");
        ok = false;
      }
      std::vector<std::optional<WrittenRotation>> written;
      for (const Val& item : *items) {
        Quat q = Quat::Identity();
        std::optional<WrittenRotation> w;
        if (ReadRotation(item, q, &w)) {
          out.rotation_keys.push_back(q);
          written.push_back(w);
        } else {
          ok = false;
        }
      }
      out.rotation_turns = WrittenTurns(written);
      // sync: translation: key i still belongs to translation key i.
      if (ok && ra.sync == RotationSync::kTranslation && b.translation) {
        if (out.rotation_keys.size() != b.translation->keys.size()) {
          r_.Error(*keys, "must have as many orientations as the translation has keys with "
                          "sync: translation (rotation key i belongs to translation key i): got " +
                              std::to_string(out.rotation_keys.size()) + " for " +
                              std::to_string(b.translation->keys.size()));
          ok = false;
        } else if (out.loop != b.translation->loop) {
          r_.Error(loop ? *loop : v,
                   std::string("must loop as the translation does with sync: translation "
                               "(translation loop: ") +
                       (b.translation->loop ? "true" : "false") + ")");
          ok = false;
        }
      }
    } else {
      ok = false;
    }
  }
  if (ok) out.slot = m_.script_rotation_path_count++;
  return ok;
}

bool SceneReader::ReadSet(const Val& v, ScriptAction& out) {
  MapView map(r_, v,
              {"body", "actuator", "max_force", "max_torque", "basic_distance", "basic_angle"});
  if (!map.ok()) return false;
  ActuatorRef ref;
  if (!ReadActuatorKeys(map, /*for_script=*/true, ref)) return false;
  out.actuator = ref;
  const bool translation = ref.kind == ActuatorKind::kTranslation;
  const char* limit_key = translation ? "max_force" : "max_torque";
  const char* basic_key = translation ? "basic_distance" : "basic_angle";
  bool ok = true;
  // The other kind's keys: name the right one.
  const std::pair<const char*, const char*> wrong[] = {
      {translation ? "max_torque" : "max_force", limit_key},
      {translation ? "basic_angle" : "basic_distance", basic_key}};
  for (const auto& [key, right] : wrong) {
    if (const MapView::Entry* e = map.Find(key)) {
      r_.ErrorInItem(map.self(), e->key_loc,
                     map.KeyPath(key) + " is not a key of " + ActuatorName(ref) + ": give " +
                         right);
      ok = false;
    }
  }
  const MapView::Entry* limit = map.Find(limit_key);
  const MapView::Entry* basic = map.Find(basic_key);
  if (!limit && !basic) {
    if (ok) {
      r_.Error(v, std::string("must give ") + limit_key + ", " + basic_key +
                      " or both (the values of " + ActuatorName(ref) + " to change)");
    }
    return false;
  }
  if (limit) {
    double x = 0;
    if (PositiveUpTo(limit->value, x, translation ? limits::kMaxForce : limits::kMaxTorque,
                     translation ? "N" : "N m")) {
      out.limit = x;
    } else {
      ok = false;
    }
  }
  if (basic) {
    double x = 0;
    if (translation) {
      if (Length(basic->value, x)) {
        out.basic = x;
      } else {
        ok = false;
      }
    } else if (r_.Number(basic->value, x, Range::Positive())) {
      WarnIfRadians(basic->value, x);
      out.basic = DegToRad(x);
    } else {
      ok = false;
    }
  }
  return ok;
}

bool SceneReader::ReadEvent(const Val& v, ScriptEvent& out) {
  // In the order of ScriptEvent::Kind.
  static const std::vector<std::string> kKinds = {"key_reached", "path_end", "contact",
                                                  "time",        "after",    "path_dist"};
  MapView map(r_, v, kKinds);
  if (!map.ok() || !ExactlyOneKey(map, "an event", kKinds)) return false;
  const MapView::Entry& e = map.entries().front();
  const Val& x = e.value;
  out.kind = static_cast<ScriptEvent::Kind>(
      std::find(kKinds.begin(), kKinds.end(), e.key) - kKinds.begin());
  switch (out.kind) {
    case ScriptEvent::Kind::kKeyReached: {
      MapView km(r_, x, {"body", "actuator", "key"});
      if (!km.ok()) return false;
      const bool ref_ok = ReadActuatorKeys(km, /*for_script=*/true, out.actuator);
      std::optional<Val> key = km.Require("key");
      if (!key || !r_.Integer(*key, out.key) || !ref_ok) return false;
      const size_t n =
          KeyCount(m_.bodies[static_cast<size_t>(out.actuator.body)], out.actuator.kind);
      if (out.key < 0 || static_cast<size_t>(out.key) >= n) {
        r_.Error(*key, "must be a key of " + ActuatorName(out.actuator) + ", 0 .. " +
                           std::to_string(n > 0 ? n - 1 : 0) + " (got " +
                           r_.Describe(key->node) + ")");
        return false;
      }
      return true;
    }
    case ScriptEvent::Kind::kPathEnd: {
      if (!ReadActuatorRef(x, /*for_script=*/true, out.actuator)) return false;
      if (Loops(m_.bodies[static_cast<size_t>(out.actuator.body)], out.actuator.kind)) {
        r_.Error(x, "names " + ActuatorName(out.actuator) +
                        ", which loops: a loop has no end (use key_reached)");
        return false;
      }
      return true;
    }
    case ScriptEvent::Kind::kContact: {
      const YAML::Node& n = x.node;
      if (!n.IsSequence() || n.size() != 2) {
        std::string got = r_.Describe(n);
        if (n.IsSequence()) got = "a list of " + std::to_string(n.size());
        r_.Error(x, "must be a list of two body names [a, b] (got " + got + ")");
        return false;
      }
      std::string names[2];
      bool ok = true;
      for (size_t i = 0; i < 2; ++i) {
        const Val item = x.Item(i, n[i]);
        if (r_.String(item, names[i], "a body name")) {
          out.bodies[i] = ResolveBody(item, names[i]);
        }
        ok = out.bodies[i] >= 0 && ok;
      }
      if (ok && out.bodies[0] == out.bodies[1]) {
        r_.Error(x, "must name two different bodies (got '" + names[0] + "' twice)");
        return false;
      }
      return ok;
    }
    case ScriptEvent::Kind::kTime: return r_.Number(x, out.seconds, Range::NonNegative());
    case ScriptEvent::Kind::kAfter: {
      double d = 0;
      if (!r_.Number(x, d)) return false;
      if (!(d > 0)) {
        r_.Error(x, "must be > 0 (got " + r_.Describe(x.node) +
                        "): `after` is a delay since the state was entered; to go on at once, use "
                        "the event itself, or a positive delay");
        return false;
      }
      out.seconds = d;
      return true;
    }
    case ScriptEvent::Kind::kPathDist: {
      MapView pm(r_, x, {"body", "above", "for"});
      if (!pm.ok()) return false;
      bool ok = true;
      if (auto b = pm.Require("body")) {
        std::string name;
        if (r_.String(*b, name, "a body name")) out.actuator.body = ResolveBody(*b, name);
        ok = out.actuator.body >= 0 && CheckHasActuator(*b, out.actuator, /*for_script=*/true);
      } else {
        ok = false;
      }
      if (auto a = pm.Require("above")) {
        ok = Length(*a, out.above) && ok;
      } else {
        ok = false;
      }
      if (auto f = pm.Get("for")) ok = r_.Number(*f, out.seconds, Range::NonNegative()) && ok;
      return ok;
    }
  }
  return false;
}

void SceneReader::CheckScriptGraph(const Script& s,
                                   const std::vector<std::string>& state_prefixes) {
  const size_t n = s.states.size();
  const size_t initial = static_cast<size_t>(s.initial);
  // Reachable from the initial state, over every transition: a depth-first walk whose frontier
  // holds the states reached and not yet followed.
  std::vector<bool> reached(n, false);
  std::vector<size_t> frontier{initial};
  reached[initial] = true;
  while (!frontier.empty()) {
    const size_t i = frontier.back();
    frontier.pop_back();
    for (const ScriptTransition& t : s.states[i].transitions) {
      const size_t to = static_cast<size_t>(t.to);
      if (!reached[to]) {
        reached[to] = true;
        frontier.push_back(to);
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (reached[i]) continue;
    warnings_.push_back(Diagnostic{
        s.states[i].loc, "state '" + s.states[i].name + "' of script '" + s.name +
                             "' is never entered: no transition leads to it (from the initial "
                             "state '" + s.states[initial].name + "')"});
  }
  // A cycle of transitions none of which waits (`after`): once its events hold, it would run
  // for ever within one timestep. Depth-first over those transitions, the initial state's
  // first; the first cycle found is reported, at the transition that closes it.
  enum Color { kNew, kOnPath, kDone };
  std::vector<Color> color(n, kNew);
  struct Frame {
    size_t state;
    size_t next;  // the next transition of `state` to follow
  };
  std::vector<Frame> path;
  std::vector<size_t> starts{initial};
  for (size_t i = 0; i < n; ++i) starts.push_back(i);
  for (const size_t start : starts) {
    if (color[start] != kNew) continue;
    color[start] = kOnPath;
    path.push_back(Frame{start, 0});
    while (!path.empty()) {
      const size_t at = path.back().state;
      const size_t k = path.back().next;
      const std::vector<ScriptTransition>& ts = s.states[at].transitions;
      if (k == ts.size()) {
        color[at] = kDone;
        path.pop_back();
        continue;
      }
      ++path.back().next;
      const ScriptTransition& t = ts[k];
      if (t.when.kind == ScriptEvent::Kind::kAfter) continue;
      const size_t to = static_cast<size_t>(t.to);
      if (color[to] == kNew) {
        color[to] = kOnPath;
        path.push_back(Frame{to, 0});
        continue;
      }
      if (color[to] != kOnPath) continue;
      // The cycle: `to` .. `at` on the path, then back to `to`.
      std::string cycle;
      size_t first = path.size() - 1;
      while (path[first].state != to) --first;
      for (size_t i = first; i < path.size(); ++i) {
        cycle += "'" + s.states[path[i].state].name + "' -> ";
      }
      cycle += "'" + s.states[to].name + "'";
      r_.ErrorAt(t.loc, state_prefixes[at] + ": transitions[" + std::to_string(k) +
                            "] closes a cycle of transitions without a delay, " + cycle +
                            ": it could run for ever in one timestep; add an `after:` delay "
                            "to one of them");
      return;
    }
  }
}

// ---- entry points -----------------------------------------------------------------------

// The scene name when the file gives none: the file name without its extension, made an
// identifier (every character other than letters, digits, _ and - becomes _; at most
// limits::kMaxNameLength characters), "scene" when that leaves nothing.
std::string DefaultName(const std::string& file) {
  std::string stem = fs::path(file).stem().string();
  for (char& c : stem) {
    if (!IsValidName(std::string(1, c))) c = '_';
  }
  if (stem.size() > static_cast<size_t>(limits::kMaxNameLength)) {
    stem.resize(static_cast<size_t>(limits::kMaxNameLength));
  }
  return stem.empty() ? std::string("scene") : stem;
}

LoadResult LoadFromText(const std::string& text, const std::string& file_name,
                        const std::string& base_dir, const LoadOptions& options) {
  LoadResult result;
  Reader r(file_name, text);
  if (static_cast<long long>(text.size()) > scene_internal::kMaxSceneBytes) {
    result.diagnostics.Error(FileLoc{file_name, 0, 0},
                             "the scene is larger than the limit of " +
                                 std::to_string(scene_internal::kMaxSceneBytes / (1024 * 1024)) +
                                 " MiB (" + std::to_string(scene_internal::kMaxSceneBytes) +
                                 " bytes): it has " + std::to_string(text.size()) + " bytes");
    return result;
  }
  scene_internal::ParsedText parsed = scene_internal::ParseYaml(text, file_name);
  if (parsed.error) {
    result.diagnostics.Error(parsed.error->loc, std::move(parsed.error->message));
    return result;
  }
  if (parsed.empty) {
    result.diagnostics.Error(FileLoc{file_name, 1, 1},
                             "the scene file is empty (it needs at least guidesim: 1 and "
                             "duration)");
    return result;
  }
  const YAML::Node& root = parsed.root;

  Model model;
  model.file = file_name;
  model.name = DefaultName(file_name);
  const Val root_val = r.Root(root);
  if (!root.IsMap()) {
    r.ErrorAt(root_val.loc, "the scene must be a map of keys such as guidesim: 1 (got " +
                                r.Describe(root) + ")");
  } else {
    SceneReader reader(r, model, base_dir);
    reader.SetAssetDirs(options.asset_dirs);
    reader.Read(root_val);
    for (auto& w : reader.TakeWarnings()) result.diagnostics.Warning(w.loc, std::move(w.message));
  }
  for (auto& d : r.TakeSorted()) result.diagnostics.Error(d.loc, std::move(d.message));
  if (result.diagnostics.HasErrors()) return result;

  if (options.check_supported) {
    CheckSupported(model, result.diagnostics);
    if (result.diagnostics.HasErrors()) return result;
  }
  result.model = std::move(model);
  return result;
}

}  // namespace

LoadResult LoadScene(const std::string& path, const LoadOptions& options) {
  LoadResult result;
  const auto fail = [&](const std::string& why) {
    result.diagnostics.Error(FileLoc{path, 0, 0}, "cannot read the scene file: " + why);
    return result;
  };
  // Only a regular file of bounded size: a directory, a FIFO (which would block) or a device
  // such as /dev/zero (which never ends) is refused before reading (core/regular_file.h).
  std::string text;
  const Status read =
      ReadRegularFile(path, static_cast<std::uint64_t>(scene_internal::kMaxSceneBytes), &text);
  if (!read.ok()) return fail(read.message());
  const std::string base_dir = fs::path(path).parent_path().string();
  return LoadFromText(text, path, base_dir, options);
}

LoadResult LoadSceneFromString(const std::string& text, const std::string& file_name,
                               const std::string& base_dir, const LoadOptions& options) {
  return LoadFromText(text, file_name, base_dir, options);
}

std::vector<std::string> AssetPathFolders(const std::string& colon_separated) {
  std::vector<std::string> folders;
  size_t start = 0;
  while (start <= colon_separated.size()) {
    size_t end = colon_separated.find(':', start);
    if (end == std::string::npos) end = colon_separated.size();
    if (end > start) folders.push_back(colon_separated.substr(start, end - start));
    start = end + 1;
  }
  return folders;
}

void CheckSupported(const Model& /*model*/, Diagnostics& /*diagnostics*/) {
  // Every part of format v1 is simulated: nothing is refused (the last, `deformable`, since
  // issue 11). Kept as the place for a part that is read before it is built.
}

}  // namespace guidesim
