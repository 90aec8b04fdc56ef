// The NaN and explosion guard at the step boundary (World::CheckHealth): a non-finite or
// absurdly fast body stops the world with a message that names it and the time, and the
// observer (which makes the frames) never sees the broken state.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "collision/collision.h"
#include "sim/builders.h"
#include "sim/frames.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::EmptyModel;
using test::SphereBody;

TEST(guard, NonFiniteBodyStopsTheWorld) {
  Model m = EmptyModel(2);
  m.bodies.push_back(SphereBody("calm", 0.1, Vec3(5, 0, 0)));
  Body bad = SphereBody("ball", 0.1, Vec3(0, 0, 0));
  bad.velocity = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  m.bodies.push_back(bad);
  World w(m);
  int observed = 0;
  w.Step([&](const std::vector<BodyState>&, double, const State&) { ++observed; });
  ASSERT_TRUE(w.failed());
  EXPECT_EQ(w.failure(), "body 'ball' became non-finite at t = 0 s");  // checked before the step
  EXPECT_EQ(observed, 0);
  const double t = w.state().time;
  w.Step();  // does nothing more
  EXPECT_EQ(w.state().time, t);
}

TEST(guard, RunawaySpeedStopsTheWorldAtTheRightTime) {
  // Gravity of 1e4 m/s^2 from rest: past 1e6 m/s at t = 100 s (the first substep after it).
  Model m = EmptyModel(200);
  m.gravity = Vec3(0, -1e4, 0);
  m.bodies.push_back(SphereBody("rock", 0.1, Vec3(0, 0, 0)));
  World w(m);
  int frames = 0;
  const bool ok = RunFrames(w, 0, m.FrameCount() - 1, [&](const FrameSnapshot& f) {
    const std::vector<BodyPose>& p = f.poses;
    EXPECT_TRUE(p[0].position.allFinite());
    EXPECT_LT(std::abs(p[0].position.y()), 0.5 * 1e4 * 100.0 * 100.0 * 1.001);
    ++frames;
    return true;
  });
  EXPECT_FALSE(ok);
  ASSERT_TRUE(w.failed());
  EXPECT_EQ(w.failure().rfind("body 'rock' moved too fast at t = 100.002 s (1000020 m/s", 0), 0u)
      << w.failure();
  EXPECT_EQ(frames, 3001);  // frames 0..3000 (t <= 100 s) were sound and shown
}

// 3000 spheres placed at one point: 4.5 million pairs, each a contact, took 94 s and 2.9 GB
// for 5 timesteps. The pair budget of collision detection (64 per shape) refuses it at the
// first timestep, naming a pair.
TEST(guard, BodiesPiledAtOnePointAreRefused) {
  Model m = EmptyModel(0.1);
  for (int i = 0; i < 3000; ++i) {
    m.bodies.push_back(SphereBody("s" + std::to_string(i), 0.1, Vec3(0, 1, 0)));
  }
  World w(m);
  w.Step();
  ASSERT_TRUE(w.failed());
  EXPECT_EQ(w.failure(),
            "collision detection stopped at t = 0 s: more than 196096 pairs of shapes touching "
            "or near each other (the limit is 64 per shape, plus 4096): are bodies placed inside "
            "each other? ('s0' and 's2999' are one such pair)");
  EXPECT_EQ(w.state().step, 0);
}

// A real pile stays well inside the budget: 1000 boxes in a 10 x 10 x 10 block, touching.
TEST(guard, DensePileIsWithinThePairBudget) {
  Model m = EmptyModel(0.2);
  m.bodies.push_back(test::Ground());
  for (int x = 0; x < 10; ++x) {
    for (int y = 0; y < 10; ++y) {
      for (int z = 0; z < 10; ++z) {
        m.bodies.push_back(test::BoxBody("b" + std::to_string(x * 100 + y * 10 + z),
                                         Vec3(0.5, 0.5, 0.5),
                                         Vec3(0.5 * x, 0.25 + 0.5 * y, 0.5 * z)));
      }
    }
  }
  World w(m);
  for (int i = 0; i < 3; ++i) w.Step();
  EXPECT_FALSE(w.failed()) << w.failure();
}

// Collision detection itself takes a non-finite pose without undefined behaviour (the sanitized
// build checks: the hash grid cast NaN bounds to int).
TEST(guard, CollisionDetectionTakesANonFinitePose) {
  Model m = EmptyModel(1);
  m.bodies.push_back(SphereBody("a", 0.1, Vec3(0, 0, 0)));
  m.bodies.push_back(SphereBody("b", 0.1, Vec3(0.15, 0, 0)));
  m.bodies.push_back(SphereBody("c", 0.1, Vec3(5, 0, 0)));
  CollisionWorld collision(m);
  std::vector<CollisionPose> poses(3);
  poses[0].position = Vec3(0, 0, 0);
  poses[1].position = Vec3(0.15, 0, 0);
  poses[2].position = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  std::vector<Contact> contacts;
  EXPECT_TRUE(collision.FindContacts(poses, ContactQuery{}, &contacts).ok());
  ASSERT_FALSE(contacts.empty());  // a and b still touch
  EXPECT_EQ(contacts[0].body_a, 0);
  EXPECT_EQ(contacts[0].body_b, 1);
}

TEST(guard, SoundWorldNeverFails) {
  Model m = EmptyModel(2);
  m.bodies.push_back(test::Ground());
  m.bodies.push_back(SphereBody("ball", 0.1, Vec3(0, 1, 0)));
  World w(m);
  for (int i = 0; i < 100; ++i) w.Step();
  EXPECT_FALSE(w.failed());
  EXPECT_EQ(w.failure(), "");
}

}  // namespace
}  // namespace guidesim
