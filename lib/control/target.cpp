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
#include <vector>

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

namespace {

// Panels per segment of the arc-length quadrature (5-point Gauss-Legendre in each).
constexpr int kArcPanels = 8;

// The length of the path from u = a to u = b within one segment (a <= b).
double SegmentArc(const CardinalSpline& path, double a, double b) {
  static constexpr double kX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                   0.5384693101056831, 0.9061798459386640};
  static constexpr double kW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                   0.4786286704993665, 0.2369268850561891};
  double sum = 0;
  const double h = (b - a) / kArcPanels;
  for (int p = 0; p < kArcPanels; ++p) {
    const double mid = a + (p + 0.5) * h;
    double panel = 0;
    for (int k = 0; k < 5; ++k) panel += kW[k] * path.Derivative(mid + 0.5 * h * kX[k]).norm();
    sum += 0.5 * h * panel;
  }
  return sum;
}

// Ratio of elapsed to travel time, clamped to [0, 1] for an open path.
double Fraction(double t, double t0, double T, bool loop) {
  if (t <= t0) return 0;
  if (T <= 0) return loop ? 0 : 1;
  const double f = (t - t0) / T;
  return loop ? f : std::min(1.0, f);
}

}  // namespace

double PathAngle(const QuatSpline& path, double u) {
  u = std::clamp(u, 0.0, path.MaxParam());
  const int n = kAngleChordsPerKey * std::max(1, static_cast<int>(std::ceil(u)));
  double angle = 0;
  Quat previous = path.Eval(0);
  for (int i = 1; i <= n; ++i) {
    const Quat q = path.Eval(u * i / n);
    angle += QuatAngleBetween(q, previous);
    previous = q;
  }
  return angle;
}

double PathLength(const CardinalSpline& path, double u) {
  const double end = path.MaxParam();
  u = std::clamp(u, 0.0, end);
  double sum = 0;
  const int full = static_cast<int>(std::floor(u));
  for (int i = 0; i < full; ++i) sum += SegmentArc(path, i, i + 1);
  if (u > full) sum += SegmentArc(path, full, u);
  return sum;
}

double TimedTranslationParam(const CardinalSpline& path, double t, double t0, double T) {
  const double end = path.MaxParam();
  const int segments = static_cast<int>(std::lround(end));
  std::vector<double> seg(static_cast<size_t>(segments));
  double length = 0;
  for (int i = 0; i < segments; ++i) length += seg[static_cast<size_t>(i)] = SegmentArc(path, i, i + 1);
  const double f = Fraction(t, t0, T, path.loop());
  if (!path.loop() && f >= 1) return end;
  if (length <= 0) return 0;
  // Whole laps of a loop first, then the arc length s in [0, L) of this lap.
  double laps = 0;
  double s = f * length;
  if (path.loop()) {
    laps = std::floor(f);
    s = (f - laps) * length;
  }
  int i = 0;
  while (i < segments - 1 && s > seg[static_cast<size_t>(i)]) {
    s -= seg[static_cast<size_t>(i)];
    ++i;
  }
  // Bisect the segment's local parameter for the arc length s from its start.
  double a = 0, b = 1;
  if (s <= 0) {
    b = 0;
  } else if (s >= seg[static_cast<size_t>(i)]) {
    a = 1;
  } else {
    for (int it = 0; it < 60 && b - a > 1e-13; ++it) {
      const double m = 0.5 * (a + b);
      if (SegmentArc(path, i, i + m) < s) a = m; else b = m;
    }
  }
  return laps * end + i + (a >= 1 ? 1.0 : 0.5 * (a + b));
}

double TimedRotationParam(const QuatSpline& path, double t, double t0, double T) {
  return path.MaxParam() * Fraction(t, t0, T, path.loop());
}

}  // namespace guidesim
