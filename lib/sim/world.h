#pragma once
// The rigid-body world: the mutable State of a Model, advanced one control timestep at a
// time by World::Step (the paper's animation step, Figure 2).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "collision/collision.h"
#include "math/spline.h"
#include "math/types.h"
#include "scene/model.h"
#include "sim/contact_solver.h"
#include "sim/joint_solver.h"
#include "sim/mass.h"

namespace guidesim {

// What never changes for a body during a run, derived once from the Model.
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

struct BodyState {
  Vec3 x{0, 0, 0};               // world position of the centre of mass (unit: m)
  Quat q = Quat::Identity();     // worldFromBody
  Vec3 v{0, 0, 0};               // linear velocity of the centre of mass, world (unit: m/s)
  Vec3 w{0, 0, 0};               // angular velocity, world (unit: rad/s)
  bool active = true;            // false before the body's spawn_time
};

// The guidance of one body (paper sections 3 and 4): its targets, its sensor's memory and the
// actuator force and torque it applies during the timestep that follows.
struct GuidanceState {
  bool has_translation = false, has_rotation = false;
  // Translation actuator.
  double target_u = 0;           // target parameter on the path (key units; never decreases)
  Vec3 target{0, 0, 0};          // the target point (unit: m)
  double path_dist = 0;          // from the guided point to the nearest point of the path (m)
  Vec3 force{0, 0, 0};           // actuator force, after clamping (unit: N)
  bool force_saturated = false;
  Vec3 external_force{0, 0, 0};  // the sensor's estimate being compensated (unit: N)
  Vec3 predicted_x{0, 0, 0};     // where the force alone would put the centre of mass (m)
  bool translation_settled = false;  // at rest at the end of the path: the sensor holds
  // Rotation actuator.
  double target_ru = 0;          // rotation target parameter (key units)
  Quat target_q = Quat::Identity();
  double rot_err = 0;            // angle between the body and the rotation target (unit: rad)
  Vec3 torque{0, 0, 0};          // actuator torque, after clamping (unit: N m)
  bool torque_saturated = false;
  Vec3 external_torque{0, 0, 0}; // (unit: N m)
  Quat predicted_q = Quat::Identity();
  bool rotation_settled = false;
  bool predicted = false;        // a prediction exists (from the second timestep on)
};

struct State {
  std::int64_t substep = 0;      // physics substeps done since t = 0
  std::int64_t step = 0;         // control timesteps done since t = 0
  double time = 0;               // substep / (substeps / dt), from the count (unit: s)
  std::vector<BodyState> bodies;
  std::vector<GuidanceState> guidance;  // one per body
  int contacts_max = 0;          // most contact points pushing in one substep so far
};

class World {
 public:
  explicit World(const Model& model);

  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  const RigidInfo& info(size_t body) const { return info_[body]; }
  // The translation path of body i, or null if it has no translation actuator.
  const CardinalSpline* path(size_t i) const { return paths_[i] ? &*paths_[i] : nullptr; }
  double SubstepLength() const { return h_; }

  // World position of body `i`'s frame origin (the CSV's p*): x - R com_local.
  Vec3 OriginPosition(size_t i) const;
  Vec3 OriginPosition(size_t i, const BodyState& s) const;
  // The world angular momentum of body i about its centre of mass: R J R^T w.
  Vec3 AngularMomentum(size_t i) const;
  double KineticEnergy(size_t i) const;

  // Called after every physics substep with the states before and after it.
  using SubstepObserver = std::function<void(const State& before, const State& after)>;

  // One control timestep dt = model.timestep, made of model.substeps physics substeps.
  void Step(const SubstepObserver& observer = nullptr);

  // Joint j's anchor separation (m) and, for a hinge, its angle (rad), at the current state.
  double JointAnchorSeparation(size_t j) const;
  double JointHingeAngle(size_t j) const;

  // Empty while the simulation is sound; else why it stopped, e.g. "body 'ball' became
  // non-finite at t = 1.24 s" (see CheckHealth). Step() does nothing once it is set; the
  // state is then the broken one, for no further use.
  const std::string& failure() const { return failure_; }
  bool failed() const { return !failure_.empty(); }
  // Bounds past which a body's motion is taken for a blow-up (unit: m/s, rad/s).
  static constexpr double kMaxSpeed = 1e6;
  static constexpr double kMaxAngularSpeed = 1e6;

  // The contacts found at the start of the last timestep (world points and normals).
  const std::vector<Contact>& contacts() const { return contacts_; }

 private:
  bool CheckHealth();
  void Guide();
  void Sense(size_t i);
  void Target(size_t i);
  void Actuate(size_t i);
  Vec3 GuidedPosition(size_t i) const;
  Mat3 WorldInertia(size_t i) const;
  void DetectContacts();
  void Substep();
  void SpawnBodies();
  void IntegrateAngular(size_t i, SolverBody& b) const;
  void LoadSolverBodies();
  void UpdateInverseInertia(size_t i);
  void StoreSolverBodies();

  const Model& model_;
  std::vector<RigidInfo> info_;
  State state_;
  double h_ = 0;                 // physics substep length (unit: s)
  CollisionWorld collision_;
  std::vector<double> friction_, restitution_;
  // Scratch, reused every step.
  std::vector<CollisionPose> poses_;
  ContactQuery query_;
  std::vector<Contact> contacts_;
  ContactSolver solver_;
  std::optional<JointSolver> joints_;
  std::vector<std::optional<CardinalSpline>> paths_;      // per body, translation actuator
  std::vector<std::optional<QuatSpline>> rotation_paths_;  // per body, rotation actuator
  std::vector<SolverBody> solver_bodies_;
  std::vector<char> touching_;   // per body: touched another body in the last timestep
  std::string failure_;          // see failure()
};

}  // namespace guidesim
