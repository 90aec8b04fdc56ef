#include "math/path_frame.h"

#include <cmath>

namespace guidesim {

Quat PathFrameOrientation(const CardinalSpline& path, double u, const Vec3& forward, const Vec3& up,
                          const Vec3& world_up, double bank, double speed, double g,
                          const Quat& previous) {
  constexpr double kTiny = 1e-9;
  const Vec3 d1 = path.Derivative(u);
  const double d1n = d1.norm();
  if (!(d1n > kTiny)) return previous;  // a stop: no heading
  const Vec3 f = d1 / d1n;
  // The world's up, perpendicular to the heading (else the previous orientation's up).
  Vec3 w = world_up - world_up.dot(f) * f;
  if (w.norm() < 1e-6) {
    const Vec3 prev_up = previous * up;
    w = prev_up - prev_up.dot(f) * f;
    if (w.norm() < 1e-6) return previous;
  }
  w.normalize();
  // Banking: the lateral curvature, towards the left l = w x f.
  const Vec3 l = w.cross(f);
  if (bank > 0 && g > 0) {
    const Vec3 d2 = path.SecondDerivative(u);
    const Vec3 k = (d2 - d2.dot(f) * f) / (d1n * d1n);
    const double phi = bank * std::atan(speed * speed * k.dot(l) / g);
    w = std::cos(phi) * w + std::sin(phi) * l;  // tilted towards the inside of the turn
  }
  // Body frame (forward, up, left) onto world frame (f, w, w x f).
  Vec3 ub = up - up.dot(forward) * forward;
  ub.normalize();
  Mat3 body, world;
  body.col(0) = forward;
  body.col(1) = ub;
  body.col(2) = ub.cross(forward);
  world.col(0) = f;
  world.col(1) = w;
  world.col(2) = w.cross(f);
  return Quat(Mat3(world * body.transpose())).normalized();
}

}  // namespace guidesim
