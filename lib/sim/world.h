#pragma once
// The rigid-body world: a State, and the CompiledModel of its Model, advanced one control
// timestep at a time by World::Step (the paper's animation step, Figure 2).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "collision/collision.h"
#include "math/spline.h"
#include "math/types.h"
#include "scene/model.h"
#include "sim/compiled_model.h"
#include "sim/contact_solver.h"
#include "sim/flesh_contacts.h"
#include "sim/joint_solver.h"
#include "core/profile.h"
#include "math/pose.h"
#include "snapshot/snapshot.h"

namespace guidesim {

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
  // What scripts change (docs/guidance.md, "Scripts"); at t = 0 the Model's values. A
  // disabled actuator applies nothing and its target waits; its sensor goes on learning.
  bool translation_on = true, rotation_on = true;
  double max_force = 0, basic_distance = 0;  // (unit: N, m)
  double max_torque = 0, basic_angle = 0;    // (unit: N m, rad)
  int path_slot = -1;            // -1: the actuator's keys; else a set_path's slot
  int rotation_path_slot = -1;
};

// The Model's values of what scripts change (GuidanceState::translation_on .. path_slot).
void ResetControls(const Body& body, GuidanceState* g);

// One transition of a script (World::script_log, simulate --events-csv).
struct ScriptLogEntry {
  double time = 0;               // (unit: s)
  int script = -1;               // index into Model::scripts
  int from = -1, to = -1;        // states; from = -1: the script's start
  std::string event;             // what fired, e.g. "contact striker ball_b"
};

// Everything that changes during a run, at a timestep boundary. With the Model it is the
// whole of a World: World(model, state) continues bit for bit as the World it was copied
// from (sim/state_io.h serializes it for the simulation cache's checkpoints).
struct State {
  std::int64_t substep = 0;      // physics substeps done since t = 0
  std::int64_t step = 0;         // control timesteps done since t = 0
  double time = 0;               // substep / (substeps / dt), from the count (unit: s)
  std::vector<BodyState> bodies;          // one per Model::bodies entry (spawn flags too)
  std::vector<GuidanceState> guidance;    // one per body: targets, sensors, actuators
  // The contact solver's impulses at the end of the last timestep: they warm-start the
  // contacts of the next one (sorted by body pair, as the contacts are).
  std::vector<ContactImpulse> contact_impulses;
  std::vector<JointImpulse> joint_impulses;  // one per Model::joints entry
  int contacts_max = 0;          // most contact points pushing in one substep so far
  // The substeps of the last timestep when the scene has deformable bodies (0: none yet, or
  // a rigid scene, whose count never changes): see World::Step.
  int substeps_last = 0;
  // Empty while the simulation is sound; else why it stopped (World::failure()).
  std::string failure;
  // The scripts (Model::scripts; all empty without): per script its state and the time it
  // entered it; per watched pair (CompiledModel::watched_pairs) whether they touched in the
  // last timestep; per path_dist event since when path_dist has been above its threshold
  // (-1: it is not); per joint, broken by a script.
  std::vector<int> script_state;
  std::vector<double> script_entered;
  std::vector<char> pairs_touching;
  std::vector<double> above_since;
  std::vector<char> joints_broken;
};

class World {
 public:
  // The state at t = 0, as the Model says, with the guidance of the first timestep done.
  explicit World(const Model& model);
  // A World that continues from `state`, a State of a World of the same Model (made by a
  // run of it or read back by DecodeState, which checks it fits): it goes on exactly as the
  // World the state was taken from.
  World(const Model& model, State state);

  const Model& model() const { return compiled_.model; }
  const CompiledModel& compiled() const { return compiled_; }
  const State& state() const { return state_; }
  const RigidInfo& info(size_t body) const { return compiled_.info[body]; }
  // The translation path of body i, or null if it has no translation actuator.
  const CardinalSpline* path(size_t i) const {
    return compiled_.paths[i] ? &*compiled_.paths[i] : nullptr;
  }
  double SubstepLength() const { return compiled_.h; }
  // The substeps of the last (or, before the first Step, the next) timestep: the scene's
  // count, raised for a stiff impact of deformable bodies (FleshContacts::ChooseSubsteps).
  int substeps() const { return n_; }
  // Timesteps whose deformable impacts wanted more than FleshContacts::kMaxSubsteps substeps
  // (their flesh was made softer for them, FleshPair::stiffness_scale). Counted since this
  // World was made.
  std::int64_t substeps_capped() const { return substeps_capped_; }

  // World position of body `i`'s frame origin (the CSV's p*): x - R com_local.
  Vec3 OriginPosition(size_t i) const;
  Vec3 OriginPosition(size_t i, const BodyState& s) const;
  // The world angular momentum of body i about its centre of mass: R J R^T w.
  Vec3 AngularMomentum(size_t i) const;
  double KineticEnergy(size_t i) const;

  // Called after every physics substep with the bodies and time before it, and the state
  // after it.
  using SubstepObserver = std::function<void(const std::vector<BodyState>& before,
                                             double time_before, const State& after)>;

