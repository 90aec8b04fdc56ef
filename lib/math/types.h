#pragma once
// Eigen aliases and small quaternion helpers. Conventions: SI units, right-handed, Y up.
// Orientations are unit quaternions q that map body-frame vectors to world vectors
// (v_world = q * v_body), written worldFromBody where it matters.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>

namespace guidesim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;
inline double DegToRad(double deg) { return deg * (kPi / 180.0); }
inline double RadToDeg(double rad) { return rad * (180.0 / kPi); }

// The rotation of angle |r| (rad) about r / |r|: the exponential map of a rotation vector.
Quat QuatFromRotationVector(const Vec3& r);
// The rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion: the log map.
Vec3 RotationVectorFromQuat(const Quat& q);
// Angle (rad, in [0, pi]) of the rotation qa * qb^-1: the paper's d(qa, qb) (section 3.2).
double QuatAngleBetween(const Quat& qa, const Quat& qb);

// The skew-symmetric matrix w~ with w~ a = w x a (paper's footnote 1).
inline Mat3 Skew(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

}  // namespace guidesim
