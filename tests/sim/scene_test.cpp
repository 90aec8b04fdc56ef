// The shipped scenes do what they are for.
#include <gtest/gtest.h>

#include <cstdio>
#include <initializer_list>

#include "sanitized.h"
#include "scene/loader.h"
#include "sim/world.h"

namespace guidesim {
namespace {

Model LoadShipped(const std::string& name) {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
  return r.model ? *r.model : Model{};
}

void RunToEnd(World& w) {
  const int steps = static_cast<int>(std::ceil(w.model().duration / w.model().timestep - 1e-9));
  for (int s = 0; s < steps; ++s) w.Step();
}

// Simply Implicit (paper 5.2): the ball knocks every toy off the shelf to the floor, then
// goes away along its path and ends near its last key: with deformable toys and ball (the
// paper's animation) and with every body rigid.
void ExpectEveryToyOnTheFloor(const char* scene, std::initializer_list<const char*> toys) {
  const Model m = LoadShipped(scene);
  ASSERT_FALSE(m.bodies.empty());
  World w(m);
  RunToEnd(w);
  for (const char* toy : toys) {
    const int i = m.FindBody(toy);
    ASSERT_GE(i, 0) << toy;
    const Vec3 p = w.state().bodies[static_cast<size_t>(i)].x;
    std::printf("%s ends at (%.2f, %.2f, %.2f)\n", toy, p.x(), p.y(), p.z());
    EXPECT_LT(p.y(), 0.35) << toy << " is not on the floor";  // the shelf is at 1.2 m
  }
  const int ball = m.FindBody("ball");
  const Vec3 last = m.bodies[static_cast<size_t>(ball)].translation->keys.back();
  const double d = (w.OriginPosition(static_cast<size_t>(ball)) - last).norm();
  std::printf("ball ends %.3f m from its last key\n", d);
  EXPECT_LT(d, 0.1);
}

TEST(scenes, SimplyImplicitKnocksEveryToyToTheFloor) {
  if (test::kSanitized) {
    GTEST_SKIP() << "the Release stage runs it; under the sanitizers the soft Simply Implicit "
                    "is simulated and drawn by the regress test";
  }
  ExpectEveryToyOnTheFloor("simply_implicit.yaml", {"cube", "drum", "bead", "pill", "brick"});
}

TEST(scenes, SimplyImplicitRigidKnocksEveryToyToTheFloor) {
  ExpectEveryToyOnTheFloor("simply_implicit_rigid.yaml", {"cube", "drum", "cone", "pill", "ring"});
}

}  // namespace
}  // namespace guidesim
