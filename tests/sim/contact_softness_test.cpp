// The per-contact stiffness seam (issue 10, point 6): each contact carries its own push-out
// spring (World::SetContactSoftness, ContactSolver::Prepare). Closed form of the soft step
// at rest (docs/physics.md): with the warm start carrying the weight m g h per substep and
// the relax sweep taking the approach velocity to 0, the biased sweep leaves the contact
// where its spring balances gravity, a penetration of
//     d = g / omega^2,   omega = 2 pi hertz    (a spring of stiffness m_eff omega^2),
// whatever the damping ratio and the mass. Rigid contacts (60 Hz) sink 0.07 mm.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/builders.h"
#include "sim/run.h"
#include "sim/state_io.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::Advance;

// Two balls of radius 0.1 m and different masses resting on the ground, 1 m apart.
Model TwoBallsAtRest() {
  Model m = test::EmptyModel(3);
  m.bodies.push_back(test::Ground());
  m.bodies.push_back(test::SphereBody("soft", 0.1, Vec3(0, 0.1, 0)));
  Body stiff = test::SphereBody("stiff", 0.1, Vec3(1, 0.1, 0));
  stiff.density = 7800;
  m.bodies.push_back(stiff);
  return m;
}

double Depth(const World& w, size_t body) { return 0.1 - w.state().bodies[body].x.y(); }

TEST(ContactSoftness, EachContactSinksAsItsOwnSpringSays) {
  const Model m = TwoBallsAtRest();
  World w(m);
  const ContactSoftness soft{8, 1};   // 8 Hz, critically damped
  const ContactSoftness firm{20, 3};  // 20 Hz, over-damped
  w.SetContactSoftness([&](const Contact& c) { return c.body_b == 1 ? soft : firm; });
  Advance(w, 2.5);
  const double g = 9.81;
  const double expect_soft = g / std::pow(2 * kPi * 8, 2);   // 3.88 mm
  const double expect_firm = g / std::pow(2 * kPi * 20, 2);  // 0.62 mm
  EXPECT_NEAR(Depth(w, 1), expect_soft, 0.02 * expect_soft);
  EXPECT_NEAR(Depth(w, 2), expect_firm, 0.02 * expect_firm);
  EXPECT_NEAR(w.state().bodies[1].v.norm(), 0, 1e-6);
}

TEST(ContactSoftness, RigidContactsKeepTheDefaultSpring) {
  const Model m = TwoBallsAtRest();
  World w(m);
  Advance(w, 2.5);
  const double expect = 9.81 / std::pow(2 * kPi * ContactSoftness{}.hertz, 2);  // 0.0062 mm
  EXPECT_NEAR(Depth(w, 1), expect, 0.02 * expect);
  EXPECT_NEAR(Depth(w, 2), expect, 0.02 * expect);
}

// Giving every contact the rigid default through the seam changes nothing, bit for bit.
TEST(ContactSoftness, TheDefaultThroughTheSeamIsBitIdentical) {
  const Model m = TwoBallsAtRest();
  World a(m), b(m);
  b.SetContactSoftness([](const Contact&) { return ContactSoftness{}; });
  for (int k = 0; k < 200; ++k) {
    a.Step();
    b.Step();
  }
  EXPECT_EQ(EncodeState(a.state()), EncodeState(b.state()));
}

}  // namespace
}  // namespace guidesim
