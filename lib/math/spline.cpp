#include "math/spline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace guidesim {

namespace {

// u wrapped into [0, period).
double Wrap(double u, double period) {
  if (u >= 0 && u < period) return u;
  double w = u - period * std::floor(u / period);  // cheaper than fmod, within rounding
  if (w < 0) w += period;
  if (w >= period) w -= period;
  if (!(w >= 0 && w < period)) w = 0;  // rounding at the boundary, or NaN
  return w;
}

int Mod(int i, int n) {
  const int m = i % n;
  return m < 0 ? m + n : m;
}

// Segment index and local parameter for `segments` unit segments; loop wraps, else clamps.
int LocateIn(double u, int segments, bool loop, double* s) {
  if (loop) {
    const double w = Wrap(u, segments);
    const int i = std::min(static_cast<int>(w), segments - 1);
    *s = w - i;
    return i;
  }
  if (!(u > 0)) {  // also NaN
    *s = 0;
    return 0;
  }
  if (u >= segments) {
    *s = 1;
    return segments - 1;
  }
  const int i = std::min(static_cast<int>(u), segments - 1);
  *s = u - i;
  return i;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// CardinalSpline

CardinalSpline::CardinalSpline(std::vector<Vec3> keys, double tension, bool loop)
    : keys_(std::move(keys)), tension_(tension), loop_(loop) {
  const int k = static_cast<int>(keys_.size());
  if (k < 2) throw std::invalid_argument("CardinalSpline: needs at least 2 keys");
  auto point = [&](int i) -> Vec3 {
    if (loop_) return keys_[Mod(i, k)];
    if (i < 0) return 2.0 * keys_[0] - keys_[1];
    if (i >= k) return 2.0 * keys_[k - 1] - keys_[k - 2];
    return keys_[i];
  };
  std::vector<Vec3> tangent(k);
  for (int i = 0; i < k; ++i) tangent[i] = (1.0 - tension_) * 0.5 * (point(i + 1) - point(i - 1));

  const int segs = loop_ ? k : k - 1;
  coef_.resize(segs);
  samples_.resize(static_cast<size_t>(segs) * (kSamples + 1));
  sphere_centre_.resize(segs);
  sphere_radius_.resize(segs);
  for (int i = 0; i < segs; ++i) {
    const int j = Mod(i + 1, k);
    const Vec3& p0 = keys_[i];
    const Vec3& p1 = keys_[j];
    const Vec3& m0 = tangent[i];
    const Vec3& m1 = tangent[j];
    auto& c = coef_[i];
    c[0] = p0;
    c[1] = m0;
    c[2] = 3.0 * (p1 - p0) - 2.0 * m0 - m1;
    c[3] = 2.0 * (p0 - p1) + m0 + m1;
    for (int n = 0; n <= kSamples; ++n) {
      const double s = static_cast<double>(n) / kSamples;
      samples_[static_cast<size_t>(i) * (kSamples + 1) + n] =
          c[0] + s * (c[1] + s * (c[2] + s * c[3]));
    }
    const Vec3 b[4] = {p0, p0 + m0 / 3.0, p1 - m1 / 3.0, p1};
    const Vec3 centre = 0.25 * (b[0] + b[1] + b[2] + b[3]);
    double r = 0;
    for (const Vec3& q : b) r = std::max(r, (q - centre).norm());
    sphere_centre_[i] = centre;
    // Margin for rounding in the samples and the bound.
    sphere_radius_[i] = r * (1 + 1e-12) + 1e-12 * centre.norm();
  }
}

int CardinalSpline::Locate(double u, double* s) const {
  return LocateIn(u, Segments(), loop_, s);
}

Vec3 CardinalSpline::Eval(double u) const {
  double s;
  const auto& c = coef_[Locate(u, &s)];
  return c[0] + s * (c[1] + s * (c[2] + s * c[3]));
}

Vec3 CardinalSpline::Derivative(double u) const {
  double s;
  const auto& c = coef_[Locate(u, &s)];
  return c[1] + s * (2.0 * c[2] + s * (3.0 * c[3]));
}

Vec3 CardinalSpline::SecondDerivative(double u) const {
  double s;
  const auto& c = coef_[Locate(u, &s)];
  return 2.0 * c[2] + s * (6.0 * c[3]);
}

double CardinalSpline::MaxParam() const {
  return loop_ ? static_cast<double>(keys_.size()) : static_cast<double>(keys_.size() - 1);
}

double CardinalSpline::RefineSegment(int seg, int j, const Vec3& p, double* dist2) const {
  const auto& c = coef_[seg];
  auto pos = [&](double s) { return Vec3(c[0] + s * (c[1] + s * (c[2] + s * c[3]))); };
  auto der = [&](double s) { return Vec3(c[1] + s * (2.0 * c[2] + s * (3.0 * c[3]))); };
  // g(s) = (P(s) - p) . P'(s): half the derivative of the squared distance.
  auto g = [&](double s) { return (pos(s) - p).dot(der(s)); };

  const double h = 1.0 / kSamples;
  const double sj = j * h;
  double best_s = sj;
  double best_d2 = (pos(sj) - p).squaredNorm();
  const double gj = g(sj);
  double lo, hi;
  if (gj < 0 && j < kSamples) {
    lo = sj;
    hi = (j + 1) * h;
  } else if (gj > 0 && j > 0) {
    lo = (j - 1) * h;
    hi = sj;
  } else {
    *dist2 = best_d2;
    return best_s;
  }
  double glo = g(lo), ghi = g(hi);
  if (glo < 0 && ghi > 0) {
    // Safeguarded Newton: keep g(lo) < 0 < g(hi).
    double s = 0.5 * (lo + hi);
    for (int it = 0; it < 60; ++it) {
      const Vec3 d = pos(s) - p;
      const Vec3 d1 = der(s);
      const Vec3 d2 = 2.0 * c[2] + (6.0 * s) * c[3];
      const double gs = d.dot(d1);
      if (gs == 0) break;
      if (gs < 0) lo = s; else hi = s;
      const double gp = d1.squaredNorm() + d.dot(d2);
      double next = gp > 0 ? s - gs / gp : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - s) <= 1e-15 || hi - lo <= 1e-15) {
        s = next;
        break;
      }
      s = next;
    }
    const double d2s = (pos(s) - p).squaredNorm();
    if (d2s < best_d2) {
      best_d2 = d2s;
      best_s = s;
    }
  }
  *dist2 = best_d2;
  return best_s;
}

