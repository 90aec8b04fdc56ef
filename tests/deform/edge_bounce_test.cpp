// An undamped deformable ball (the issue's: R 0.25 m, flesh 0.1 m, k 8e4 N/m^3, 1 kg) thrown in
// zero gravity at the edge and at the corner of a static box (issue 23, point 1): the flesh
// alone stops it and sends it back (its core never touches the box), with e = 1 to 2%. On
// main its flesh let go around the edge's bisector and its core hit the edge: e = 0.19.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/builders.h"
#include "sim/world.h"

namespace guidesim {
namespace {

constexpr double kR = 0.25, kT = 0.1, kK = 8e4;

struct Throw {
  double v_in = 0, v_out = 0;
  bool core = false;         // a core contact was reported
  bool flesh = false;        // a flesh contact was reported
  double closest = 1e9;      // the centre's closest approach to the feature (m)
};

// The ball starts at `start` moving at `v0` along -dir (dir unit, from the feature to the ball)
// and is followed until it is back past its starting distance.
Throw ThrowAt(const Vec3& feature, const Vec3& dir, double v0) {
  Model m = test::EmptyModel(2);
  m.gravity = Vec3::Zero();
  Body block = test::BoxBody("block", Vec3(1, 1, 1), Vec3(0, 0.5, 0));
  block.is_static = true;
  m.bodies.push_back(block);
  const double d0 = kR + 0.02;
  Body ball = test::SphereBody("ball", kR, feature + d0 * dir);
  ball.mass = 1;
  ball.velocity = -v0 * dir;
  Deformable d;
  d.thickness = kT;
  d.stiffness = kK;
  d.damping = 0;
  ball.deformable = d;
  m.bodies.push_back(ball);
  World w(m);
  Throw t;
  t.v_in = v0;
  std::vector<World::ContactReport> reports;
  for (int s = 0; s < 200; ++s) {
    w.Step();
    w.ContactReports(&reports);
    for (const World::ContactReport& r : reports) {
      if (r.kind == World::ContactReport::Kind::kCore) t.core = true;
      if (r.kind == World::ContactReport::Kind::kDeformable) t.flesh = true;
    }
    const Vec3 x = w.state().bodies[1].x;
    t.closest = std::min(t.closest, (x - feature).norm());
    if ((x - feature).dot(dir) > d0 + 0.01 && w.state().bodies[1].v.dot(dir) > 0) {
      t.v_out = w.state().bodies[1].v.norm();
      break;
    }
  }
  return t;
}

TEST(DeformEdgeBounce, UndampedBounceOffAnEdgeAndACornerKeepsItsSpeed) {
  struct Case {
    const char* what;
    Vec3 feature, dir;
  };
  const Case cases[] = {
      {"edge, 45 degrees", Vec3(0.5, 1, 0), Vec3(1, 1, 0).normalized()},
      {"edge, 30 degrees", Vec3(0.5, 1, 0), Vec3(std::cos(kPi / 6), std::sin(kPi / 6), 0)},
      {"corner, diagonal", Vec3(0.5, 1, 0.5), Vec3(1, 1, 1).normalized()},
  };
  for (const Case& c : cases) {
    // 2.12 m/s: the throw (1.5, 1.5, 0). A corner holds less energy than an edge: at
    // 2.12 m/s (2.25 J) its flesh is crushed and the core takes the rest (a rigid contact,
    // measured: e = 0.79), so the corner is thrown at up to 1.6 m/s.
    const bool corner = c.feature.z() != 0;
    for (const double v0 : {1.0, corner ? 1.6 : 2.1213}) {
      const Throw t = ThrowAt(c.feature, c.dir, v0);
      SCOPED_TRACE(testing::Message() << c.what << " at " << v0 << " m/s");
      std::printf("%s at %.3g m/s: e = %.4f, closest approach %.4f m (core radius %.2f), core "
                  "contact %s\n",
                  c.what, v0, t.v_out / t.v_in, t.closest, kR - kT, t.core ? "yes" : "no");
      EXPECT_TRUE(t.flesh);
      EXPECT_FALSE(t.core);
      EXPECT_GT(t.closest, kR - kT);  // the core never reached the feature
      ASSERT_GT(t.v_out, 0);
      EXPECT_NEAR(t.v_out / t.v_in, 1.0, 0.02);
    }
  }
}

}  // namespace
}  // namespace guidesim
