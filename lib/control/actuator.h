#pragma once
// The paper's actuator laws (section 4.1) and sensors (section 4.2), matched to the integrator
// guidesim actually uses, so that the paper's promise holds exactly: in free space, with an
// unlimited actuator, one timestep closes the fraction alpha of the distance to the target.
//
// Integrator: n substeps of h = dt / n, each v += h a, then x += h v. Under a constant
// acceleration a this gives
//     x(t + dt) = x + v dt + c a dt^2,   c = (n + 1) / (2 n),                          (I)
// where the paper's eq 2 has c = 1/2. Every law below uses c in place of the paper's 1/2.
#include <span>

#include "math/types.h"

namespace guidesim {

// c = (n + 1) / (2 n) of (I).
inline double IntegratorFactor(int substeps) { return (substeps + 1.0) / (2.0 * substeps); }

// Eq 3, matched: the force that moves x to x + alpha (target - x) in one timestep dt with no
// external action: F = m (alpha (target - x) - v dt) / (c dt^2).
Vec3 TranslationLaw(double mass, const Vec3& x, const Vec3& v, const Vec3& target, double alpha,
                    double dt, int substeps);

// Where (I) puts the body after dt under the force F alone (the sensor's prediction).
Vec3 PredictPosition(double mass, const Vec3& x, const Vec3& v, const Vec3& force, double dt,
                     int substeps);

// Eq 8, matched and with the intended sign (DESIGN.md): the external force that moved the
// body from its predicted position x_pred to x: F_ext = m (x - x_pred) / (c dt^2).
Vec3 EstimateExternalForce(double mass, const Vec3& x, const Vec3& x_pred, double dt,
                           int substeps);

// Supports (docs/guidance.md, "On a support"). A support is a contact with an immovable body
// (the floor, a wall, a ramp) that pushed the body in the last timestep; n_k is its unit
// normal, pointing into the body. Along a support's normal the body does not move whatever
// its actuator does: the support's reaction answers the actuator, so eq 8 measures there only
// the opposite of the actuator's own force. Learning it closes a loop with nothing in it but
// an integrator: any pull of the law towards a point the support keeps out of reach (a path
// 0.1 mm below the resting height, or 1 mm above) winds the force up step after step.

// The part of the external force f that supports of unit normals n_k do not balance:
//     f + sum_k lambda_k n_k,   lambda_k >= 0 chosen to minimise its norm,
// since a support pushes (lambda_k >= 0) by whatever it takes. A weight on a floor is
// balanced entirely (0); a pull away from it, not at all (f). Coordinate descent on the
// lambda_k (exact for one normal and for mutually orthogonal ones; parallel duplicates, such
// as the four corners of a box on a plane, are one support).
Vec3 UnbalancedBySupports(const Vec3& f, std::span<const Vec3> normals);

// v less its components along the normals: its part in the directions the supports leave
// free (the plane of a floor, the line along the edge of a floor and a wall).
Vec3 FreeOfSupports(const Vec3& v, std::span<const Vec3> normals);

// The sensor's memory after one timestep (eq 8 smoothed, World::Sense): `estimate` the
// external force learned so far, `raw` eq 8's reading of the last timestep, beta the weight of
// the exponential average. On supports, the estimate keeps only what they do not balance
// (they carry the rest: a weight learned in the air is theirs on landing), and it learns
// only in the directions they leave free:
//     E' = U + beta P (raw - U),   U = UnbalancedBySupports(E),  P = FreeOfSupports.
// With no support, E' = E + beta (raw - E).
Vec3 SenseExternalForce(const Vec3& estimate, const Vec3& raw, double beta,
                        std::span<const Vec3> support_normals);

// Eqs 6-7, matched: the torque that turns the body by the fraction alpha of the rotation
// theta from its orientation q to q_target (theta the rotation vector of q_target q^-1, not
// the paper's first-order matrix of eq 7), with the gyroscopic term of eq 4:
//     M = J (alpha theta - w dt) / (c dt^2) + w x J w,   J the world inertia tensor.
Vec3 RotationLaw(const Mat3& inertia_world, const Quat& q, const Vec3& w, const Quat& q_target,
                 double alpha, double dt, int substeps);

// The orientation the torque M alone would give after dt: the rotation vector
// w dt + c J^-1 (M - w x J w) dt^2 applied to q.
Quat PredictOrientation(const Mat3& inertia_world, const Quat& q, const Vec3& w, const Vec3& torque,
                        double dt, int substeps);

// Eq 9, matched: the external torque that turned the body from q_pred to q:
// M_ext = J rotvec(q q_pred^-1) / (c dt^2).
Vec3 EstimateExternalTorque(const Mat3& inertia_world, const Quat& q, const Quat& q_pred, double dt,
                            int substeps);

// |v| <= limit: scales v down onto the limit; *saturated says whether it had to.
Vec3 ClampNorm(const Vec3& v, double limit, bool* saturated);

}  // namespace guidesim