  // One control timestep dt = model.timestep, made of model.substeps physics substeps.
  void Step(const SubstepObserver& observer = nullptr);

  // Joint j's anchor separation (m) and, for a hinge, its angle (rad), at the current state.
  double JointAnchorSeparation(size_t j) const;
  double JointHingeAngle(size_t j) const;

  // Empty while the simulation is sound; else why it stopped, e.g. "body 'ball' became
  // non-finite at t = 1.24 s" (see CheckHealth). Step() does nothing once it is set; the
  // state is then the broken one, for no further use.
  const std::string& failure() const { return state_.failure; }
  bool failed() const { return !state_.failure.empty(); }
  // Body i was pushed by a contact (a normal impulse of the contact solver) or pressed flesh
  // at some substep of the last timestep; false before the first (the report's contact
  // events, GuideSample::in_contact). Read only: nothing in the step depends on it.
  bool in_contact(size_t i) const { return in_contact_[i] != 0; }
  // Time constant of the sensor's smoothing of external actions (unit: s); see World::Sense.
  static constexpr double kSensorTime = 0.1;
  // Bounds past which a body's motion is taken for a blow-up (unit: m/s, rad/s).
  static constexpr double kMaxSpeed = 1e6;
  static constexpr double kMaxAngularSpeed = 1e6;
  // The most a body may turn in one substep (unit: rad): |w| h <= kMaxRotation, applied
  // where velocities are integrated (ApplyForces, Integrate). It is Box2D v3's
  // B2_MAX_ROTATION (0.25 pi per substep; Jolt's max angular velocity is the same idea):
  // the contact solver takes a contact's lever arm as fixed over a substep and its velocity
  // as linear in time, which says nothing about a point that turns by radians in one
  // substep. At the default 2 ms substep the bound is 392.7 rad/s (22 500 degrees/s, 3750
  // rpm). Spin above it is taken off once, at the first substep: that energy is lost.
  static constexpr double kMaxRotation = 0.25 * kPi;
  // A substep over which the fastest rate the body's angular momentum allows, |L| / J_min,
  // would turn it by more than kMaxRotation has its free-rotation splitting cut into pieces
  // of at most this (unit: rad), at most kMaxSplitPieces of them. See IntegrateAngular.
  static constexpr double kSplitRotation = 0.3;
  // The speed up to which nothing passes through a static wall (unit: m/s): the scene
  // format's limit on a speed (limits::kMaxSpeed). docs/physics.md, "At the limits".
  static constexpr double kMaxNoTunnelSpeed = limits::kMaxSpeed;
  static constexpr int kMaxSplitPieces = 512;

  // The contacts found at the start of the last timestep (world points and normals): found
  // again from the poses every timestep, so not state (empty in a World made from a State
  // until its first Step).
  const std::vector<Contact>& contacts() const { return contacts_; }
  // The pairs of the last timestep whose flesh might touch, each with the pressure patch of
  // its last substep (see sim/flesh_contacts.h).
  const std::vector<FleshPair>& flesh_pairs() const { return flesh_.pairs(); }

  // What every pair in contact did during the last timestep, one entry per body pair that
  // touched in any of its substeps (simulate --contacts-csv): kind rigid (the contact
  // solver's impulses), deformable (the pressure on S) or core (a deformable pair whose cores
  // pushed as rigid bodies too, in some substep). The force and torque are the timestep's
  // means (the substeps' impulses summed, over dt), so force x dt is the pair's impulse; the
  // depths are the largest of the substeps, and the area, centre of pressure and normal those
  // of the substep of the largest depth (rigid: of the largest normal force).
  struct ContactReport {
    enum class Kind { kRigid, kDeformable, kCore };
    int body_a = -1, body_b = -1;  // body_a < body_b
    Kind kind = Kind::kRigid;
    Vec3 force{0, 0, 0};           // on body_a (unit: N)
    Vec3 torque{0, 0, 0};          // on body_a about its centre of mass (unit: N m)
    double depth_a = 0, depth_b = 0;  // compressions (unit: m); rigid: the overlap, on both
    double area = 0;               // of S (unit: m^2); 0 for rigid contacts
    Vec3 centre_of_pressure{0, 0, 0};  // world (unit: m)
    Vec3 normal{0, 1, 0};          // unit, into body_a
  };
  void ContactReports(std::vector<ContactReport>* out) const;
  // Whether the steps gather the reports (on by default; off, ContactReports gives none and
  // the physics is the same, bit for bit: a run that writes no contacts CSV saves 5% of a
  // pile's step).
  void SetContactReports(bool on) { reports_on_ = on; }

  // The deformed surfaces of the deformable bodies at `poses` (a frame between the substeps
  // of the last timestep), in body order, for the bodies touching something; the others show
  // their rest mesh (FleshInfo::display).
  void FleshMeshes(const std::vector<BodyPose>& poses, std::vector<BodyMesh>* out);

