#include "sim/world.h"

#include <Eigen/Eigenvalues>

#include "control/actuator.h"
#include "control/target.h"
#include "math/path_frame.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <utility>

namespace guidesim {
namespace {

// A body is settled at the end of its path within this fraction of its basic distance (or
// angle) from the last key; see World::Sense.
constexpr double kSettledFraction = 0.1;
// Collision detection's budget of candidate pairs per shape (see ContactQuery): real piles
// have about 10; more means bodies placed inside each other.
constexpr size_t kPairsPerShape = 64;
// A contact point closer than this touches (unit: m); farther ones are speculative.
constexpr double kTouching = 1e-3;

}  // namespace

World::World(const Model& model) : compiled_(model), flesh_(compiled_) {
  state_.bodies.reserve(model.bodies.size());
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& body = model.bodies[i];
    const RigidInfo& info = compiled_.info[i];
    BodyState s;
    s.q = body.rotation.normalized();
    s.x = body.position + s.q * info.com_local;
    if (!body.is_static) {
      // The file's velocity is the centre of mass's, as in the CSV.
      s.v = body.velocity;
      s.w = body.angular_velocity;
    }
    s.active = body.spawn_time <= 0 && !body.spawn_by_script;
    state_.bodies.push_back(s);
  }
  state_.guidance.resize(model.bodies.size());
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    state_.guidance[i].has_translation = compiled_.paths[i].has_value();
    state_.guidance[i].has_rotation = compiled_.rotation_paths[i].has_value();
    ResetControls(model.bodies[i], &state_.guidance[i]);
  }
  state_.joint_impulses.resize(model.joints.size());
  Init();
  Guide(/*start=*/true);  // the actuator forces of the first timestep; the scripts start
}

void ResetControls(const Body& body, GuidanceState* g) {
  if (body.translation) {
    g->translation_on = body.translation->enabled;
    g->max_force = body.translation->max_force;
    g->basic_distance = body.translation->basic_distance;
  }
  if (body.rotation_actuator) {
    g->rotation_on = body.rotation_actuator->enabled;
    g->max_torque = body.rotation_actuator->max_torque;
    g->basic_angle = body.rotation_actuator->basic_angle;
  }
  g->path_slot = g->rotation_path_slot = -1;
}

World::World(const Model& model, State state)
    : compiled_(model), state_(std::move(state)), flesh_(compiled_) {
  Init();
}

void World::Init() {
  const size_t n = compiled_.model.bodies.size();
  poses_.resize(n);
  touching_.assign(n, 0);
  supports_.assign(n, {});
  in_contact_.assign(n, 0);
  query_.margins.resize(n);
  motion_margins_.resize(n);
  query_.pairs_per_shape = kPairsPerShape;
  query_.active.resize(n);
  solver_bodies_.resize(n);
  n_ = compiled_.model.substeps;
  h_ = compiled_.h;
  pair_now_.assign(compiled_.watched_pairs.size(), 0);
  // The pairs of the joints a script broke collide again.
  query_.restored.clear();
  for (size_t j = 0; j < state_.joints_broken.size(); ++j) {
    if (!state_.joints_broken[j]) continue;
    const std::array<int, 2>& b = compiled_.model.joints[j].bodies;
    query_.restored.push_back({std::min(b[0], b[1]), std::max(b[0], b[1])});
  }
}

const CardinalSpline* World::CurrentPath(size_t i) const {
  if (!compiled_.paths[i]) return nullptr;
  const int slot = state_.guidance[i].path_slot;
  return slot < 0 ? &*compiled_.paths[i] : &compiled_.script_paths[static_cast<size_t>(slot)];
}

const QuatSpline* World::CurrentRotationPath(size_t i) const {
  if (!compiled_.rotation_paths[i]) return nullptr;
  const int slot = state_.guidance[i].rotation_path_slot;
  return slot < 0 ? &*compiled_.rotation_paths[i]
                  : &compiled_.script_rotation_paths[static_cast<size_t>(slot)];
}

namespace {
// The poses of `state` as solver bodies (positions and orientations only).
std::vector<SolverBody> Poses(const State& state) {
  std::vector<SolverBody> bodies(state.bodies.size());
  for (size_t i = 0; i < bodies.size(); ++i) {
    bodies[i].x = state.bodies[i].x;
    bodies[i].q = state.bodies[i].q;
  }
  return bodies;
}
}  // namespace

double World::JointAnchorSeparation(size_t j) const {
  return compiled_.joints.AnchorSeparation(Poses(state_), j);
}

double World::JointHingeAngle(size_t j) const {
  return compiled_.joints.HingeAngle(Poses(state_), j);
}

Vec3 World::OriginPosition(size_t i, const BodyState& s) const {
  return s.x - s.q * compiled_.info[i].com_local;
}

Vec3 World::OriginPosition(size_t i) const { return OriginPosition(i, state_.bodies[i]); }

Vec3 World::AngularMomentum(size_t i) const {
  const BodyState& s = state_.bodies[i];
  const Mat3 R = s.q.toRotationMatrix();
  return R * compiled_.info[i].inertia_body * R.transpose() * s.w;
}

double World::KineticEnergy(size_t i) const {
  const BodyState& s = state_.bodies[i];
  return 0.5 * compiled_.info[i].mass * s.v.squaredNorm() + 0.5 * s.w.dot(AngularMomentum(i));
}

