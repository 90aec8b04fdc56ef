#include "control/actuator.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace guidesim {

Vec3 TranslationLaw(double mass, const Vec3& x, const Vec3& v, const Vec3& target, double alpha,
                    double dt, int substeps) {
  const double c = IntegratorFactor(substeps);
  return mass * (alpha * (target - x) - v * dt) / (c * dt * dt);  // eq 3
}

Vec3 PredictPosition(double mass, const Vec3& x, const Vec3& v, const Vec3& force, double dt,
                     int substeps) {
  const double c = IntegratorFactor(substeps);
  return x + v * dt + c * force / mass * dt * dt;  // eq 2 with (I)
}

Vec3 EstimateExternalForce(double mass, const Vec3& x, const Vec3& x_pred, double dt,
                           int substeps) {
  const double c = IntegratorFactor(substeps);
  return mass * (x - x_pred) / (c * dt * dt);  // eq 8
}

namespace {
// The distinct directions among unit normals (two within 1e-9 of parallel are one).
std::vector<Vec3> DistinctNormals(std::span<const Vec3> normals) {
  std::vector<Vec3> out;
  for (const Vec3& n : normals) {
    bool seen = false;
    for (const Vec3& m : out) seen = seen || n.dot(m) > 1 - 1e-9;
    if (!seen) out.push_back(n);
  }
  return out;
}
}  // namespace

Vec3 UnbalancedBySupports(const Vec3& f, std::span<const Vec3> normals) {
  const std::vector<Vec3> n = DistinctNormals(normals);
  std::vector<double> lambda(n.size(), 0.0);
  Vec3 r = f;
  // Each update minimises |r|^2 along one lambda_k >= 0; the sweeps converge to the minimum.
  for (int sweep = 0; sweep < 64; ++sweep) {
    double change = 0;
    for (size_t k = 0; k < n.size(); ++k) {
      const double d = std::max(-lambda[k], -r.dot(n[k]));
      lambda[k] += d;
      r += d * n[k];
      change = std::max(change, std::abs(d));
    }
    if (change <= 1e-15 * (1 + f.norm())) break;
  }
  return r;
}

Vec3 FreeOfSupports(const Vec3& v, std::span<const Vec3> normals) {
  // An orthonormal basis of the normals' span (Gram-Schmidt), then v less its part in it.
  Vec3 basis[3];
  int dim = 0;
  for (const Vec3& n : normals) {
    if (dim == 3) break;
    Vec3 u = n;
    for (int k = 0; k < dim; ++k) u -= u.dot(basis[k]) * basis[k];
    const double len = u.norm();
    if (len > 1e-6) basis[dim++] = u / len;
  }
  Vec3 free = v;
  for (int k = 0; k < dim; ++k) free -= free.dot(basis[k]) * basis[k];
  return free;
}

Vec3 SenseExternalForce(const Vec3& estimate, const Vec3& raw, double beta,
                        std::span<const Vec3> support_normals) {
  if (support_normals.empty()) return estimate + beta * (raw - estimate);  // eq 8, smoothed
  const Vec3 kept = UnbalancedBySupports(estimate, support_normals);
  return kept + beta * FreeOfSupports(raw - kept, support_normals);
}

Vec3 RotationLaw(const Mat3& inertia_world, const Quat& q, const Vec3& w, const Quat& q_target,
                 double alpha, double dt, int substeps) {
  const double c = IntegratorFactor(substeps);
  const Vec3 theta = RotationVectorFromQuat(q_target * q.conjugate());  // eq 7, exact
  return inertia_world * (alpha * theta - w * dt) / (c * dt * dt) +
         w.cross(inertia_world * w);  // eq 6
}

Quat PredictOrientation(const Mat3& inertia_world, const Quat& q, const Vec3& w, const Vec3& torque,
                        double dt, int substeps) {
  const double c = IntegratorFactor(substeps);
  const Vec3 accel = inertia_world.inverse() * (torque - w.cross(inertia_world * w));  // eq 4
  return (QuatFromRotationVector(w * dt + c * accel * dt * dt) * q).normalized();   // eq 5
}

Vec3 EstimateExternalTorque(const Mat3& inertia_world, const Quat& q, const Quat& q_pred, double dt,
                            int substeps) {
  const double c = IntegratorFactor(substeps);
  return inertia_world * RotationVectorFromQuat(q * q_pred.conjugate()) / (c * dt * dt);  // eq 9
}

Vec3 ClampNorm(const Vec3& v, double limit, bool* saturated) {
  const double n = v.norm();
  *saturated = n > limit;
  return *saturated ? v * (limit / n) : v;
}

}  // namespace guidesim
