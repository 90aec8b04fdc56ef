// The sensor on supports (control/actuator.h, SenseExternalForce; docs/guidance.md, "On a
// support"): closed forms of the supports' share of a sensed external force.
#include <gtest/gtest.h>

#include <vector>

#include "control/actuator.h"

namespace guidesim {
namespace {

constexpr double kEps = 1e-12;

// A floor balances a weight entirely and a lift not at all; sideways it does nothing.
TEST(Sensor, AFloorBalancesWhatPushesIntoIt) {
  const std::vector<Vec3> floor = {Vec3::UnitY()};
  EXPECT_LT(UnbalancedBySupports(Vec3(0, -49.05, 0), floor).norm(), kEps);
  EXPECT_LT((UnbalancedBySupports(Vec3(0, 7, 0), floor) - Vec3(0, 7, 0)).norm(), kEps);
  EXPECT_LT((UnbalancedBySupports(Vec3(-14.7, -49, 3), floor) - Vec3(-14.7, 0, 3)).norm(), kEps);
  // The four corners of a box on the floor are one support.
  const std::vector<Vec3> corners(4, Vec3::UnitY());
  EXPECT_LT((UnbalancedBySupports(Vec3(2, -5, 1), corners) - Vec3(2, 0, 1)).norm(), kEps);
}

// A ramp of slope theta (normal (-sin, cos, 0)) balances the weight's part m g cos(theta) along
// its normal; the part down the slope, m g sin(theta), is left for the actuator.
TEST(Sensor, ARampLeavesTheSlopesPull) {
  const double theta = 0.3, mg = 20;
  const Vec3 n(-std::sin(theta), std::cos(theta), 0);
  const Vec3 left = UnbalancedBySupports(Vec3(0, -mg, 0), std::vector<Vec3>{n});
  EXPECT_NEAR(left.norm(), mg * std::sin(theta), 1e-12);
  EXPECT_NEAR(left.dot(n), 0, 1e-12);
}

// A floor and a wall (orthogonal) each take their own part; two walls face to face balance
// any push across them.
TEST(Sensor, SeveralSupports) {
  const std::vector<Vec3> corner = {Vec3::UnitY(), Vec3::UnitX()};
  EXPECT_LT((UnbalancedBySupports(Vec3(-3, -9, 2), corner) - Vec3(0, 0, 2)).norm(), kEps);
  EXPECT_LT((UnbalancedBySupports(Vec3(3, -9, 2), corner) - Vec3(3, 0, 2)).norm(), kEps);
  const std::vector<Vec3> vice = {Vec3::UnitX(), -Vec3::UnitX()};
  EXPECT_LT((UnbalancedBySupports(Vec3(5, 1, 0), vice) - Vec3(0, 1, 0)).norm(), 1e-9);
  // Two floors at 45 degrees either side of the vertical (a V groove) carry a weight.
  const double s = std::sqrt(0.5);
  const std::vector<Vec3> groove = {Vec3(s, s, 0), Vec3(-s, s, 0)};
  EXPECT_LT(UnbalancedBySupports(Vec3(0, -10, 0), groove).norm(), 1e-9);
  EXPECT_LT((FreeOfSupports(Vec3(1, 2, 3), corner) - Vec3(0, 0, 3)).norm(), kEps);
  EXPECT_LT((FreeOfSupports(Vec3(1, 2, 3), std::vector<Vec3>(3, Vec3::UnitY())) -
             Vec3(1, 0, 3)).norm(), kEps);
}

// With no support the sensor is eq 8 smoothed; on a floor it learns nothing along the normal,
// whatever it reads there, and a weight it learned in the air is the floor's.
TEST(Sensor, SenseOnAFloor) {
  const double beta = 0.02 / 0.12;
  const Vec3 e(1, -49.05, 0), raw(-14.7, 30, 0);
  EXPECT_LT((SenseExternalForce(e, raw, beta, {}) - (e + beta * (raw - e))).norm(), kEps);
  const std::vector<Vec3> floor = {Vec3::UnitY()};
  Vec3 learned = e;
  for (int k = 0; k < 1000; ++k) learned = SenseExternalForce(learned, raw, beta, floor);
  EXPECT_NEAR(learned.x(), -14.7, 1e-9);  // friction, learned
  EXPECT_EQ(learned.y(), 0);              // the weight left to the floor, nothing wound up
  // A lift learned before (a steady updraft) is kept on the floor: the floor cannot balance it.
  const Vec3 lift(0, 3, 0);
  EXPECT_EQ(SenseExternalForce(lift, Vec3(0, -100, 0), beta, floor).y(), 3);
}

}  // namespace
}  // namespace guidesim
