// Target search (paper sections 3.1, 3.2). Conventions:
// - The target waits (u unchanged, waited) when the body is farther than the basic distance,
//   and stays (u unchanged, not waited) when it is at exactly the basic distance: it already
//   is "at the basic distance".
// - Otherwise it marches forward from u in steps of kMarchStep (1/20 of a segment) until the
//   distance exceeds the basic distance, then bisects that step (down to 1e-12 relative, at
//   most 60 halvings) for the crossing; the result is never less than u.
// - Open path: when the end is reached with the distance still within the basic distance, the
//   target goes to MaxParam() (at_end). Starting at the end, it stays there (at_end).
// - Loop: u grows without bound (the path wraps). The march covers at most one full turn
//   (MaxParam() = K in u); if the whole turn stays within the basic distance (a path smaller
//   than the basic distance around the body), the target goes to the farthest point of the
//   body on that turn (first of the march samples in (u, u + K] at the largest distance).
#include "control/target.h"

#include <algorithm>
#include <cmath>

namespace guidesim {

namespace {

constexpr double kMarchStep = 0.05;

// dist(u) - basic for the path's distance function; `end` = MaxParam(), `loop` as the path.
template <typename Dist>
TargetUpdate Advance(Dist dist, double u, double end, bool loop, double basic) {
  TargetUpdate r;
  r.u = u;
  const double d0 = dist(u);
  if (!loop && u >= end) {
    r.u = u;
    r.waited = d0 > basic;
    r.at_end = true;
    return r;
  }
  if (d0 >= basic) {
    r.waited = d0 > basic;
    return r;
  }
  const double limit = loop ? u + end : end;
  double lo = u;
  double far_u = u, far_d = d0;
  for (;;) {
    const double hi = std::min(lo + kMarchStep, limit);
    const double dh = dist(hi);
    if (dh > basic) {
      // Bisect [lo, hi]: dist(lo) <= basic < dist(hi).
      double a = lo, b = hi;
      const double tol = 1e-12 * std::max(1.0, std::abs(b));
      for (int it = 0; it < 60 && b - a > tol; ++it) {
        const double m = 0.5 * (a + b);
        if (dist(m) > basic) b = m; else a = m;
      }
      // The end whose distance is closer to basic (both are >= u).
      r.u = (std::abs(dist(a) - basic) <= std::abs(dist(b) - basic)) ? a : b;
      return r;
    }
    if (dh > far_d) {
      far_d = dh;
      far_u = hi;
    }
    if (hi >= limit) break;
    lo = hi;
  }
  if (loop) {
    r.u = far_u > u ? far_u : limit;
  } else {
    r.u = end;
    r.at_end = true;
  }
  return r;
}

}  // namespace

TargetUpdate AdvanceTranslationTarget(const CardinalSpline& path, double u, const Vec3& body,
                                      double basic_distance) {
  return Advance([&](double v) { return (path.Eval(v) - body).norm(); }, u, path.MaxParam(),
                 path.loop(), basic_distance);
}

TargetUpdate AdvanceRotationTarget(const QuatSpline& path, double u, const Quat& frame,
                                   const Quat& body, double basic_angle) {
  return Advance([&](double v) { return QuatAngleBetween(frame * path.Eval(v), body); }, u,
                 path.MaxParam(), path.loop(), basic_angle);
}

}  // namespace guidesim
