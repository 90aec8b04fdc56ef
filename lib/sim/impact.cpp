#include "sim/impact.h"

#include <algorithm>
#include <cmath>

namespace guidesim {

namespace {

// The power law on [samples[j], samples[j + 1]]: its origin o, a point (x_r, F_r) with F_r > 0
// and its exponent m.
struct Law {
  double o = 0, xr = 0, fr = 0, m = 1;
  double Force(double x) const { return x > o ? fr * std::pow((x - o) / (xr - o), m) : 0.0; }
  // int_o^x F
  double Work(double x) const {
    return x > o ? fr * (xr - o) / (m + 1) * std::pow((x - o) / (xr - o), m + 1) : 0.0;
  }
  double Stiffness(double x) const { return x > o ? m * Force(x) / (x - o) : 0.0; }
};

constexpr double kMaxExponent = 16;

double Exponent(double o, const ForceSample& a, const ForceSample& b) {
  if (!(a.force > 0) || !(b.force > 0) || !(a.x > o) || !(b.x > a.x)) return 1;
  const double m = std::log(b.force / a.force) / std::log((b.x - o) / (a.x - o));
  return std::isfinite(m) ? std::clamp(m, 0.0, kMaxExponent) : 1.0;
}

Law SegmentLaw(const std::vector<ForceSample>& s, size_t j) {
  Law law;
  for (size_t i = 0; i <= j; ++i) {
    if (!(s[i].force > 0)) law.o = s[i].x;
  }
  const ForceSample& a = s[j];
  const ForceSample& b = s[j + 1];
  if (a.force > 0) {
    law.m = Exponent(law.o, a, b);
  } else if (j + 2 < s.size()) {
    law.m = Exponent(law.o, b, s[j + 2]);  // from the origin: the next segment's exponent
  } else {
    law.m = 1;
  }
  law.xr = b.force > 0 ? b.x : a.x;
  law.fr = b.force > 0 ? b.force : a.force;
  if (!(law.fr > 0) || !(law.xr > law.o)) law.fr = 0, law.xr = law.o + 1;
  return law;
}

}  // namespace

ImpactPrediction PredictImpact(const std::vector<ForceSample>& s, double energy, double push) {
  ImpactPrediction out;
  if (s.empty()) return out;
  out.depth = s.back().x;
  if (s.size() == 1) return out;
  const double e = std::max(energy, 0.0);
  double done = 0;  // the work up to samples[j]
  for (size_t j = 0; j + 1 < s.size(); ++j) {
    const Law law = SegmentLaw(s, j);
    const double x0 = s[j].x, x1 = s[j + 1].x;
    auto work = [&](double x) { return done + law.Work(x) - law.Work(x0) - push * (x - x0); };
    if (work(x1) >= e) {
      // The first crossing in [x0, x1]: bisection (the work need not be monotone under a push).
      double lo = x0, hi = x1;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (work(mid) >= e ? hi : lo) = mid;
      }
      out.depth = hi;
      out.stiffness = law.Stiffness(hi);
      out.exponent = law.m;
      out.reached = true;
      return out;
    }
    done = work(x1);
    out.stiffness = law.Stiffness(x1);
    out.exponent = law.m;
  }
  return out;
}

}  // namespace guidesim