// The paper's animation step (Figure 2). The guidance (sense, target, actuate: Guide) has
// set this timestep's actuator forces and torques at the end of the previous one. Then:
//   detect     the contacts, once per timestep, speculative (DetectContacts);
//   simulate   `substeps` substeps of h = dt / substeps (Substep: apply the forces, solve
//              the contacts and joints, integrate, relax, restitution), each checked by the
//              guard (CheckHealth);
//   guide      sense (eqs 8, 9), target (section 3) and actuate (eqs 3, 6, 7) for the next
//              timestep (Guide).
void World::Step(const SubstepObserver& observer) {
  if (failed()) return;  // a world that blew up stays where it stopped
  // A state the World did not make itself (built by hand, or restored from a checkpoint) is
  // checked before its first step too.
  if (!started_ && !CheckHealth()) return;
  started_ = true;
  std::fill(in_contact_.begin(), in_contact_.end(), 0);
  step_reports_.clear();
  step_report_peak_.clear();
  script_log_.clear();
  std::fill(pair_now_.begin(), pair_now_.end(), 0);
  DetectContacts();
  if (failed()) return;
  // A new substep length h' (a deformable impact's, DetectContacts): symplectic Euler keeps
  // its velocities half a kick behind the positions, v = v_true - (h/2) a, so they are moved
  // to the new length's, v += (h - h')/2 a, with the gravity and the flesh's pressure at the
  // timestep start. Without it, its shadow energy, H + (h/2m) p.F, would jump by that much at
  // every change in mid-contact: several percent of a bounce's energy.
  const int n_last = state_.substeps_last > 0 ? state_.substeps_last : compiled_.model.substeps;
  if (n_ != n_last) {
    const double dh = 0.5 * (compiled_.model.timestep / n_last - h_);
    LoadSolverBodies();
    for (SolverBody& b : solver_bodies_) {
      if (b.inv_mass > 0) b.v += dh * compiled_.model.gravity;
    }
    flesh_.Impulse(&solver_bodies_, dh);
    if (reports_on_) AccumulateShiftImpulses(dh);
    StoreSolverBodies();
  }
  // The actuator forces of the state are for the scene's substep count (Guide); a timestep
  // that takes more for a deformable impact gets its forces from the same law for the count
  // it uses (the law's (n + 1) / 2n factor, eqs 3, 6, 7), from its corrected velocities.
  if (n_ != compiled_.model.substeps || n_ != n_last) {
    for (size_t i = 0; i < state_.guidance.size(); ++i) {
      const GuidanceState& g = state_.guidance[i];
      if ((g.has_translation || g.has_rotation) && state_.bodies[i].active) Actuate(i, n_);
    }
  }
  for (int k = 0; k < n_; ++k) {
    if (observer) {
      before_ = state_.bodies;
      const double time_before = state_.time;
      Substep(k);
      if (!CheckHealth()) return;  // the observer never sees a broken state
      observer(before_, time_before, state_);
    } else {
      Substep(k);
      if (!CheckHealth()) return;
    }
  }
  solver_.SaveImpulses(&state_.contact_impulses);  // they warm-start the next timestep
  ++state_.step;
  state_.substeps_last = compiled_.has_flesh ? n_ : 0;
  {
    PhaseTimer timer(profile_, Phase::kGuide);
    Guide(/*start=*/false);  // sense, target, scripts and actuate for the next timestep
  }
  if (profile_) ++profile_->steps;
}

// The guard at the step boundary (MuJoCo's mj_checkPos habit): a non-finite pose or velocity,
// or a speed past kMaxSpeed / kMaxAngularSpeed, is a simulation that blew up. The failure
// names the first such body and the time. The broken state is never handed to an observer,
// and Step() does nothing more.
bool World::CheckHealth() {
  for (size_t i = 0; i < state_.bodies.size(); ++i) {
    const BodyState& b = state_.bodies[i];
    if (compiled_.info[i].is_static || !b.active) continue;
    const bool finite = b.x.allFinite() && b.q.coeffs().allFinite() && b.v.allFinite() &&
                        b.w.allFinite();
    const double speed = finite ? b.v.norm() : 0.0, spin = finite ? b.w.norm() : 0.0;
    if (finite && speed <= kMaxSpeed && spin <= kMaxAngularSpeed) continue;
    char when[64];
    std::snprintf(when, sizeof when, " at t = %.6g s", state_.time);
    const std::string who = "body '" + compiled_.model.bodies[i].name + "'";
    if (!finite) {
      state_.failure = who + " became non-finite" + when;
    } else {
      char what[160];
      std::snprintf(what, sizeof what, " (%.7g m/s, %.7g rad/s): past the limit of %.0f m/s or "
                    "%.0f rad/s, the simulation blew up", speed, spin, kMaxSpeed, kMaxAngularSpeed);
      state_.failure = who + " moved too fast" + when + what;
    }
    return false;
  }
  return true;
}

// The guidance of the paper's Figure 2, for every active guided body, at the start of a
// timestep: sense (eqs 8, 9), target (section 3), actuate (eqs 3, 6, 7). Between the targets
// and the actuators, the scripts see this boundary's targets and path distances, and the
// bodies their actions change get their targets again; then the sync groups hold their
// members' targets (docs/guidance.md, "Synchronisation").
void World::Guide(bool start) {
  // Bodies that touched another body during the last timestep (see Sense).
  std::fill(touching_.begin(), touching_.end(), 0);
  for (const Contact& c : contacts_) {
    if (c.separation > kTouching) continue;
    touching_[static_cast<size_t>(c.body_a)] = 1;
    touching_[static_cast<size_t>(c.body_b)] = 1;
  }
  for (const FleshPair& p : flesh_.pairs()) {  // flesh contacts: cores apart, flesh pressed
    if (!p.patch.touching) continue;
    touching_[static_cast<size_t>(p.a)] = 1;
    touching_[static_cast<size_t>(p.b)] = 1;
  }
  // The supports of the last timestep (see Sense): contacts of its last substep with an
  // immovable body (static, or of no inverse mass) that pushed, in the solver's order.
  for (std::vector<Vec3>& s : supports_) s.clear();
  auto immovable = [&](int j) {
    const RigidInfo& info = compiled_.info[static_cast<size_t>(j)];
    return info.is_static || info.inv_mass == 0;
  };
  for (const SolverContact& c : solver_.contacts()) {
    if (!(c.lambda_n > 0)) continue;
    if (immovable(c.a)) supports_[static_cast<size_t>(c.b)].push_back(c.n);  // n: from a into b
    if (immovable(c.b)) supports_[static_cast<size_t>(c.a)].push_back(-c.n);
  }
  // Every body's own targets first, then the sync groups' limit on them, then the actuators
  // (a body's guidance reads no other body's, so this order gives what one pass would).
  const bool groups = !compiled_.model.sync_groups.empty();
  if (groups) {
    group_prev_.resize(2 * state_.guidance.size());
    for (size_t i = 0; i < state_.guidance.size(); ++i) {
      group_prev_[2 * i] = state_.guidance[i].target_u;
      group_prev_[2 * i + 1] = state_.guidance[i].target_ru;
    }
  }
  for (size_t i = 0; i < state_.guidance.size(); ++i) {
    GuidanceState& g = state_.guidance[i];
    if (!(g.has_translation || g.has_rotation) || !state_.bodies[i].active) continue;
    Sense(i);
    Target(i);
  }
  if (!compiled_.model.scripts.empty()) {
    retarget_.assign(state_.guidance.size(), 0);
    if (start) {
      InitScripts();  // the initial states, entered at t = 0 (and what follows from them)
    } else {
      RunScripts();
    }
    for (size_t i = 0; i < retarget_.size(); ++i) {
      const GuidanceState& g = state_.guidance[i];
      if (!retarget_[i] || !(g.has_translation || g.has_rotation) || !state_.bodies[i].active) {
        continue;
      }
      Target(i);  // from where its target is now, with what the action changed
    }
  }
  if (groups) ApplySyncGroups();
  for (size_t i = 0; i < state_.guidance.size(); ++i) {
    GuidanceState& g = state_.guidance[i];
    if (!(g.has_translation || g.has_rotation) || !state_.bodies[i].active) continue;
    Actuate(i, compiled_.model.substeps);
  }
}

