#pragma once
// The contact solver: substepped soft contacts (Catto's "soft step" of Box2D v3, a TGS-soft
// sequential-impulse solver), in the family of XPBD (Müller et al. 2020) — both are modern
// forms of the paper's "displacement constraints": every substep corrects the bodies' motion
// for the contacts found at the start of the timestep. docs/physics.md says why this one.
//
// Per timestep: Prepare (material points, effective masses, each contact's softness, and the
// warm-start impulses matched from the previous timestep's, State::contact_impulses). Per
// substep, after the velocity kick:
//   WarmStart    re-apply the accumulated impulses
//   Separations  each contact's separation at the substep's positions (and the lever arms of
//                a body that turned far, FollowTurn): the positions do not move while the
//                velocities are solved, so every sweep of the substep reads these
//   Solve        `iterations` sweeps (3), the last with friction: normal: a soft constraint that pushes out
//                penetration (a spring of the contact's hertz and damping ratio, by default
//                200 Hz, critically damped), never yielding past max_overlap, and lets
//                speculative contacts close exactly their gap;
//                friction: Coulomb, |lambda_t| <= mu lambda_n
//   (positions are integrated by the world; Separations again)
//   Solve again  one sweep without the push-out bias (the relax sweep), so it adds no energy
//   Restitution  once per impact, in the substep of its first push: -e times the approach
//                velocity the contact had then
// At the end of the timestep, SaveImpulses keeps what warm-starts the next one.
#include <cstdint>
#include <utility>
#include <vector>

#include "collision/collision.h"
#include "math/types.h"
#include "sim/soft.h"
#include "sim/solver_body.h"

namespace guidesim {

// The stiffness and damping of one contact's push-out spring (the soft step's b2MakeSoft).
// Rigid contacts all use ContactSolverSettings' values; a contact model of its own (the
// implicit deformable bodies) gives each contact, or each patch, its own.
struct ContactSoftness {
  double hertz = 200;            // spring frequency, capped at kMaxHertzRate of the substep rate (Hz)
  double damping_ratio = 1;      // critically damped: no bounce from the push-out
  bool operator==(const ContactSoftness&) const = default;
};

// What a timestep's contact leaves for the next one to warm-start from: state
// (State::contact_impulses), in the order of the contacts (sorted by body pair).
struct ContactImpulse {
  int a = -1, b = -1;
  Vec3 n{0, 1, 0};               // the contact's normal (world)
  Vec3 ca_local{0, 0, 0}, cb_local{0, 0, 0};  // material points, body frames (m)
  double lambda_n = 0;           // normal impulse (N s)
  Vec3 lambda_t{0, 0, 0};        // tangential impulse, world (N s)
};

struct SolverContact {
  int a = -1, b = -1;
  Vec3 n{0, 1, 0};                 // world normal from a to b, fixed for the timestep
  Vec3 t1{1, 0, 0}, t2{0, 0, 1};   // tangents, n x t1 = t2
  // Material points of a and b (body frame, from the centre of mass) whose distance along n,
  // less round_a + round_b, is the separation: the contact points themselves, or for round
  // surfaces their centres of curvature, so that rolling keeps the right distance (m).
  Vec3 ca_local{0, 0, 0};
  Vec3 cb_local{0, 0, 0};
  double round = 0;                // round_a + round_b of the contact (m)
  double round_a = 0;              // a's part of it (m)
  Vec3 ra{0, 0, 0}, rb{0, 0, 0};   // contact points from each centre of mass, world, at the
                                   // timestep start (or once a body has turned far from it,
                                   // FollowTurn): where the impulses act (m)
  double normal_mass = 0;          // 1 / (w_a + w_b) along n (unit: kg)
  double tangent_mass1 = 0, tangent_mass2 = 0;
  double friction = 0.5;           // the pair's combined coefficient (geometric mean)
  double restitution = 0;          // the pair's combined coefficient (the larger)
  double approach_speed = 0;       // relative normal velocity at its first push (m/s)
  double separation = 0;           // at the current substep's positions (Separations) (m)
  // The normal row in the form the sweeps use (Separations): the velocity along n reads
  // n . (v_b - v_a) + w_b . arm_b - w_a . arm_a, and a normal impulse L turns a by -spin_a L
  // and b by +spin_b L.
  Vec3 arm_a{0, 0, 0}, arm_b{0, 0, 0};    // ra x n, rb x n (m)
  Vec3 spin_a{0, 0, 0}, spin_b{0, 0, 0};  // I_a^-1 (ra x n), I_b^-1 (rb x n), substep's inertia
  Softness soft{};                 // the push-out spring's coefficients for the substep
  // Accumulated impulses of the current substep (unit: N s), kept across substeps.
  double lambda_n = 0, lambda_t1 = 0, lambda_t2 = 0;
  double max_lambda_n = 0;         // largest normal impulse of the timestep (N s)
};

struct ContactSolverSettings {
  // The spring of every contact not given its own, and the biased sweeps per substep. A column
  // of soft contacts is an elastic column under its own weight and buckles past a height
  // growing as the cube root of the springs' stiffness (docs/physics.md, "Tall stacks"). The
  // spring may be stiff only as far as the sweeps converge: with one sweep it went unstable
  // past 125 Hz (a quarter of the default substep rate) and 0.4 m boxes stood up to about
  // 11.6 m (a column of 30 drifted 13.7 cm in 8 s; in the pile of 4000, 20 m columns of 0.5 m
  // boxes toppled). Three sweeps hold 200 Hz (a pyramid of 20 rows at rest within 1 mm/s):
  // 2.56 times the stiffness, so about 2.56^(1/3) = 1.37 times taller (15.9 m for 0.4 m boxes):
  // the column of 30 drifts 0.5 mm, the pile of 4000 stands. Critical damping: with two sweeps
  // at 175 Hz, ratio 2 left the pyramid jittering at 0.1 m/s where ratio 1 held it at rest (and
  // ratio 10 left a pyramid's boxes jittering at 4 cm/s at one sweep).
  ContactSoftness softness;
  int iterations = 3;              // biased sweeps per substep (World::Substep)
  double max_push_speed = 3;       // fastest push-out of an overlap (unit: m/s)
  // Deepest overlap the push-out spring may yield to under load (unit: m). The spring sinks
  // by a / (2 pi hertz)^2 under an acceleration a (0.0062 mm per g at 200 Hz), so a body pressed
  // hard enough (a guided one at a wall: a ~ 1.8 v / dt when stopped) would sink without
  // bound, and past the wall's middle the normal flips and it passes through (a ball guided
  // at 450 m/s sank 0.29 m). Under the spring, a rigid row keeps s + h vn >= -max_overlap:
  // the overlap never grows past this within a substep, whatever the load. 3 cm: above the
  // deepest overlap of the shipped scenes (2.5 cm, a heavy ball on the bird), which run as
  // before; nothing thicker than about 2 x 3 cm is passed through.
  double max_overlap = 0.03;
  double restitution_threshold = 0.5;  // slower impacts do not bounce (unit: m/s)
};

class ContactSolver {
 public:
  explicit ContactSolver(const ContactSolverSettings& settings = {}) : settings_(settings) {}

