#pragma once
// Pieces shared by the contact and joint solvers (the soft step, contact_solver.h).
#include <cmath>

#include "math/types.h"

namespace guidesim {

// Box2D's b2MakeSoft: the coefficients of a spring of `hertz` with damping ratio `zeta`,
// solved implicitly over a substep h (Catto, "Solver2D", 2024).
struct Softness {
  double bias_rate, mass_scale, impulse_scale;
};
inline Softness MakeSoft(double hertz, double zeta, double h) {
  const double omega = 2 * kPi * hertz;
  const double a1 = 2 * zeta + h * omega;
  const double a2 = h * omega * a1;
  const double a3 = 1 / (1 + a2);
  return {omega / a1, a2 * a3, a3};
}

// Two unit vectors perpendicular to unit n and to each other (n x t1 = t2), chosen from n
// alone, so the same direction always gets the same basis.
inline void Perpendiculars(const Vec3& n, Vec3* t1, Vec3* t2) {
  const Vec3 other = std::abs(n.x()) < 0.57735 ? Vec3::UnitX() : Vec3::UnitY();
  *t1 = n.cross(other).normalized();
  *t2 = n.cross(*t1);
}

}  // namespace guidesim