// The guided point: the centre of mass less its offset from the body frame origin, turned
// by the orientation the body is meant to have (its rotation target, or its orientation in
// the file when it has no rotation actuator). It is the frame origin whenever the body has
// that orientation, and it moves exactly with the centre of mass, where the actuator force
// acts (the paper's eqs 1-3 are about the centre of mass). Guiding the frame origin instead
// would make a body whose origin is off its centre of mass chase the origin's swing about
// the centre with its force, and read that swing as an external action: once spinning after
// a hit, it would never regain its path.
Vec3 World::GuidedPosition(size_t i) const {
  const GuidanceState& g = state_.guidance[i];
  const Quat& reference = g.has_rotation ? g.target_q : compiled_.model.bodies[i].rotation;
  return state_.bodies[i].x - reference * compiled_.info[i].com_local;
}

Mat3 World::WorldInertia(size_t i) const {
  const Mat3 R = state_.bodies[i].q.toRotationMatrix();
  return R * compiled_.info[i].inertia_body * R.transpose();
}

// Sensor (section 4.2): the gap between the pose the body predicted for itself and the pose
// it has is the external action of the last timestep (eqs 8, 9). The estimate is smoothed by
// an exponential average of time constant kSensorTime: a lasting action (gravity, a steady
// push, a resting contact) is learned within a few tenths of a second and cancelled, while a
// sudden one (a collision, one or two timesteps long) barely enters it, so it still deflects
// the body, as the paper intends. Without the smoothing, the step after a collision would
// push back with the whole collision force and cancel the deflection.
//
// Resting on a support at the end of its path (settled: the target has stopped at the last
// key, the body is within a tenth of the basic distance of it and touches another body), the
// sensor holds what it has learned. A support under a body that has arrived (a table under
// its last key) reacts to the actuator itself:
// the estimate of that reaction is the opposite of the actuator's own force, so learning it
// feeds the force back into itself, and any small pull of the law towards a key the support
// keeps out of reach (micrometres) winds the force up step after step: the body would slowly
// "learn" its support and lift its own weight off it (24 N of a 29 N weight after 60 s). The
// paper's sensor is meant for the actions of the world on a moving body; at the end of the
// path there is nothing left to follow, so the actuator keeps the compensation it arrived
// with. A body hovering at its last key touches nothing and goes on learning (gravity, a
// steady wind); knocked away from the end, or lifted off its support, a body learns again.
//
// On a support, on the way too (SenseExternalForce, control/actuator.h): a contact with an
// immovable body that pushed the body in the last timestep. Along the support's normal the
// body does not move, so the reading there is the opposite of the actuator's own force, and
// learning it winds the force up against the support the same way, at every step of the
// travel (a 5 kg box guided 40 s along a floor at its resting height ended with 41 N of its
// 49 N weight on its actuator; 1 mm lower, the saturated actuator pressed it into the floor
// with 120 N). So the sensor learns only in the directions its supports leave free (the
// friction and the slope's pull along a floor), and what the supports balance of what it has
// learned (a weight learned in the air, on landing) is theirs: it is not compensated. The
// end-of-path hold above is the same rule at rest, in every direction (there, static
// friction answers the actuator along the floor too).
void World::Sense(size_t i) {
  GuidanceState& g = state_.guidance[i];
  if (!g.predicted) return;
  const double dt = compiled_.model.timestep;
  const int n = n_;  // the substeps of the timestep the prediction was made for
  const double beta = dt / (kSensorTime + dt);
  if (g.has_translation && !g.translation_settled) {
    const Vec3 raw = EstimateExternalForce(compiled_.info[i].mass, state_.bodies[i].x, g.predicted_x, dt, n);
    g.external_force = SenseExternalForce(g.external_force, raw, beta, supports_[i]);  // eq 8
  }
  if (g.has_rotation && !g.rotation_settled) {
    const Vec3 raw =
        EstimateExternalTorque(WorldInertia(i), state_.bodies[i].q, g.predicted_q, dt, n);
    g.external_torque += beta * (raw - g.external_torque);
  }
}

// Targets (section 3): each moves forward along its path to stay at the basic distance
// (angle) from the body, and waits while the body is farther. The rotation target comes first:
// the translation target is measured from the guided point, which depends on it. A rotation in
// step with its translation (sync: translation, face_path) comes after it instead, so that it
// follows the translation target of this timestep (FollowTranslation). A disabled actuator's
// target waits where it is (docs/guidance.md, "Scripts").
void World::Target(size_t i) {
  GuidanceState& g = state_.guidance[i];
  const Body& body = compiled_.model.bodies[i];
  const bool follows = RotationFollowsTranslation(i);
  if (g.has_rotation && !follows) {
    const RotationActuator& ra = *body.rotation_actuator;
    const QuatSpline& path = *CurrentRotationPath(i);
    const Quat frame = ra.relative_to_index >= 0
                           ? state_.bodies[static_cast<size_t>(ra.relative_to_index)].q
                           : Quat::Identity();
    const Quat& q = state_.bodies[i].q;
    if (!g.rotation_on) {
      // Disabled: the target stays.
    } else {
      // render --compare timed: the clock's target, which never waits (control/target.h).
      g.target_ru = ra.timed_arrival
                        ? TimedRotationParam(path, state_.time, body.spawn_time, *ra.timed_arrival)
                        : AdvanceRotationTarget(path, g.target_ru, frame, q, g.basic_angle).u;
    }
    EvaluateRotationTarget(i);
  }
  if (g.has_translation) {
    const TranslationActuator& ta = *body.translation;
    const CardinalSpline& path = *CurrentPath(i);
    const Vec3 x = GuidedPosition(i);
    if (g.translation_on) {
      g.target_u = ta.timed_arrival
                       ? TimedTranslationParam(path, state_.time, body.spawn_time, *ta.timed_arrival)
                       : AdvanceTranslationTarget(path, g.target_u, x, g.basic_distance).u;
    }
    EvaluateTranslationTarget(i, x);
  }
  if (follows) FollowTranslation(i, g.target_ru);
}

