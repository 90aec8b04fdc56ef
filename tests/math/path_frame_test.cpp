// PathFrameOrientation (math/path_frame.h, scene key face_path): the body's forward on the
// path's tangent, its up on the world's up made perpendicular, and the roll of a coordinated
// turn, phi = bank atan(v^2 kappa / g), from closed forms: a straight line, a circle, a climb
// straight up, a stop.
#include "math/path_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace guidesim {
namespace {

const Vec3 kForward(0, 0, 1), kUp(0, 1, 0), kWorldUp(0, 1, 0);

TEST(PathFrame, AStraightLineTurnsTheNoseOntoIt) {
  const CardinalSpline line({Vec3(0, 1, 0), Vec3(10, 1, 0)}, 0, false);
  for (double u : {0.0, 0.3, 1.0}) {
    const Quat q = PathFrameOrientation(line, u, kForward, kUp, kWorldUp, 1.0, 5, 9.81,
                                        Quat::Identity());
    EXPECT_LT((q * kForward - Vec3::UnitX()).norm(), 1e-12) << u;
    EXPECT_LT((q * kUp - Vec3::UnitY()).norm(), 1e-12) << "no curvature, no roll";
  }
  // Another body frame: its nose +x, its up +z.
  const Quat q = PathFrameOrientation(line, 0.5, Vec3::UnitX(), Vec3::UnitZ(), kWorldUp, 0, 5,
                                      9.81, Quat::Identity());
  EXPECT_LT((q * Vec3::UnitX() - Vec3::UnitX()).norm(), 1e-12);
  EXPECT_LT((q * Vec3::UnitZ() - Vec3::UnitY()).norm(), 1e-12);
}

// A circle of radius R through 16 keys (a loop in the ground plane), travelled
// counter-clockwise seen from above: at each key the nose is on the circle's tangent (the
// Catmull-Rom tangent there is the chord (P(i+1) - P(i-1)) / 2, the tangent by symmetry), and
// the up is tilted towards the centre by bank atan(v^2 kappa / g), kappa the spline's own
// curvature there. Where a segment starts, P'' = 4 P(i+1) - 5 P(i) + 2 P(i-1) - P(i+2) (the
// Catmull-Rom curve is C1, not C2, at its keys), whose inward part is R (5 + cos 2D - 6 cos D)
// for D = 2 pi / 16, and |P'| = R sin D: kappa = (5 + cos 2D - 6 cos D) / (R sin^2 D), 1.12 / R.
TEST(PathFrame, ACircleBanksIntoTheTurn) {
  const double R = 5, v = 6, g = 9.81;
  std::vector<Vec3> keys;
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * M_PI * i / 16;
    keys.emplace_back(R * std::cos(a), 1, -R * std::sin(a));  // counter-clockwise from +y
  }
  const CardinalSpline circle(keys, 0, true);
  for (const double bank : {0.0, 0.5, 1.0}) {
    const double D = 2 * M_PI / 16;
    const double kappa = (5 + std::cos(2 * D) - 6 * std::cos(D)) / (R * std::sin(D) * std::sin(D));
    const double phi = bank * std::atan(v * v * kappa / g);
    for (int i = 0; i < 16; ++i) {
      const double a = 2 * M_PI * i / 16;
      const Vec3 tangent(-std::sin(a), 0, -std::cos(a));
      const Vec3 inward(-std::cos(a), 0, std::sin(a));
      const Quat q = PathFrameOrientation(circle, i, kForward, kUp, kWorldUp, bank, v, g,
                                          Quat::Identity());
      EXPECT_LT((q * kForward - tangent).norm(), 1e-9) << "key " << i;
      const Vec3 up = q * kUp;
      EXPECT_NEAR(std::atan2(up.dot(inward), up.y()), phi, 1e-9)
          << "bank " << bank << ", key " << i;
      EXPECT_NEAR(up.dot(tangent), 0, 1e-9);
    }
  }
}

TEST(PathFrame, StraightUpTheUpComesFromThePreviousOrientation) {
  const CardinalSpline climb({Vec3(0, 0, 0), Vec3(0, 5, 0)}, 0, false);
  // The previous orientation's up (+z here) lends the roll.
  const Quat previous(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));  // its up y -> z
  const Quat q = PathFrameOrientation(climb, 0.5, kForward, kUp, kWorldUp, 0, 5, 9.81, previous);
  EXPECT_LT((q * kForward - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_LT((q * kUp - Vec3::UnitZ()).norm(), 1e-12);
  // A previous whose up is along the climb too (the identity: up +y): nothing to go by, it
  // is kept.
  const Quat kept = PathFrameOrientation(climb, 0.5, kForward, kUp, kWorldUp, 0, 5, 9.81,
                                         Quat::Identity());
  EXPECT_EQ(kept.coeffs(), Quat::Identity().coeffs());
}

TEST(PathFrame, AStopKeepsThePreviousOrientation) {
  const CardinalSpline still({Vec3(1, 1, 1), Vec3(1, 1, 1)}, 0, false);
  const Quat previous(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Quat q = PathFrameOrientation(still, 0.5, kForward, kUp, kWorldUp, 1, 5, 9.81, previous);
  EXPECT_EQ(q.coeffs(), previous.coeffs());
}

}  // namespace
}  // namespace guidesim
