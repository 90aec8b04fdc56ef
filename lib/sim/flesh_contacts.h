#pragma once
// The contacts of implicit deformable bodies inside the World's step (issue 11; the paper's
// section 2.1; shared/research/implicit-model.md, section 5). Collision detection sees every
// deformable body as its rigid core (CoreModel), with its flesh thickness added to its
// margin, so a pair whose flesh may touch during the timestep is a pair of cores less than
// T_a + T_b (plus the motion margins) apart. For each such pair, every substep:
//   kick       the pressure's force and torque, integrated over the exact contact surface S
//              at the substep-start poses and velocities (deform::PairPatch), are applied as an
//              explicit impulse h F (symplectic Euler, as the actuator forces are): the
//              pressure is the response, so there is no normal row and no restitution pass;
//   friction   one Coulomb row pair at the centre of pressure, |lambda_t| <= mu h F_n;
// and the cores themselves stay in the rigid contact solver as speculative contacts: they
// push only once a compression would exceed the flesh (kind "core"), so nothing passes through.
// The substep count of a timestep is raised so that omega h <= kOmegaH (0.3) for the stiffest
// pair (omega^2 = contact stiffness / the pair's effective mass along the normal at its
// centre of pressure, at the compression the impact will reach, gravity's and the actuators'
// push included), where the explicit force is exact (the
// research note: e within 1.2e-3 up to omega h = 0.5); a compliant solve would not be. The
// Hunt-Crossley damping is kept from overshooting (flesh_contacts.cpp, LimitDamping).
#include <vector>

#include "collision/collision.h"
#include "deform/contact.h"
#include "sim/compiled_model.h"
#include "sim/impact.h"
#include "sim/solver_body.h"

namespace guidesim {

// One pair whose flesh may touch in this timestep. `a` is the deformable body of the
// quadrature (the lower index when both are), `b` its partner; the pair's bodies in Contact
// order are (min, max).
struct FleshPair {
  int a = -1, b = -1;
  Vec3 normal{0, 1, 0};          // detection's normal, from b into a
  double gap = 0;                // the cores' separation at detection, less the flesh (m)
  Vec3 point{0, 0, 0};           // the detection's deepest contact, world (midpoint of its two)
  bool static_partner = false;
  std::vector<SurfacePiece> pieces;  // a rigid partner's surface near a (world)
  deform::Patch patch;           // the last substep's
  // 1, or less for a timestep whose impact would need more than kMaxSubsteps substeps: the
  // pressure is scaled down to what kMaxSubsteps integrate stably (omega h = kOmegaH). It
  // holds, or drops further, until the pair's flesh is no longer pressed at a timestep start.
  double stiffness_scale = 1;
  // The friction row at the centre of pressure (this substep's).
  Vec3 ra{0, 0, 0}, rb{0, 0, 0}, t1{1, 0, 0}, t2{0, 0, 1};
  double tangent_mass1 = 0, tangent_mass2 = 0, limit = 0, friction = 0;
  double lambda_t1 = 0, lambda_t2 = 0;
};

class FleshContacts {
 public:
  explicit FleshContacts(CompiledModel& model) : model_(model) {}

  // The timestep's pairs from its (core) contacts, sorted by body pair; margins are the
  // per-body margins the contacts were found with (the flesh excluded).
  void Find(const std::vector<Contact>& contacts, const std::vector<SolverBody>& bodies,
            const std::vector<double>& motion_margins);
  // The substeps this timestep needs: at least `configured`, so that omega h <= kOmegaH for every
  // pair, at most kMaxSubsteps. Evaluates each pair at the timestep start (reused by the
  // first kick). *capped: the bound could not be met for some pair, whose stiffness is then
  // scaled down for this timestep to what kMaxSubsteps substeps integrate (FleshPair::
  // stiffness_scale): softer than the scene says, but stable.
  // `last`: the count of the timestep before, kept while a contact is stiff enough that
  // a change would move its energy (omega_now h > kHoldOmegaH).
  // `accelerations`: per body, what its own forces (gravity, actuators) do to it over the
  // timestep (m/s^2), which press a contact on or bring a pair apart into one.
  int ChooseSubsteps(const std::vector<SolverBody>& bodies, const std::vector<Vec3>& accelerations,
                     int configured, int last, double dt, bool* capped);
  // The pressure impulses over one substep h, at the bodies' current poses and velocities
  // (symplectic Euler, as every force of the step); prepares the friction rows.
  void Kick(std::vector<SolverBody>* bodies, double h);
  // Impulses dt x F_el of the patches found at the timestep start (ChooseSubsteps; their
  // elastic part), dt of either sign: World::Step's change of substep length (see there).
  void Impulse(std::vector<SolverBody>* bodies, double dt) const;
  // One sweep of the friction rows.
  void SolveFriction(std::vector<SolverBody>* bodies);

  const std::vector<FleshPair>& pairs() const { return pairs_; }
  // Whether the pair (a, b) (any order) is one of this timestep's flesh pairs.
  bool empty() const { return pairs_.empty(); }

  static constexpr int kMaxSubsteps = 256;
  static constexpr double kOmegaH = 0.3;  // the bound kept on omega h at an impact's deepest
  // A contact whose current omega h is above this keeps the substep count it has: leapfrog's
  // (symplectic Euler's, corrected) conserved energy is H (1 - (omega h)^2 / 4)-like, so a new
  // h in mid-impact moves the energy by (omega^2 / 4) |h1^2 - h2^2| of the flesh's.
  static constexpr double kHoldOmegaH = 0.1;
  static constexpr int kProbes = 4;  // the impact's force samples, at most (ProbeImpact)

 private:
  deform::Patch Evaluate(FleshPair& p, const std::vector<SolverBody>& bodies, bool refresh_pieces,
                         const Vec3& shift = Vec3::Zero());
  deform::Motion MotionOf(int body, const SolverBody& s) const;
  ImpactPrediction ProbeImpact(FleshPair& p, const std::vector<SolverBody>& bodies,
                               const ForceSample& start, double gap, double t, double energy,
                               double push);
  void QueryPieces(FleshPair& p, const SolverBody& sa, const SolverBody& sb, double reach);

  CompiledModel& model_;
  std::vector<FleshPair> pairs_;
  std::vector<double> reach_;    // per pair: how far a may move in the timestep (m)
  struct Held {
    int a, b;
    double scale;
  };
  std::vector<Held> held_;       // Find's scratch: the softened pairs of the timestep before
  bool first_kick_ = false;      // the patches from ChooseSubsteps are the first substep's
  std::vector<ForceSample> probe_samples_;  // ProbeImpact's scratch
};

}  // namespace guidesim