bool World::RotationFollowsTranslation(size_t i) const {
  const GuidanceState& g = state_.guidance[i];
  if (!g.has_rotation || !g.has_translation) return false;
  const RotationActuator& ra = *compiled_.model.bodies[i].rotation_actuator;
  return ra.face_path || ra.sync == RotationSync::kTranslation;
}

// sync: translation (docs/guidance.md, "Synchronisation"): key i belongs to translation key i,
// so the rotation parameter follows the translation target's of this timestep (face_path
// takes it as it is: its orientation is the path's at the translation target). It still waits
// while the body's orientation lags more than the basic angle behind, and never goes back
// below `floor` (where it was before this timestep). The timed drive follows the timed
// translation target alone. The translation target was found from the guided point of the
// previous rotation target (a body whose centre of mass is on its frame origin has no such
// dependence); its distance to the path is measured again from the guided point of the new one.
void World::FollowTranslation(size_t i, double floor) {
  GuidanceState& g = state_.guidance[i];
  const Body& body = compiled_.model.bodies[i];
  const RotationActuator& ra = *body.rotation_actuator;
  if (g.rotation_on && ra.face_path) {
    // face_path: the orientation heading along the translation path at this timestep's
    // translation target (math/path_frame.h).
    g.target_ru = std::max(floor, g.target_u);
  } else if (g.rotation_on) {
    const Quat frame = ra.relative_to_index >= 0
                           ? state_.bodies[static_cast<size_t>(ra.relative_to_index)].q
                           : Quat::Identity();
    const double own =
        ra.timed_arrival ? g.target_u
                         : AdvanceRotationTarget(*CurrentRotationPath(i), floor, frame,
                                                 state_.bodies[i].q, g.basic_angle).u;
    g.target_ru = std::max(floor, std::min(own, g.target_u));
  }
  EvaluateRotationTarget(i);
  EvaluateTranslationTarget(i, GuidedPosition(i));
}

// The rotation target's orientation at its parameter target_ru, its error and settling.
void World::EvaluateRotationTarget(size_t i) {
  GuidanceState& g = state_.guidance[i];
  const Body& body = compiled_.model.bodies[i];
  const RotationActuator& ra = *body.rotation_actuator;
  const QuatSpline& path = *CurrentRotationPath(i);
  const Quat& q = state_.bodies[i].q;
  if (ra.face_path) {
    const double gn = compiled_.model.gravity.norm();
    const Vec3 world_up = gn > 0 ? Vec3(-compiled_.model.gravity / gn) : Vec3::UnitY();
    const double dt = compiled_.model.timestep;
    // The previous target lends its heading where the path stops (its first step: the body).
    const Quat previous = state_.step == 0 && g.target_ru == 0 ? q : g.target_q;
    g.target_q = PathFrameOrientation(*CurrentPath(i), g.target_ru, ra.face_path->forward,
                                      ra.face_path->up, world_up, ra.face_path->bank,
                                      body.translation->alpha * g.basic_distance / dt,
                                      gn > 0 ? gn : kStandardGravity, previous);
  } else {
    const Quat frame = ra.relative_to_index >= 0
                           ? state_.bodies[static_cast<size_t>(ra.relative_to_index)].q
                           : Quat::Identity();
    g.target_q = (frame * path.Eval(g.target_ru)).normalized();
  }
  g.rot_err = QuatAngleBetween(q, g.target_q);
  g.rotation_settled = touching_[i] && !path.loop() && g.target_ru >= path.MaxParam() &&
                       g.rot_err < kSettledFraction * g.basic_angle;
}

// The translation target's point at its parameter target_u, the guided point x's distance
// to the path (unless `nearest` is false: the path and x are the ones it was found for), and
// settling.
void World::EvaluateTranslationTarget(size_t i, const Vec3& x, bool nearest) {
  GuidanceState& g = state_.guidance[i];
  const CardinalSpline& path = *CurrentPath(i);
  g.target = path.Eval(g.target_u);
  if (nearest) path.Nearest(x, &g.path_dist);
  g.translation_settled = touching_[i] && !path.loop() && g.target_u >= path.MaxParam() &&
                          (g.target - x).norm() < kSettledFraction * g.basic_distance;
}

// Actuators (section 4): the law's force and torque (eqs 3, 6, 7, matched to the integrator),
// plus the opposite of the sensed external action when `compensate`, clamped to the
// actuator's power (|F| <= max_force, |M| <= max_torque); then the pose they alone would give.
void World::Actuate(size_t i, int n) {
  GuidanceState& g = state_.guidance[i];
  const Body& body = compiled_.model.bodies[i];
  const double dt = compiled_.model.timestep;
  if (g.has_translation) {
    const TranslationActuator& ta = *body.translation;
    const BodyState& b = state_.bodies[i];
    // The force acts at the centre of mass, and moves the guided point with it (eq 3).
    if (g.translation_on) {
      Vec3 f = TranslationLaw(compiled_.info[i].mass, GuidedPosition(i), b.v, g.target, ta.alpha, dt, n);
      if (ta.compensate) f -= g.external_force;
      g.force = ClampNorm(f, g.max_force, &g.force_saturated);
    } else {
      g.force.setZero();  // disabled: nothing, and the sensor goes on learning
      g.force_saturated = false;
    }
    g.predicted_x = PredictPosition(compiled_.info[i].mass, b.x, b.v, g.force, dt, n);
  }
  if (g.has_rotation) {
    const RotationActuator& ra = *body.rotation_actuator;
    const BodyState& b = state_.bodies[i];
    const Mat3 J = WorldInertia(i);
    if (g.rotation_on) {
      Vec3 m = RotationLaw(J, b.q, b.w, g.target_q, ra.alpha, dt, n);
      if (ra.compensate) m -= g.external_torque;
      g.torque = ClampNorm(m, g.max_torque, &g.torque_saturated);
    } else {
      g.torque.setZero();
      g.torque_saturated = false;
    }
    g.predicted_q = PredictOrientation(J, b.q, b.w, g.torque, dt, n);
  }
  g.predicted = true;
}