double CardinalSpline::Nearest(const Vec3& p, double* distance) const {
  const int segs = Segments();
  // Initial bound: the nearest key.
  double best_d2 = std::numeric_limits<double>::infinity();
  double best_u = 0;
  for (int i = 0; i < static_cast<int>(keys_.size()); ++i) {
    const double d2 = (keys_[i] - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_u = i;
    }
  }
  for (int seg = 0; seg < segs; ++seg) {
    const double lb = (p - sphere_centre_[seg]).norm() - sphere_radius_[seg];
    if (lb > 0 && lb * lb >= best_d2) continue;
    const Vec3* smp = &samples_[static_cast<size_t>(seg) * (kSamples + 1)];
    int bj = 0;
    double bd2 = (smp[0] - p).squaredNorm();
    for (int n = 1; n <= kSamples; ++n) {
      const double d2 = (smp[n] - p).squaredNorm();
      if (d2 < bd2) {
        bd2 = d2;
        bj = n;
      }
    }
    double d2;
    const double s = RefineSegment(seg, bj, p, &d2);
    if (d2 < best_d2) {
      best_d2 = d2;
      best_u = seg + s;
    }
  }
  if (loop_) best_u = Wrap(best_u, MaxParam());
  if (distance) *distance = std::sqrt(best_d2);
  return best_u;
}

// ---------------------------------------------------------------------------------------------
// QuatSpline

Quat QuatSpline::Slerp(const Quat& q1, const Quat& q2, double t) {
  const Quat d = q1.conjugate() * q2;
  const Vec3 v = d.vec();
  const double s = v.norm();
  const double half = std::atan2(s, d.w());  // the 4D angle between q1 and q2, in [0, pi]
  const double f = s > 0 ? std::sin(t * half) / s : t;
  Quat e;
  e.w() = std::cos(t * half);
  e.vec() = f * v;
  return q1 * e;
}

