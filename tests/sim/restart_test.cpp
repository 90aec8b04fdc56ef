// All that changes lives in State (issue 10, point 1): a World made from a copy of a State
// taken at step k continues bit for bit as the World it was copied from, for the paper's
// scenes with contacts, joints and guidance. The copy goes through the checkpoint codec
// (EncodeState / DecodeState), and the states are compared as bytes.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "scene/loader.h"
#include "sanitized.h"
#include "sim/state_io.h"
#include "sim/world.h"

namespace guidesim {
namespace {

Model Load(const std::string& name) {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/" + name + ".yaml");
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
  return r.model ? *r.model : Model{};
}

bool AnyJointImpulse(const State& s) {
  for (const JointImpulse& j : s.joint_impulses) {
    if (j.linear.squaredNorm() > 0 || j.angular.squaredNorm() > 0) return true;
  }
  return false;
}

// Runs `m` to the first step at or after `min_step` where contacts warm-start (and, for a
// scene with joints, joint impulses are held), copies the state through the codec, and
// steps the original and the copy `more` steps, comparing the serialized states each step.
void ExpectRestartIsExact(const Model& m, std::int64_t min_step, std::int64_t more) {
  ASSERT_FALSE(m.bodies.empty());
  World original(m);
  while (original.state().step < min_step ||
         original.state().contact_impulses.empty() ||
         (!m.joints.empty() && !AnyJointImpulse(original.state()))) {
    original.Step();
    ASSERT_FALSE(original.failed()) << original.failure();
    ASSERT_LT(original.state().step, m.StepCount()) << "no step with contacts and joints";
  }
  const std::string saved = EncodeState(original.state());
  State copy;
  const Status st = DecodeState(saved, m, &copy);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(EncodeState(copy), saved);  // the codec is exact
  World restored(m, copy);
  for (std::int64_t k = 0; k < more && original.state().step < m.StepCount(); ++k) {
    original.Step();
    restored.Step();
    const std::string a = EncodeState(original.state()), b = EncodeState(restored.state());
    ASSERT_EQ(a.size(), b.size()) << "step " << original.state().step;
    ASSERT_TRUE(a == b) << "the restored world differs at step " << original.state().step;
  }
}

TEST(Restart, BirdHitByBallsContinuesBitForBit) {
  // Two hinges, guidance of the body and its wings, balls thrown at it.
  ExpectRestartIsExact(Load("bird/balls"), 100, 1000);
}

TEST(Restart, SimplyImplicitContinuesBitForBit) {
  // Under the sanitizers (60 s whole) 100 steps after the restore instead of 1000.
  ExpectRestartIsExact(Load("simply_implicit"), 200, test::SanitizedShare(1000, 10));
}

TEST(Restart, KnockdownContinuesBitForBit) {
  ExpectRestartIsExact(Load("knockdown"), 60, 1000);
}

// The test can fail: a World restored without the warm-start impulses (as it was when they
// lived in the solver) does not continue the same way.
TEST(Restart, WithoutTheWarmStartImpulsesTheRunDiffers) {
  const Model m = Load("knockdown");
  World original(m);
  auto pushing = [](const State& s) {
    int n = 0;
    for (const ContactImpulse& c : s.contact_impulses) n += c.lambda_n > 0 ? 1 : 0;
    return n;
  };
  while (pushing(original.state()) < 4) {
    original.Step();
    ASSERT_LT(original.state().step, m.StepCount());
  }
  State copy = original.state();
  copy.contact_impulses.clear();
  World restored(m, copy);
  original.Step();
  restored.Step();
  EXPECT_NE(EncodeState(original.state()), EncodeState(restored.state()));
}

TEST(StateCodec, RefusesAStateOfAnotherScene) {
  const Model knockdown = Load("knockdown"), bird = Load("bird/balls");
  World w(knockdown);
  State s;
  const Status st = DecodeState(EncodeState(w.state()), bird, &s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "simulation state has " + std::to_string(knockdown.bodies.size()) +
                              " bodies, the scene " + std::to_string(bird.bodies.size()));
}

TEST(StateCodec, EveryTruncationIsRefused) {
  const Model m = Load("bird/balls");
  World w(m);
  for (int k = 0; k < 150; ++k) w.Step();
  const std::string bytes = EncodeState(w.state());
  for (size_t n = 0; n < bytes.size(); ++n) {
    State s;
    EXPECT_FALSE(DecodeState(std::string_view(bytes).substr(0, n), m, &s).ok()) << n;
  }
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// A restored state is checked before its first step, as one made at t = 0 is: a checkpoint
// whose numbers are broken never reaches the frames.
TEST(Restart, ABrokenRestoredStateStopsBeforeItsFirstStep) {
  const Model m = Load("knockdown");
  World original(m);
  for (int k = 0; k < 10; ++k) original.Step();
  State copy = original.state();
  for (size_t i = 0; i < copy.bodies.size(); ++i) {
    if (!m.bodies[i].is_static) {
      copy.bodies[i].v.x() = std::numeric_limits<double>::infinity();
      break;
    }
  }
  World restored(m, copy);
  const std::int64_t substeps = restored.state().substep;
  restored.Step();
  ASSERT_TRUE(restored.failed());
  EXPECT_NE(restored.failure().find("became non-finite at t = 0.2 s"), std::string::npos)
      << restored.failure();
  EXPECT_EQ(restored.state().substep, substeps);  // no substep ran
}

}  // namespace
}  // namespace guidesim