// Collision detection, once per timestep. Each body's margin covers how far its surface can
// move in the step, so the contacts found are speculative: points still apart within the
// margins become non-penetration constraints that hold as soon as they would cross. This is
// what keeps a fast body from tunnelling through a thin one, with no continuous detection
// (docs/physics.md, "At the limits"). The margin is
//   |v| dt + min(|w| dt, 2) R + |g| dt^2 + 1 cm:
// the linear travel, then the rotation's: a point at r <= R from the centre of mass that
// turns by an angle a moves by the chord 2 r sin(a / 2) <= min(a, 2) r, so however fast the
// body spins, the rotation adds at most its diameter 2 R (before, |w| R dt grew to 153 m for a
// box at 1e6 degrees/s); then the step's gravity drift and 1 cm.
void World::DetectContacts() {
  PhaseTimer timer(profile_, Phase::kDetect);
  const double dt = compiled_.model.timestep;
  const double drift = compiled_.model.gravity.norm() * dt * dt + 0.01;
  for (size_t i = 0; i < state_.bodies.size(); ++i) {
    const BodyState& b = state_.bodies[i];
    poses_[i].position = OriginPosition(i, b);
    poses_[i].rotation = b.q;
    query_.active[i] = b.active ? 1 : 0;
    const double spin = std::min(b.w.norm(), 2.0 / dt);  // |w| dt <= 2
    query_.margins[i] = compiled_.info[i].is_static
                            ? 0.0
                            : (b.v.norm() + spin * compiled_.info[i].bounding_radius) * dt + drift;
    // A deformable body is its core to collision detection: its flesh is part of its margin.
    motion_margins_[i] = query_.margins[i];
    if (compiled_.flesh[i]) query_.margins[i] += compiled_.flesh[i]->flesh.thickness;
  }
  contacts_.clear();
  if (const Status s = compiled_.collision.FindContacts(poses_, query_, &contacts_); !s.ok()) {
    char when[64];
    std::snprintf(when, sizeof when, " at t = %.6g s: ", state_.time);
    state_.failure = std::string("collision detection stopped") + when + s.message();
    return;
  }
  LoadSolverBodies();
  n_ = compiled_.model.substeps;
  if (compiled_.has_flesh) {
    flesh_.Find(contacts_, solver_bodies_, motion_margins_);
    // What the bodies' own forces do over the timestep: they press a contact on, or close a
    // gap within it (a hop that turns over and lands between two timestep boundaries).
    accelerations_.assign(state_.bodies.size(), Vec3::Zero());
    for (size_t i = 0; i < state_.bodies.size(); ++i) {
      if (solver_bodies_[i].inv_mass == 0) continue;
      accelerations_[i] = compiled_.model.gravity;
      const GuidanceState& g = state_.guidance[i];
      if (g.has_translation) accelerations_[i] += solver_bodies_[i].inv_mass * g.force;
    }
    bool capped = false;
    const int last = state_.substeps_last > 0 ? state_.substeps_last : compiled_.model.substeps;
    n_ = flesh_.ChooseSubsteps(solver_bodies_, accelerations_, compiled_.model.substeps, last, dt,
                               &capped);
    if (capped) ++substeps_capped_;
  }
  h_ = n_ == compiled_.model.substeps ? compiled_.h : dt / n_;
  const std::vector<ContactSoftness>* softness = nullptr;
  if (softness_fn_) {
    softness_.clear();
    for (const Contact& c : contacts_) softness_.push_back(softness_fn_(c));
    softness = &softness_;
  }
  const double g = compiled_.model.gravity.norm();
  const Vec3 up = g > 0 ? Vec3(-compiled_.model.gravity / g) : Vec3::Zero();
  solver_.Prepare(contacts_, solver_bodies_, compiled_.friction, compiled_.restitution,
                  state_.contact_impulses, h_, up, softness);
}

// Bodies whose spawn_time has come appear, at the first substep boundary at or after it,
// with the pose and velocity the file gives. A body that appears inside a timestep takes
// part in collision detection from the next timestep on.
void World::SpawnBodies() {
  for (size_t i = 0; i < state_.bodies.size(); ++i) {
    BodyState& b = state_.bodies[i];
    if (!b.active && compiled_.info[i].spawn_time <= state_.time + 1e-9 * compiled_.h) b.active = true;
  }
}

void World::LoadSolverBodies() {
  for (size_t i = 0; i < state_.bodies.size(); ++i) {
    const BodyState& s = state_.bodies[i];
    SolverBody& b = solver_bodies_[i];
    b.x = s.x;
    b.q = s.q;
    b.v = s.v;
    b.w = s.w;
    const RigidInfo& info = compiled_.info[i];
    if (info.is_static || !s.active || info.inv_mass == 0) {
      b.inv_mass = 0;
      b.inv_inertia.setZero();
      continue;
    }
    b.inv_mass = info.inv_mass;
    UpdateInverseInertia(i);
  }
}

// I^-1 in world axes: R_wp diag(1/J) R_wp^T, with R_wp = worldFromPrincipal.
void World::UpdateInverseInertia(size_t i) {
  SolverBody& b = solver_bodies_[i];
  const Mat3 R = (b.q * compiled_.info[i].body_from_principal).toRotationMatrix();
  b.inv_inertia = R * compiled_.info[i].principal_moments.cwiseInverse().asDiagonal() * R.transpose();
}

void World::StoreSolverBodies() {
  for (size_t i = 0; i < state_.bodies.size(); ++i) {
    if (compiled_.info[i].is_static || !state_.bodies[i].active) continue;
    BodyState& s = state_.bodies[i];
    const SolverBody& b = solver_bodies_[i];
    s.x = b.x;
    s.q = b.q;
    s.v = b.v;
    s.w = b.w;
  }
}

