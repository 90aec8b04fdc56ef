#include "math/types.h"

#include <algorithm>
#include <cmath>

namespace guidesim {

Quat QuatFromRotationVector(const Vec3& r) {
  const double angle = r.norm();
  if (angle < 1e-12) {
    // Second-order expansion keeps the result unit length and smooth near zero.
    Quat q(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z());
    return q.normalized();
  }
  const Vec3 axis = r / angle;
  return Quat(Eigen::AngleAxisd(angle, axis));
}

Vec3 RotationVectorFromQuat(const Quat& qin) {
  Quat q = qin.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shortest rotation
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

double QuatAngleBetween(const Quat& qa, const Quat& qb) {
  const Quat d = qa * qb.conjugate();
  const double s = d.vec().norm();
  return 2.0 * std::atan2(s, std::abs(d.w()));
}

}  // namespace guidesim
