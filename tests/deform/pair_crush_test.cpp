// Two deformable bodies pressed until the softer flesh is crushed (issue 11): the equal-
// pressure surface then lies on (just inside) the softer one's core, and the pressure keeps
// rising until the cores touch, instead of vanishing; flat faces pressed together push
// straight along the normal. Found on a brick (k 1e5 N/m^3, T 3 cm) dropped on a static
// cushion (k 2e4, T 10 cm): with no pressure past k_a T_a = 2000 Pa it sank onto the
// cushion's core and stayed there.
#include <gtest/gtest.h>

#include <cmath>

#include "deform/builders.h"
#include "deform/contact.h"

namespace guidesim::deform {
namespace {

using test::BoxFlesh;

// The cushion (core top at y = 0.2, rest top at 0.3) and the brick above it, pressed by d.
Patch Press(double d, double yaw_deg) {
  static const Flesh cushion = BoxFlesh(Vec3(0.4, 0.05, 0.4), 0.1, 2e4);
  static const Flesh brick = BoxFlesh(Vec3(0.12, 0.02, 0.07), 0.03, 1e5);
  Motion ma;
  ma.origin = ma.com = Vec3(0, 0.15, 0);
  Partner b;
  b.flesh = &brick;
  b.motion.rotation = Eigen::AngleAxisd(yaw_deg * kPi / 180, Vec3::UnitY()).toRotationMatrix();
  b.motion.origin = b.motion.com = Vec3(-0.2, 0.35 - d, 0.06);
  return PairPatch(cushion, ma, b, Vec3(0, -1, 0));
}

TEST(DeformPairCrush, PressureKeepsRisingPastTheSofterFlesh) {
  for (const double yaw : {0.0, 63.0}) {
    double previous = 0;
    // The cushion's flesh is crushed (k_a T_a = 2000 Pa reached) at d = 0.12 m; the cores
    // touch at d = 0.13 m.
    for (const double d : {0.02, 0.05, 0.09, 0.11, 0.12, 0.125}) {
      const Patch p = Press(d, yaw);
      ASSERT_TRUE(p.touching) << "d " << d << ", yaw " << yaw;
      EXPECT_GT(-p.force.y(), previous) << "d " << d << ", yaw " << yaw;
      previous = -p.force.y();
    }
    EXPECT_GT(previous, 80) << "yaw " << yaw;  // 91 N at d = 0.12
  }
}

TEST(DeformPairCrush, FlatFacesPushAlongTheNormalWhateverTheCentre) {
  for (const double yaw : {0.0, 63.0}) {
    for (const double d : {0.005, 0.02, 0.05, 0.12}) {
      const Patch p = Press(d, yaw);
      const double lateral = std::hypot(p.force.x(), p.force.z());
      EXPECT_LT(lateral, 0.01 * std::abs(p.force.y())) << "d " << d << ", yaw " << yaw;
    }
    // The brick's footprint does not depend on its yaw (a rectangle on a big flat face).
    EXPECT_NEAR(Press(0.05, yaw).force.y(), Press(0.05, 0).force.y(),
                0.002 * std::abs(Press(0.05, 0).force.y()));
  }
}

}  // namespace
}  // namespace guidesim::deform