// One physics substep (the soft step, see contact_solver.h):
//   forces:    v += h (g + F/m), w += h J^-1 M for every dynamic body (ApplyForces);
//   solve:     warm start, then three sweeps of the joints and the contacts with the bias
//              that corrects their position errors (the "displacement constraints");
//   integrate: the positions and orientations with the solved velocities (exact free
//              rotation, gyroscopic term included);
//   relax:     one sweep of joints and contacts without the bias, then restitution for the
//              impacts of this substep.
// A body without contacts or joints moves exactly as the free integrator says.
void World::Substep(int k) {
  LoadSolverBodies();
  const bool constrained =
      !solver_.contacts().empty() || !compiled_.joints.empty() || !flesh_.empty();
  if (!flesh_.empty()) {
    PhaseTimer timer(profile_, Phase::kSolve);
    flesh_.Kick(&solver_bodies_, h_);  // the pressure at the substep start, explicit
  }
  {
    PhaseTimer timer(profile_, Phase::kIntegrate);
    ApplyForces();
  }
  if (constrained) {
    PhaseTimer timer(profile_, Phase::kSolve);
    if (!compiled_.joints.empty()) {
      compiled_.joints.WarmStart(&solver_bodies_, state_.joint_impulses, state_.joints_broken);
    }
    solver_.WarmStart(&solver_bodies_);
    solver_.Separations(solver_bodies_);
    // The normal rows converge first; friction, bounded by them, in the last sweep.
    const int sweeps = solver_.settings().iterations;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      SolveConstraints(/*use_bias=*/true, /*friction=*/sweep + 1 == sweeps);
    }
  }
  {
    PhaseTimer timer(profile_, Phase::kIntegrate);
    Integrate(constrained);
  }
  if (constrained) {
    PhaseTimer timer(profile_, Phase::kSolve);
    solver_.Separations(solver_bodies_);
    SolveConstraints(/*use_bias=*/false, /*friction=*/true);
    solver_.Restitution(&solver_bodies_);
    state_.contacts_max = std::max(state_.contacts_max, solver_.ActiveCount());
    for (const SolverContact& c : solver_.contacts()) {
      if (c.lambda_n > 0) in_contact_[static_cast<size_t>(c.a)] = in_contact_[static_cast<size_t>(c.b)] = 1;
    }
    for (const FleshPair& p : flesh_.pairs()) {
      if (p.patch.touching) in_contact_[static_cast<size_t>(p.a)] = in_contact_[static_cast<size_t>(p.b)] = 1;
    }
    if (!pair_now_.empty()) MarkWatchedPairs();
    if (reports_on_) AccumulateContactReports();
  }
  StoreSolverBodies();
  ++state_.substep;
  // From the count, never accumulated. Dividing by the substep rate (an exact integer for
  // the usual timesteps) gives the correctly rounded time, so 0.22 s reads "0.22".
  // The count is the timestep's: step n + k + 1 of n substeps per timestep (the total substep
  // count itself when n never changes).
  state_.time = static_cast<double>(state_.step * n_ + k + 1) / (n_ / compiled_.model.timestep);
  SpawnBodies();
}

// Gravity, damping, and the actuator force and torque held over the timestep.
void World::ApplyForces() {
  const double h = h_;
  for (size_t i = 0; i < solver_bodies_.size(); ++i) {
    SolverBody& b = solver_bodies_[i];
    if (b.inv_mass == 0) continue;
    b.v += h * compiled_.model.gravity;
    if (const double d = compiled_.model.bodies[i].damping; d > 0) {
      // Implicit in h, so any damping stays stable: v /= 1 + h d.
      b.v /= 1 + h * d;
      b.w /= 1 + h * d;
    }
    const GuidanceState& g = state_.guidance[i];
    if (g.has_translation) b.v += h * b.inv_mass * g.force;
    if (g.has_rotation) b.w += h * (b.inv_inertia * g.torque);
    ClampSpin(b);
  }
}

// |w| h <= kMaxRotation (Box2D v3 clamps the same way where it integrates velocities). The
// direction is kept; only spin past the bound is taken off. Bodies that turn less are left
// bit for bit alone.
void World::ClampSpin(SolverBody& b) const {
  const double max_w = kMaxRotation / h_;
  const double w2 = b.w.squaredNorm();
  if (w2 > max_w * max_w) b.w *= max_w / std::sqrt(w2);
}

// One sweep of the joints, then the contacts: with the bias that corrects position errors
// (the paper's displacement constraints), or without it (the relax sweep); the friction rows
// (the contacts' and the flesh's) only when `friction`.
void World::SolveConstraints(bool use_bias, bool friction) {
  if (!compiled_.joints.empty()) {
    compiled_.joints.Solve(&solver_bodies_, h_, use_bias, &state_.joint_impulses,
                           state_.joints_broken);
  }
  solver_.Solve(&solver_bodies_, h_, use_bias, friction);
  if (friction && !flesh_.empty()) flesh_.SolveFriction(&solver_bodies_);
}

// Positions and orientations from the solved velocities over h (and, when constraints are
// solved after it, the bodies' world inverse inertia at their new orientations).
void World::Integrate(bool constrained) {
  for (size_t i = 0; i < solver_bodies_.size(); ++i) {
    SolverBody& b = solver_bodies_[i];
    if (b.inv_mass == 0) continue;
    b.x += h_ * b.v;
    ClampSpin(b);  // again: the solver's impulses may have spun the body past the bound
    IntegrateAngular(i, b);
    if (constrained) UpdateInverseInertia(i);
  }
}