  // The per-contact stiffness seam: when set, every contact found gets the softness this
  // returns (its spring's hertz and damping ratio) instead of the rigid default, e.g. the
  // contacts of a deformable body. Configuration, like the Model: not state.
  using ContactSoftnessFn = std::function<ContactSoftness(const Contact&)>;
  void SetContactSoftness(ContactSoftnessFn fn) { softness_fn_ = std::move(fn); }

  // The script transitions of the last Step (or, before the first, of the scripts' start at
  // t = 0), in the order they fired: a script's chain in one timestep, scripts in file order.
  const std::vector<ScriptLogEntry>& script_log() const { return script_log_; }
  // "t = 1.24 s: script relay: wait -> run (contact striker ball_b)".
  std::string DescribeTransition(const ScriptLogEntry& e) const;

  // The path body i's translation target is on now (its keys, or a script's set_path), or
  // null without a translation actuator; rotation likewise.
  const CardinalSpline* CurrentPath(size_t i) const;
  const QuatSpline* CurrentRotationPath(size_t i) const;

  // Times the phases of every following Step into *profile (null: no timing, the default).
  void SetProfile(StepProfile* profile) { profile_ = profile; }

 private:
  // The paper's Figure 2, one function per phase (see Step).
  void Guide(bool start);
  void Sense(size_t i);
  void Target(size_t i);
  void Actuate(size_t i, int substeps);
  void DetectContacts();
  void Substep(int k);
  void ApplyForces();
  void SolveConstraints(bool use_bias, bool friction);
  void Integrate(bool constrained);
  void SpawnBodies();
  bool CheckHealth();
  // Synchronisation (docs/guidance.md): the sync groups' limit on the targets of this
  // timestep, and the scripts' events and actions at the timestep boundary.
  void ApplySyncGroups();
  void EvaluateTranslationTarget(size_t i, const Vec3& x, bool nearest = true);
  bool RotationFollowsTranslation(size_t i) const;
  void FollowTranslation(size_t i, double floor);
  void EvaluateRotationTarget(size_t i);
  void RunScripts();
  bool EventHolds(size_t script, const ScriptTransition& t, int slot) const;
  void RunAction(const ScriptAction& a);
  void UpdateScriptMemory();
  void MarkWatchedPairs();
  void InitScripts();

  Vec3 GuidedPosition(size_t i) const;
  Mat3 WorldInertia(size_t i) const;
  void IntegrateAngular(size_t i, SolverBody& b) const;
  void ClampSpin(SolverBody& b) const;
  void LoadSolverBodies();
  void UpdateInverseInertia(size_t i);
  void StoreSolverBodies();
  void Init();

  CompiledModel compiled_;
  State state_;
  // Scratch, rebuilt from the state every timestep or substep; never carries anything over.
  std::vector<CollisionPose> poses_;
  ContactQuery query_;
  std::vector<double> motion_margins_;  // per body: the query's margin less any flesh (m)
  std::vector<Vec3> accelerations_;     // per body: gravity + actuator force / m (m/s^2)
  // The contact reports of this timestep so far (AccumulateContactReports): force and torque
  // hold the impulses summed over its substeps until the timestep ends.
  bool reports_on_ = true;
  std::vector<ContactReport> step_reports_;
  std::vector<double> step_report_peak_;  // per step_reports_ entry: its peak substep's key
  std::vector<ContactReport> substep_reports_, merged_reports_;  // scratch
  std::vector<double> merged_peak_;
  void SubstepContactReports(std::vector<ContactReport>* out) const;
  void AccumulateContactReports();
  void AccumulateShiftImpulses(double dh);
  void MergeContactReports(double h);
  std::vector<Contact> contacts_;
  ContactSolver solver_;
  std::vector<SolverBody> solver_bodies_;
  std::vector<char> touching_;   // per body: touched another body in the last timestep
  // Per body: the normals (into it) of its supports in the last timestep, contacts with an
  // immovable body that pushed it (see Sense).
  std::vector<std::vector<Vec3>> supports_;
  std::vector<char> in_contact_; // per body: pushed by a contact during the last timestep
  std::vector<BodyState> before_;  // the bodies before the substep, for the observer
  std::vector<ContactSoftness> softness_;  // per contact, when softness_fn_ is set
  ContactSoftnessFn softness_fn_;
  FleshContacts flesh_;          // the deformable pairs of the timestep
  int n_ = 1;                    // this timestep's substeps
  double h_ = 0;                 // this timestep's substep length dt / n_ (unit: s)
  std::int64_t substeps_capped_ = 0;
  std::vector<std::vector<SurfacePiece>> frame_pieces_;  // scratch of FleshMeshes
  std::vector<deform::Partner> frame_partners_;
  std::vector<double> group_prev_;  // scratch: the members' target parameters before Target
  std::vector<char> pair_now_;   // scratch: watched pairs pushed in this timestep
  std::vector<char> retarget_;   // scratch: bodies a script action changed at this boundary
  std::vector<ScriptLogEntry> script_log_;
  StepProfile* profile_ = nullptr;
  bool started_ = false;         // Step has checked the state it started from (CheckHealth)
};

}  // namespace guidesim
