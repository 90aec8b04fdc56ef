#include "deform/field.h"

#include <algorithm>
#include <cmath>

namespace guidesim::deform {

bool CoreOf(const Shape& shape, double T, Core* out) {
  if (!(T > 0)) return false;
  Core c;
  switch (shape.kind) {
    case ShapeKind::kSphere:
      if (T > shape.radius) return false;
      c.kind = Core::Kind::kBall;
      c.radius = shape.radius - T;
      break;
    case ShapeKind::kCapsule:
      if (T > shape.radius) return false;
      c.kind = Core::Kind::kCapsule;
      c.radius = shape.radius - T;
      c.half_length = 0.5 * shape.length;
      break;
    case ShapeKind::kBox: {
      const Vec3 h = 0.5 * shape.size;
      if (T > h.minCoeff()) return false;
      c.kind = Core::Kind::kBox;
      c.half_size = h - Vec3::Constant(T);
      break;
    }
    case ShapeKind::kCylinder:
      if (T > shape.radius || T > 0.5 * shape.length) return false;
      c.kind = Core::Kind::kCylinder;
      c.radius = shape.radius - T;
      c.half_length = 0.5 * shape.length - T;
      break;
    default:
      return false;
  }
  *out = c;
  return true;
}

double CoreDistance(const Core& c, const Vec3& p) {
  switch (c.kind) {
    case Core::Kind::kBall:
      return std::max(0.0, p.norm() - c.radius);
    case Core::Kind::kCapsule: {
      const double y = std::clamp(p.y(), -c.half_length, c.half_length);
      return std::max(0.0, (p - Vec3(0, y, 0)).norm() - c.radius);
    }
    case Core::Kind::kBox: {
      const Vec3 outside = (p.cwiseAbs() - c.half_size).cwiseMax(0.0);
      return outside.norm();
    }
    case Core::Kind::kCylinder: {
      const double radial = std::max(0.0, std::hypot(p.x(), p.z()) - c.radius);
      const double axial = std::max(0.0, std::abs(p.y()) - c.half_length);
      return std::hypot(radial, axial);
    }
  }
  return 0;
}

double Bulge(double r, double w, double M, double slope) {
  if (r <= 0 || r >= w || w <= 0) return 0;
  if (r <= 0.5 * w) {
    const double c3 = 4 * (w * slope - 4 * M) / (w * w * w);
    const double c2 = 4 * (3 * M - w * slope) / (w * w);
    return ((c3 * r + c2) * r + slope) * r;
  }
  return 4 * M / (w * w * w) * (r - w) * (r - w) * (4 * r - w);
}

bool BulgeHasNoFold(double w, double M) { return M < w / 3; }

bool BulgeHasOneHump(double w, double M, double slope) { return M >= w * slope / 6; }

}  // namespace guidesim::deform

namespace guidesim::deform {

PatchForce BallOnPlane(const Vec3& centre, const Vec3& v, const Vec3& w, double r0, double T,
                       double k, double beta, const Vec3& normal, double offset) {
  PatchForce out;
  const double R = r0 + T;
  const double h = normal.dot(centre) - offset;  // the centre's height over the plane
  const Vec3 foot = centre - h * normal;          // the patch centre
  out.centre_of_pressure = foot;
  if (h >= R) return out;
  out.depth = R - h;
  const double a = std::sqrt(std::max(0.0, R * R - h * h));
  out.area = kPi * a * a;
  Vec3 t1, t2;  // tangents of the plane
  {
    const Vec3 other = std::abs(normal.x()) < 0.57735 ? Vec3::UnitX() : Vec3::UnitY();
    t1 = normal.cross(other).normalized();
    t2 = normal.cross(t1);
  }
  // Gauss-Legendre, 4 points in u on [h, R] (exact for the static cubic in u), and 32 equal
  // angles (exact for the first harmonics the velocity brings).
  static constexpr double kX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                   0.8611363115940526};
  static constexpr double kW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                   0.3478548451374538};
  constexpr int kAngles = 32;
  double total = 0;
  Vec3 moment_arm_sum{0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    const double u = 0.5 * (R + h) + 0.5 * (R - h) * kX[i];
    const double du = 0.5 * (R - h) * kW[i];
    const double rho = std::sqrt(std::max(0.0, u * u - h * h));
    const double delta = R - u;
    for (int j = 0; j < kAngles; ++j) {
      const double theta = 2 * kPi * (j + 0.5) / kAngles;
      const Vec3 P = foot + rho * (std::cos(theta) * t1 + std::sin(theta) * t2);
      // Approach speed: the ball's material point moving against the plane's normal.
      const double vn = -normal.dot(v + w.cross(P - centre));
      const double p = k * delta * std::max(0.0, 1 + beta * vn);
      const double dA = 2 * kPi * u * du / kAngles;
      const double f = p * dA;
      total += f;
      moment_arm_sum += f * P;
      out.torque += (P - centre).cross(f * normal);
    }
  }
  out.force = total * normal;
  if (total > 0) out.centre_of_pressure = moment_arm_sum / total;
  return out;
}

}  // namespace guidesim::deform