// Torque-free rotation over h, gyroscopic term included. Isotropic bodies rotate about their
// fixed angular velocity exactly. Other bodies use the symmetric splitting of the free rigid
// body (McLachlan 1993; Touma & Wisdom 1994): the kinetic energy sum_i L_i^2 / (2 J_i) is split
// into its three principal terms, each of which is an exact rotation about one principal axis,
// composed as 1(h/2) 2(h/2) 3(h) 2(h/2) 1(h/2). Every sub-flow keeps the world angular momentum
// exactly, and the energy error stays bounded at O(h^2) with no drift -- while each sub-flow
// turns the body little. A sub-flow about axis i turns it by L_i / J_i tau, and L_i can reach
// |L| (the flows trade momentum between the axes). So when (|L| / J_min) h > kMaxRotation the
// step is cut into m equal pieces with (|L| / J_min) h / m <= kSplitRotation. Uncut, a box of
// 1 x 0.5 x 0.25 m turning 3.5 rad per substep (1e5 degrees/s at 2 ms) swung between 0.82 and
// 3.2 times its energy; cut, 200 random box shapes at the kMaxRotation clamp kept it within
// 0.7 % (docs/physics.md, "At the limits"). Slower bodies (all those of the shipped scenes)
// take one piece: the step as before, bit for bit.
void World::IntegrateAngular(size_t i, SolverBody& b) const {
  const RigidInfo& info = compiled_.info[i];
  if (info.isotropic) {
    b.q = (QuatFromRotationVector(b.w * h_) * b.q).normalized();
    return;
  }
  Quat world_from_principal = b.q * info.body_from_principal;
  const Vec3& J = info.principal_moments;
  Vec3 L = J.cwiseProduct(world_from_principal.conjugate() * b.w);  // principal frame
  auto rotate_about = [&](int axis, double tau) {
    const double angle = L[axis] / J[axis] * tau;
    const Quat r(Eigen::AngleAxisd(angle, Vec3::Unit(axis)));
    world_from_principal = world_from_principal * r;
    L = r.conjugate() * L;
  };
  const double fastest = L.norm() / J.minCoeff() * h_;  // rad over the substep, at most
  const double want = std::ceil(fastest / kSplitRotation);  // (false for NaN: one piece)
  const int pieces = fastest > kMaxRotation && want > 1
                         ? static_cast<int>(std::min<double>(kMaxSplitPieces, want))
                         : 1;
  const double tau = h_ / pieces;
  for (int k = 0; k < pieces; ++k) {
    rotate_about(0, 0.5 * tau);
    rotate_about(1, 0.5 * tau);
    rotate_about(2, tau);
    rotate_about(1, 0.5 * tau);
    rotate_about(0, 0.5 * tau);
  }
  world_from_principal.normalize();
  b.q = (world_from_principal * info.body_from_principal.conjugate()).normalized();
  b.w = world_from_principal * L.cwiseQuotient(J);
}

}  // namespace guidesim

