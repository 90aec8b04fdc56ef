#pragma once
// What the contact and joint solvers (contact_solver.h, joint_solver.h) need of one body, and
// the one way they apply an impulse to a pair of bodies.
#include "math/types.h"

namespace guidesim {

struct SolverBody {
  double inv_mass = 0;             // (unit: 1/kg); 0 for static or inactive bodies
  Mat3 inv_inertia = Mat3::Zero(); // world, about the centre of mass (unit: 1/(kg m^2))
  Vec3 x{0, 0, 0};                 // centre of mass, world (unit: m)
  Quat q = Quat::Identity();       // worldFromBody
  Vec3 v{0, 0, 0};                 // (unit: m/s)
  Vec3 w{0, 0, 0};                 // (unit: rad/s)
};

// The impulse P applied at the offsets ra (on a) and rb (on b) from the centres of mass,
// world axes: -P on a, +P on b (N s). Static and inactive bodies (inv_mass 0) do not move.
inline void ApplyImpulse(SolverBody& a, const Vec3& ra, SolverBody& b, const Vec3& rb,
                         const Vec3& P) {
  if (a.inv_mass > 0) {
    a.v -= a.inv_mass * P;
    a.w -= a.inv_inertia * ra.cross(P);
  }
  if (b.inv_mass > 0) {
    b.v += b.inv_mass * P;
    b.w += b.inv_inertia * rb.cross(P);
  }
}

// The angular impulse (a couple) L: -L on a, +L on b (N m s).
inline void ApplyAngularImpulse(SolverBody& a, SolverBody& b, const Vec3& L) {
  if (a.inv_mass > 0) a.w -= a.inv_inertia * L;
  if (b.inv_mass > 0) b.w += b.inv_inertia * L;
}

// Inverse effective mass of body b for an impulse along unit n at offset r:
// 1/m + (r x n)^T I^-1 (r x n) (0 for a static or inactive body).
inline double InverseMassAlong(const SolverBody& b, const Vec3& r, const Vec3& n) {
  if (b.inv_mass == 0) return 0;
  const Vec3 rn = r.cross(n);
  return b.inv_mass + rn.dot(b.inv_inertia * rn);
}

// The effective mass of the pair (a at ra, b at rb) along unit n (kg; 0 if neither moves).
inline double EffectiveMass(const SolverBody& a, const Vec3& ra, const SolverBody& b,
                            const Vec3& rb, const Vec3& n) {
  const double k = InverseMassAlong(a, ra, n) + InverseMassAlong(b, rb, n);
  return k > 0 ? 1.0 / k : 0.0;
}

// The velocity of b's point at rb relative to a's point at ra (m/s).
inline Vec3 RelativeVelocity(const SolverBody& a, const Vec3& ra, const SolverBody& b,
                             const Vec3& rb) {
  return (b.v + b.w.cross(rb)) - (a.v + a.w.cross(ra));
}

}  // namespace guidesim
