#pragma once
// The contact solver: substepped soft contacts (Catto's "soft step" of Box2D v3, a TGS-soft
// sequential-impulse solver), in the family of XPBD (Müller et al. 2020) — both are modern
// forms of the paper's "displacement constraints": every substep corrects the bodies' motion
// for the contacts found at the start of the timestep. docs/physics.md says why this one.
//
// Per timestep: Prepare (material points, effective masses, warm-start impulses matched
// from the previous timestep). Per substep, after the velocity kick:
//   WarmStart  re-apply the accumulated impulses
//   Solve      normal: a soft constraint that pushes out penetration (spring of
//              kContactHertz, critically over-damped) and lets speculative contacts close
//              exactly their gap; friction: Coulomb, |lambda_t| <= mu lambda_n
//   (positions are integrated by the world)
//   Relax      the same without the push-out bias, so it adds no energy
// After the last substep: Restitution, -e times the approach velocity at the timestep start.
#include <cstdint>
#include <vector>

#include "collision/collision.h"
#include "math/types.h"

namespace guidesim {

// What the solver needs of one body.
struct SolverBody {
  double inv_mass = 0;             // (unit: 1/kg); 0 for static or inactive bodies
  Mat3 inv_inertia = Mat3::Zero(); // world, about the centre of mass (unit: 1/(kg m^2))
  Vec3 x{0, 0, 0};                 // centre of mass, world (unit: m)
  Quat q = Quat::Identity();       // worldFromBody
  Vec3 v{0, 0, 0};                 // (unit: m/s)
  Vec3 w{0, 0, 0};                 // (unit: rad/s)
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
  Vec3 ra{0, 0, 0}, rb{0, 0, 0};   // contact points from each centre of mass, world, at the
                                   // timestep start: where the impulses act (m)
  double normal_mass = 0;          // 1 / (w_a + w_b) along n (unit: kg)
  double tangent_mass1 = 0, tangent_mass2 = 0;
  double friction = 0.5;           // the pair's combined coefficient (geometric mean)
  double restitution = 0;          // the pair's combined coefficient (the larger)
  double approach_speed = 0;       // relative normal velocity at the timestep start (m/s)
  // Accumulated impulses of the current substep (unit: N s), kept across substeps.
  double lambda_n = 0, lambda_t1 = 0, lambda_t2 = 0;
  double max_lambda_n = 0;         // largest normal impulse of the timestep (N s)
};

struct ContactSolverSettings {
  double contact_hertz = 60;       // stiffness of the push-out spring, at most 1/(4h) (unit: Hz)
  double damping_ratio = 10;       // its damping: heavily over-damped, no bounce from push-out
  double max_push_speed = 3;       // fastest push-out of an overlap (unit: m/s)
  double restitution_threshold = 0.5;  // slower impacts do not bounce (unit: m/s)
};

class ContactSolver {
 public:
  explicit ContactSolver(const ContactSolverSettings& settings = {}) : settings_(settings) {}

  // Builds the timestep's contacts from detected ones; impulses of matching contacts of the
  // previous timestep (same pair, material points within 2 cm) warm-start them.
  void Prepare(const std::vector<Contact>& contacts, const std::vector<SolverBody>& bodies,
               const std::vector<double>& friction, const std::vector<double>& restitution);

  void WarmStart(std::vector<SolverBody>* bodies) const;
  // One sweep over all contacts; `use_bias` pushes out overlaps (Solve), else not (Relax).
  void Solve(std::vector<SolverBody>* bodies, double h, bool use_bias);
  void Restitution(std::vector<SolverBody>* bodies);

  // Contact points that carried a normal impulse during the timestep.
  int ActiveCount() const;
  const std::vector<SolverContact>& contacts() const { return contacts_; }

 private:
  ContactSolverSettings settings_;
  std::vector<SolverContact> contacts_;
  std::vector<SolverContact> previous_;
};

}  // namespace guidesim