namespace guidesim {
namespace {

// A flesh pair's patch as the report of body_a = a: its force and torque (the elastic part
// alone with `elastic`: World::Step's shift impulses), depths, area, centre of pressure and
// normal, turned to body_a when the quadrature's body is the other one.
void FillFleshReport(const FleshPair& p, int a, bool elastic, World::ContactReport* rep) {
  const deform::Patch& s = p.patch;
  const bool same = p.a == a;  // the quadrature's body is body_a
  const Vec3& force = elastic ? s.elastic_force : s.force;
  rep->force = same ? force : Vec3(-force);
  rep->torque = elastic ? (same ? s.elastic_torque_a : s.elastic_torque_b)
                        : (same ? s.torque_a : s.torque_b);
  rep->depth_a = same ? s.depth_a : s.depth_b;
  rep->depth_b = same ? s.depth_b : s.depth_a;
  rep->area = s.area;
  rep->centre_of_pressure = s.centre_of_pressure;
  rep->normal = same ? s.normal : Vec3(-s.normal);
}

}  // namespace

void World::ContactReports(std::vector<ContactReport>* out) const {
  *out = step_reports_;
  const double dt = compiled_.model.timestep;
  for (ContactReport& r : *out) {
    r.force /= dt;
    r.torque /= dt;
  }
}

// Merges this substep's reports (SubstepContactReports) into the timestep's, both in body
// pair order: impulses summed, depths at their largest, the rest from the peak substep.
void World::AccumulateContactReports() {
  SubstepContactReports(&substep_reports_);
  MergeContactReports(h_);
}

// The elastic impulses dh x F_el of World::Step's change of substep length, as reports of
// their pairs, so that the timestep's impulse is all the pair exchanged.
void World::AccumulateShiftImpulses(double dh) {
  substep_reports_.clear();
  for (const FleshPair& p : flesh_.pairs()) {
    if (!p.patch.touching) continue;
    ContactReport& rep = substep_reports_.emplace_back();
    const int a = std::min(p.a, p.b), b = std::max(p.a, p.b);
    rep.body_a = a;
    rep.body_b = b;
    rep.kind = ContactReport::Kind::kDeformable;
    FillFleshReport(p, a, /*elastic=*/true, &rep);
  }
  std::sort(substep_reports_.begin(), substep_reports_.end(),
            [](const ContactReport& x, const ContactReport& y) {
              return std::pair(x.body_a, x.body_b) < std::pair(y.body_a, y.body_b);
            });
  MergeContactReports(dh);
}

// Merges substep_reports_ (forces) into the timestep's reports (impulses, h x the forces).
void World::MergeContactReports(double h) {
  merged_reports_.clear();
  merged_peak_.clear();
  auto key = [](const ContactReport& r) {
    return r.kind == ContactReport::Kind::kRigid ? std::abs(r.force.dot(r.normal))
                                                 : r.depth_a + r.depth_b;
  };
  size_t i = 0, j = 0;
  while (i < step_reports_.size() || j < substep_reports_.size()) {
    const bool take_old =
        j == substep_reports_.size() ||
        (i < step_reports_.size() &&
         std::pair(step_reports_[i].body_a, step_reports_[i].body_b) <=
             std::pair(substep_reports_[j].body_a, substep_reports_[j].body_b));
    const bool same = take_old && j < substep_reports_.size() &&
                      step_reports_[i].body_a == substep_reports_[j].body_a &&
                      step_reports_[i].body_b == substep_reports_[j].body_b;
    if (take_old && !same) {
      merged_reports_.push_back(step_reports_[i]);
      merged_peak_.push_back(step_report_peak_[i]);
      ++i;
      continue;
    }
    ContactReport now = substep_reports_[j++];
    now.force *= h;  // the impulse of this substep
    now.torque *= h;
    const double k = key(substep_reports_[j - 1]);
    if (!same) {
      merged_reports_.push_back(now);
      merged_peak_.push_back(k);
      continue;
    }
    const ContactReport& old = step_reports_[i];
    const double old_key = step_report_peak_[i++];
    ContactReport m = k > old_key ? now : old;
    m.force = old.force + now.force;
    m.torque = old.torque + now.torque;
    m.depth_a = std::max(old.depth_a, now.depth_a);
    m.depth_b = std::max(old.depth_b, now.depth_b);
    if (old.kind == ContactReport::Kind::kCore || now.kind == ContactReport::Kind::kCore) {
      m.kind = ContactReport::Kind::kCore;
    } else if (old.kind == ContactReport::Kind::kDeformable) {
      m.kind = ContactReport::Kind::kDeformable;
    }
    merged_reports_.push_back(m);
    merged_peak_.push_back(std::max(k, old_key));
  }
  std::swap(step_reports_, merged_reports_);
  std::swap(step_report_peak_, merged_peak_);
}

// What every pair in contact did in the current substep (forces, not impulses).
void World::SubstepContactReports(std::vector<ContactReport>* out) const {
  out->clear();
  // The contact solver's last substep, by body pair (its contacts are in contacts_ order).
  struct Rigid {
    int a, b;
    Vec3 force{0, 0, 0}, torque{0, 0, 0}, weighted{0, 0, 0}, normal{0, 0, 0};
    double pushed = 0, overlap = 0;
  };
  std::vector<Rigid> rigid;
  const std::vector<SolverContact>& sc = solver_.contacts();
  for (size_t k = 0; k < sc.size(); ++k) {
    const SolverContact& c = sc[k];
    if (rigid.empty() || rigid.back().a != c.a || rigid.back().b != c.b) rigid.push_back({c.a, c.b});
    Rigid& r = rigid.back();
    // The impulse on b over the substep; a gets the opposite (ApplyImpulse).
    const Vec3 P = c.lambda_n * c.n + c.lambda_t1 * c.t1 + c.lambda_t2 * c.t2;
    r.force -= P / h_;
    r.torque -= c.ra.cross(P) / h_;
    r.pushed += c.lambda_n;
    r.weighted += c.lambda_n * (solver_bodies_[static_cast<size_t>(c.a)].x + c.ra);
    r.normal -= c.lambda_n * c.n;
    if (k < contacts_.size()) r.overlap = std::max(r.overlap, -contacts_[k].separation);
  }
  size_t next_rigid = 0;
  auto emit_rigid_before = [&](int a, int b) {
    for (; next_rigid < rigid.size() &&
           (rigid[next_rigid].a < a || (rigid[next_rigid].a == a && rigid[next_rigid].b < b));
         ++next_rigid) {
      const Rigid& r = rigid[next_rigid];
      if (!(r.pushed > 0)) continue;
      ContactReport& rep = out->emplace_back();
      rep.body_a = r.a;
      rep.body_b = r.b;
      rep.kind = ContactReport::Kind::kRigid;
      rep.force = r.force;
      rep.torque = r.torque;
      rep.depth_a = rep.depth_b = std::max(0.0, r.overlap);
      rep.centre_of_pressure = r.weighted / r.pushed;
      rep.normal = r.normal.normalized();
    }
  };
  for (const FleshPair& p : flesh_.pairs()) {
    const int a = std::min(p.a, p.b), b = std::max(p.a, p.b);
    emit_rigid_before(a, b);
    const Rigid* core = nullptr;
    if (next_rigid < rigid.size() && rigid[next_rigid].a == a && rigid[next_rigid].b == b) {
      if (rigid[next_rigid].pushed > 0) core = &rigid[next_rigid];
      ++next_rigid;
    }
    if (!p.patch.touching && !core) continue;
    ContactReport& rep = out->emplace_back();
    rep.body_a = a;
    rep.body_b = b;
    rep.kind = core ? ContactReport::Kind::kCore : ContactReport::Kind::kDeformable;
    FillFleshReport(p, a, /*elastic=*/false, &rep);
    if (core) {
      rep.force += core->force;
      rep.torque += core->torque;
      if (!p.patch.touching) {
        rep.centre_of_pressure = core->weighted / core->pushed;
        rep.normal = core->normal.normalized();
      }
    }
  }
  emit_rigid_before(std::numeric_limits<int>::max(), 0);
}

void World::FleshMeshes(const std::vector<BodyPose>& poses, std::vector<BodyMesh>* out) {
  out->clear();
  if (!compiled_.has_flesh) return;
  auto motion_of = [&](size_t j) {
    deform::Motion m;
    m.rotation = poses[j].rotation.normalized().toRotationMatrix();
    m.origin = poses[j].position;
    m.com = m.origin + m.rotation * compiled_.info[j].com_local;
    return m;
  };
  const std::vector<FleshPair>& pairs = flesh_.pairs();
  frame_pieces_.resize(pairs.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::optional<FleshInfo>& fi = compiled_.flesh[i];
    if (!fi || !poses[i].visible) continue;
    const deform::Motion ma = motion_of(i);
    const double reach = deform::BoundingRadius(fi->flesh);
    frame_partners_.clear();
    for (size_t k = 0; k < pairs.size(); ++k) {
      const FleshPair& p = pairs[k];
      if (p.a != static_cast<int>(i) && p.b != static_cast<int>(i)) continue;
      const size_t j = static_cast<size_t>(p.a == static_cast<int>(i) ? p.b : p.a);
      deform::Partner& partner = frame_partners_.emplace_back();
      partner.motion = motion_of(j);
      if (compiled_.flesh[j]) {
        partner.flesh = &compiled_.flesh[j]->flesh;
      } else {
        CollisionPose pose{poses[j].position, poses[j].rotation};
        compiled_.collision.SurfaceNear(static_cast<int>(j), pose,
                                        ma.origin - Vec3::Constant(reach),
                                        ma.origin + Vec3::Constant(reach), &frame_pieces_[k]);
        partner.pieces = &frame_pieces_[k];
      }
    }
    if (frame_partners_.empty()) continue;  // at rest: the renderer draws the rest mesh
    BodyMesh& m = out->emplace_back();
    m.body = static_cast<int>(i);
    deform::DeformMesh(fi->display, fi->flesh, ma, frame_partners_, fi->bulge, &m.mesh);
  }
}

}  // namespace guidesim