QuatSpline::QuatSpline(std::vector<Quat> keys, bool loop, const std::vector<Vec3>& turns)
    : coarse_(std::move(keys)), loop_(loop) {
  if (coarse_.size() < 2) throw std::invalid_argument("QuatSpline: needs at least 2 keys");
  for (Quat& q : coarse_) q.normalize();
  // Intervals turned as written past 180 degrees: their pieces' keys go in between.
  const int intervals = static_cast<int>(loop_ ? coarse_.size() : coarse_.size() - 1);
  bool split = false;
  for (size_t i = 0; i < turns.size() && static_cast<int>(i) < intervals; ++i) {
    split = split || turns[i].norm() >= kPi;
  }
  keys_.clear();
  if (split) {
    for (int i = 0; i < static_cast<int>(coarse_.size()); ++i) {
      first_.push_back(static_cast<int>(keys_.size()));
      keys_.push_back(coarse_[static_cast<size_t>(i)]);
      if (i >= intervals) break;
      const Vec3 turn =
          static_cast<size_t>(i) < turns.size() ? turns[static_cast<size_t>(i)] : Vec3::Zero();
      const int m = PiecesFor(turn.norm());
      pieces_.push_back(m);
      for (int j = 1; j < m; ++j) {
        keys_.push_back(QuatFromRotationVector(turn * (static_cast<double>(j) / m)) *
                        coarse_[static_cast<size_t>(i)]);
      }
    }
    first_.resize(static_cast<size_t>(intervals));
  } else {
    keys_ = coarse_;
  }
  const int k = static_cast<int>(keys_.size());
  for (int i = 0; i < k; ++i) {
    keys_[i].normalize();
    if (i > 0 && keys_[i].dot(keys_[i - 1]) < 0) keys_[i].coeffs() = -keys_[i].coeffs();
  }
  auto key = [&](int i) -> Quat {
    if (loop_) return keys_[Mod(i, k)];
    if (i < 0) return Slerp(keys_[1], keys_[0], 2.0).normalized();
    if (i >= k) return Slerp(keys_[k - 2], keys_[k - 1], 2.0).normalized();
    return keys_[i];
  };
  auto flip_to = [](Quat q, const Quat& ref) {
    if (q.dot(ref) < 0) q.coeffs() = -q.coeffs();
    return q;
  };
  const int segs = loop_ ? k : k - 1;
  seg_.resize(segs);
  for (int i = 0; i < segs; ++i) {
    auto& q = seg_[i];
    q[1] = key(i);
    q[0] = flip_to(key(i - 1), q[1]);
    q[2] = flip_to(key(i + 1), q[1]);
    q[3] = flip_to(key(i + 2), q[2]);
  }
}

int QuatSpline::PiecesFor(double angle) {
  if (!(angle >= kPi)) return 1;
  return std::max(2, static_cast<int>(std::ceil(angle / (2 * kPi / 3) - 1e-9)));
}

int QuatSpline::Pieces(int interval) const {
  return pieces_.empty() ? 1 : pieces_[static_cast<size_t>(interval)];
}

Quat QuatSpline::Eval(double u) const {
  if (!pieces_.empty()) {  // the file's key units to the spline's, over the pieces
    double s;
    const int i = LocateIn(u, static_cast<int>(pieces_.size()), loop_, &s);
    u = first_[static_cast<size_t>(i)] + s * pieces_[static_cast<size_t>(i)];
  }
  double s;
  const auto& q = seg_[LocateIn(u, static_cast<int>(seg_.size()), loop_, &s)];
  const Quat q10 = Slerp(q[0], q[1], s + 1);
  const Quat q11 = Slerp(q[1], q[2], s);
  const Quat q12 = Slerp(q[2], q[3], s - 1);
  const Quat q20 = Slerp(q10, q11, 0.5 * (s + 1));
  const Quat q21 = Slerp(q11, q12, 0.5 * s);
  return Slerp(q20, q21, s).normalized();
}

double QuatSpline::MaxParam() const {
  return loop_ ? static_cast<double>(coarse_.size()) : static_cast<double>(coarse_.size() - 1);
}

}  // namespace guidesim
