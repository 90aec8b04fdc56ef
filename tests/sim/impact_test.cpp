// The substep guard's impact model (sim/impact.h) against closed forms: a power law
// F = c x^m sampled at a few compressions, pressed with the energy E, stops at
// x = ((m + 1) E / c)^(1 / (m + 1)) with the stiffness m c x^(m - 1).
#include "sim/impact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace guidesim {
namespace {

std::vector<ForceSample> Sample(const std::function<double(double)>& force, double x0,
                                const std::vector<double>& xs) {
  std::vector<ForceSample> s{{x0, force(x0)}};
  for (const double x : xs) s.push_back({x, force(x)});
  return s;
}

const std::vector<double> kGeometric{0.00125, 0.0025, 0.005, 0.01};

TEST(PredictImpact, PowerLawsFromTheTouchStopWhereTheirEnergyIsSpent) {
  for (const double m : {1.0, 1.5, 2.0, 3.0, 6.0}) {
    const double c = 1e5 * std::pow(100.0, m);  // 1e5 N at 1 cm
    for (const double x_true : {0.0007, 0.002, 0.0042, 0.0093}) {
      const double energy = c * std::pow(x_true, m + 1) / (m + 1);
      const auto hit = PredictImpact(Sample([&](double x) { return c * std::pow(x, m); }, 0,
                                            kGeometric), energy, 0);
      SCOPED_TRACE(testing::Message() << "m " << m << " x " << x_true);
      ASSERT_TRUE(hit.reached);
      EXPECT_NEAR(hit.depth, x_true, 1e-9 * x_true);
      EXPECT_NEAR(hit.stiffness, m * c * std::pow(x_true, m - 1), 1e-6 * hit.stiffness);
      EXPECT_NEAR(hit.exponent, m, 1e-9);
    }
  }
}

TEST(PredictImpact, APressedStartSpendsOnlyTheEnergyBeyondIt) {
  const double c = 4e8;  // a ball: F = c x^2
  const double x0 = 0.003, x_true = 0.0061;
  const double energy = c * (std::pow(x_true, 3) - std::pow(x0, 3)) / 3;
  const auto hit = PredictImpact(
      Sample([&](double x) { return c * x * x; }, x0, {0.0045, 0.006, 0.0075, 0.01}), energy, 0);
  ASSERT_TRUE(hit.reached);
  EXPECT_NEAR(hit.depth, x_true, 1e-9);
  EXPECT_NEAR(hit.stiffness, 2 * c * x_true, 1e-6 * hit.stiffness);
}

TEST(PredictImpact, APushPressesDeeper) {
  // A flat face (F = c x) pushed by f with no closing speed stops at 2 f / c, twice its rest.
  const double c = 2e6, f = 300;
  const auto hit = PredictImpact(Sample([&](double x) { return c * x; }, 0, kGeometric), 0, f);
  ASSERT_TRUE(hit.reached);
  EXPECT_NEAR(hit.depth, 2 * f / c, 1e-9);
  EXPECT_NEAR(hit.stiffness, c, 1e-6 * c);
}

TEST(PredictImpact, ALawThatStiffensIsFollowed) {
  // Linear to 2.5 mm, then growing as x^4 (a corner reaching a face): the quadrature's
  // dF/dx at the first compression (c1) would give a depth too deep and a stiffness 8 times
  // too low.
  const double c1 = 1e5, xk = 0.0025;
  auto force = [&](double x) { return x <= xk ? c1 * x : c1 * xk * std::pow(x / xk, 4); };
  // The energy of the law up to 6 mm: c1 xk^2 / 2 + c1 xk^2 / 5 ((6/2.5)^5 - 1).
  const double x_true = 0.006;
  const double energy = c1 * xk * xk / 2 + c1 * xk * xk / 5 * (std::pow(x_true / xk, 5) - 1);
  const auto hit = PredictImpact(Sample(force, 0, kGeometric), energy, 0);
  ASSERT_TRUE(hit.reached);
  EXPECT_NEAR(hit.depth, x_true, 0.02 * x_true);
  const double k_true = 4 * force(x_true) / x_true;
  EXPECT_NEAR(hit.stiffness, k_true, 0.1 * k_true);
  EXPECT_GT(hit.stiffness, 8 * c1);
}

TEST(PredictImpact, SamplesWithNoForceMoveTheTouch) {
  // The surface is 2 mm further than the gap said: F = c (x - 0.002)^2 past it. The samples
  // place the touch at the last one with no force (1.25 mm), so the law from there is
  // steeper: a little deeper, and stiffer, never softer.
  const double c = 1e9, o = 0.002, x_true = 0.0042;
  auto force = [&](double x) { return x > o ? c * (x - o) * (x - o) : 0.0; };
  const double energy = c * std::pow(x_true - o, 3) / 3;
  const auto hit = PredictImpact(Sample(force, 0, kGeometric), energy, 0);
  ASSERT_TRUE(hit.reached);
  EXPECT_NEAR(hit.depth, x_true, 0.05 * x_true);
  const double k_true = 2 * c * (x_true - o);
  EXPECT_GE(hit.stiffness, k_true);
  EXPECT_LE(hit.stiffness, 1.25 * k_true);
}

TEST(PredictImpact, AnEnergyPastTheLastSampleIsNotReached) {
  const double c = 1e5;
  const auto hit =
      PredictImpact(Sample([&](double x) { return c * x; }, 0, kGeometric), 1e3, 0);
  EXPECT_FALSE(hit.reached);
  EXPECT_DOUBLE_EQ(hit.depth, 0.01);
  EXPECT_NEAR(hit.stiffness, c, 1e-6 * c);
}

}  // namespace
}  // namespace guidesim