  // Builds the timestep's contacts from detected ones, for substeps of length h; impulses of
  // matching contacts of the previous timestep (`previous`: same pair, material points within
  // 2 cm) warm-start them. `softness`, when given, has one entry per contact: that contact's
  // spring; otherwise every contact has settings.softness.
  // `up` (unit, or zero without gravity) orders the sweeps: contacts are solved from the
  // highest to the lowest, so that within one sweep the weight and the impacts from above
  // reach the supports, and a support's contact, solved after those it carries, has the last
  // word (a column's floor contact is solved last). Ties, and every contact when `up` is zero,
  // keep the order of `contacts`.
  void Prepare(const std::vector<Contact>& contacts, const std::vector<SolverBody>& bodies,
               const std::vector<double>& friction, const std::vector<double>& restitution,
               const std::vector<ContactImpulse>& previous, double h, const Vec3& up,
               const std::vector<ContactSoftness>* softness = nullptr);

  void WarmStart(std::vector<SolverBody>* bodies) const;
  // Every contact's separation at the bodies' current positions, for the sweeps that follow
  // until the positions move again (and FollowTurn's arms).
  void Separations(const std::vector<SolverBody>& bodies);
  // One sweep over all contacts; `use_bias` pushes out overlaps (Solve), else not (Relax);
  // `friction`: the friction rows too, else the normal rows only.
  void Solve(std::vector<SolverBody>* bodies, double h, bool use_bias, bool friction = true);
  void Restitution(std::vector<SolverBody>* bodies);
  // The impulses the next timestep warm-starts from (replaces *out).
  void SaveImpulses(std::vector<ContactImpulse>* out) const;

  // Contact points that carried a normal impulse during the timestep.
  int ActiveCount() const;
  const std::vector<SolverContact>& contacts() const { return contacts_; }
  const ContactSolverSettings& settings() const { return settings_; }

 private:
  // pa, pb: the material points' offsets at the bodies' current orientations.
  void FollowTurn(SolverContact& c, const SolverBody& A, const Vec3& pa, const SolverBody& B,
                  const Vec3& pb) const;

  ContactSolverSettings settings_;
  std::vector<SolverContact> contacts_;  // this timestep's (scratch: rebuilt by Prepare)
  std::vector<uint32_t> order_;          // the sweeps' order of contacts_ (highest first)
  std::vector<std::pair<double, uint32_t>> heights_;  // scratch of Prepare
  std::vector<Mat3> rotations_;          // scratch of Separations: each body's orientation
};

}  // namespace guidesim
