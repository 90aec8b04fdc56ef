#pragma once
// What a World derives once from a Model and never changes during a run: mass properties,
// the key-frame splines, materials, the collision geometry and the joint frames. Everything
// that changes lives in State (world.h); a State and the CompiledModel of its Model are all a
// World is, so a World made from a copy of a State continues exactly as the original.
#include <array>
#include <optional>
#include <vector>

#include "collision/collision.h"
#include "deform/contact.h"
#include "deform/display.h"
#include "math/spline.h"
#include "math/types.h"
#include "scene/model.h"
#include "sim/joint_solver.h"

namespace guidesim {

// What never changes for a body during a run.
struct RigidInfo {
  bool is_static = false;
  double mass = 0;               // (unit: kg); 0 for static bodies
  double inv_mass = 0;           // (unit: 1/kg); 0 for static bodies
  Vec3 com_local{0, 0, 0};       // centre of mass in the body frame (unit: m)
  Mat3 inertia_body = Mat3::Zero();  // about the centre of mass, body axes (kg m^2)
  Vec3 principal_moments{0, 0, 0};   // eigenvalues of inertia_body (kg m^2)
  Quat body_from_principal = Quat::Identity();  // principal axes expressed in the body frame
  bool isotropic = false;        // all principal moments equal (spheres, cubes)
  double bounding_radius = 0;    // of the shape about the centre of mass (unit: m)
  double spawn_time = 0;         // (unit: s)
};

// What never changes for a deformable body (Body::deformable): its flesh and display mesh.
struct FleshInfo {
  deform::Flesh flesh;
  deform::DisplayMesh display;   // the rest mesh and its vertices' core rays
  deform::BulgeOptions bulge;
};

// The Model as collision detection sees it: every deformable body's shape is its core (the
// shape shrunk by its flesh's thickness), so the contacts found are between cores, and the
// flesh lies within their margins (see World::DetectContacts).
Model CoreModel(const Model& model);

// The watched pairs of the scripts' contact events (distinct, a < b, in file order) and the
// number of their path_dist events: the sizes of State::pairs_touching and above_since.
std::vector<std::array<int, 2>> WatchedPairs(const Model& model);
int PathDistEvents(const Model& model);

struct CompiledModel {
  // `model` must outlive this.
  explicit CompiledModel(const Model& model);
  CompiledModel(const CompiledModel&) = delete;
  CompiledModel& operator=(const CompiledModel&) = delete;

  const Model& model;
  double h = 0;                  // physics substep length, timestep / substeps (unit: s)
  std::vector<RigidInfo> info;   // per body
  std::vector<double> friction, restitution;  // per body
  std::vector<std::optional<CardinalSpline>> paths;      // per body, translation actuator
  std::vector<std::optional<QuatSpline>> rotation_paths;  // per body, rotation actuator
  // The paths of the scripts' set_path actions, by slot (ScriptAction::slot).
  std::vector<CardinalSpline> script_paths;
  std::vector<QuatSpline> script_rotation_paths;
  // The scripts' transitions numbered in file order (script, state, transition): the first
  // one of each state, [script][state]; and per transition, its slot in the state that
  // remembers between timesteps (State::pairs_touching for a contact event, State::above_since
  // for path_dist), or -1.
  std::vector<std::vector<int>> first_transition;
  std::vector<int> event_slot;
  std::vector<std::array<int, 2>> watched_pairs;  // contact events' pairs (a < b), by slot
  int path_dist_events = 0;
  std::vector<std::optional<FleshInfo>> flesh;  // per body: set for deformable bodies
  bool has_flesh = false;        // some body is deformable
  Model core_model;              // the Model with cores for shapes (CoreModel)
  // Collision geometry of core_model (FCL objects, mesh BVHs); joined bodies are ignored pairs. Its
  // queries reuse scratch buffers of their own, which hold nothing between timesteps.
  CollisionWorld collision;
  JointSolver joints;            // anchors, axes and limits from the poses at t = 0
};

}  // namespace guidesim
