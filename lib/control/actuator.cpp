#include "control/actuator.h"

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
