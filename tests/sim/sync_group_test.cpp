// Sync groups (issue 14, point 2; lib/sim/sync.cpp, docs/guidance.md "Synchronisation"): no
// member's target more than the tolerance ahead of the slowest member's progress
// p = u / rate + offset; a knocked-back member holds the others back by its own delay; the
// bird's wings beat a constant number of times per key interval of the body's path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "scene/loader.h"
#include "sim/builders.h"
#include "sim/state_io.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::EmptyModel;
using test::SphereBody;

Model LoadShipped(const std::string& relative) {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/" + relative);
  EXPECT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  return r.model ? std::move(*r.model) : Model{};
}

double Inf() { return std::numeric_limits<double>::infinity(); }

// scenes/sync/formation.yaml: the left formation is a group, the right one the same balls
// guided one by one; each middle ball is hit by the same stone at about t = 2 s.
TEST(SyncGroup, FormationSpreadStaysWithinToleranceAndTheOthersWaitTheHitOnesDelay) {
  const Model model = LoadShipped("sync/formation.yaml");
  ASSERT_EQ(model.sync_groups.size(), 1u);
  const double tol = model.sync_groups[0].tolerance;
  const std::vector<std::string> names = {"left_a", "left_b", "left_c", "right_a", "right_b", "right_c"};
  std::vector<int> idx;
  for (const std::string& n : names) idx.push_back(model.FindBody(n));
  World w(model);
  // When each ball's target first reaches key 3 (of 0..4).
  std::vector<double> key3(names.size(), Inf());
  double synced_spread = 0, free_spread = 0;
  while (w.state().step < model.StepCount()) {
    w.Step();
    ASSERT_FALSE(w.failed()) << w.failure();
    std::vector<double> u;
    for (size_t k = 0; k < idx.size(); ++k) {
      u.push_back(w.state().guidance[static_cast<size_t>(idx[k])].target_u);
      if (u[k] >= 3 && key3[k] == Inf()) key3[k] = w.state().time;
    }
    // While every synced member is on its way (a member at its end holds nobody back).
    if (*std::max_element(u.begin(), u.begin() + 3) < 4) {
      synced_spread = std::max(synced_spread, *std::max_element(u.begin(), u.begin() + 3) -
                                                  *std::min_element(u.begin(), u.begin() + 3));
    }
    if (*std::max_element(u.begin() + 3, u.end()) < 4) {
      free_spread = std::max(free_spread, *std::max_element(u.begin() + 3, u.end()) -
                                              *std::min_element(u.begin() + 3, u.end()));
    }
  }
  EXPECT_LE(synced_spread, tol + 1e-12);
  EXPECT_GT(free_spread, 3 * tol) << "the stone must knock the free ball well back";
  // The hit ball's delay, measured on the free formation against its undisturbed neighbour;
  // the synced neighbours wait that long, less what the tolerance lets them lead by
  // (tol key units of 3.5 m at the cruise speed of 0.1 x 0.5 / 0.02 = 2.5 m/s).
  const double delay = key3[4] - key3[3];
  const double lead = tol * 3.5 / 2.5, dt = model.timestep;
  EXPECT_GT(delay, 0.4);
  for (int k : {0, 2}) {
    const double held = key3[static_cast<size_t>(k)] - key3[3];
    EXPECT_NEAR(held, delay - lead, 2 * dt) << names[static_cast<size_t>(k)];
  }
  // The synced hit ball itself loses what the free one does.
  EXPECT_NEAR(key3[1] - key3[3], delay, 2 * dt);
  // All are at the end by then: the formation has re-formed.
  for (size_t k = 0; k < idx.size(); ++k) {
    EXPECT_EQ(w.state().guidance[static_cast<size_t>(idx[k])].target_u, 4.0) << names[k];
  }
}

// Three balls along x in zero gravity: keys every 2 m.
Model Line(int balls) {
  Model m = EmptyModel(4);
  m.gravity = Vec3::Zero();
  for (int b = 0; b < balls; ++b) {
    const double z = 2.0 * b;
    Body body = SphereBody("ball" + std::to_string(b), 0.2, Vec3(0, 1, z));
    body.mass = 1.0;
    TranslationActuator t;
    t.max_force = 100;
    t.alpha = 0.2;
    t.basic_distance = 0.3;
    t.keys = {Vec3(0, 1, z), Vec3(2, 1, z), Vec3(4, 1, z), Vec3(6, 1, z)};
    body.translation = t;
    m.bodies.push_back(body);
  }
  return m;
}

SyncGroup GroupOf(int balls, double tolerance) {
  SyncGroup g;
  g.name = "line";
  g.tolerance = tolerance;
  for (int b = 0; b < balls; ++b) {
    SyncMember member;
    member.actuator.body = b;
    g.members.push_back(member);
  }
  return g;
}

// A group that never binds (a huge tolerance) changes nothing, bit for bit: the group's
// code writes only the targets it holds back.
TEST(SyncGroup, AGroupThatNeverBindsLeavesTheStateBitIdentical) {
  const Model free = Line(3);
  Model grouped = Line(3);
  grouped.sync_groups.push_back(GroupOf(3, 1e6));
  grouped.bodies[1].translation->max_force = 20;  // slower than the others: they would wait
  Model free_slow = free;
  free_slow.bodies[1].translation->max_force = 20;
  World a(free_slow), b(grouped);
  for (int n = 0; n < 200; ++n) {
    a.Step();
    b.Step();
    ASSERT_EQ(EncodeState(a.state()), EncodeState(b.state())) << "step " << n;
  }
}

// A weak member (max_force 0.5 N against 100 N) sets the pace: nobody gets more than the
// tolerance ahead of it, and without the group the others are far ahead.
TEST(SyncGroup, TheSlowestMemberSetsThePace) {
  Model m = Line(3);
  m.bodies[2].translation->max_force = 0.5;
  Model grouped = m;
  grouped.sync_groups.push_back(GroupOf(3, 0.05));
  World free(m), w(grouped);
  double spread = 0, free_spread = 0;
  for (int n = 0; n < 150; ++n) {
    w.Step();
    free.Step();
    const auto& g = w.state().guidance;
    spread = std::max(spread, std::max(g[0].target_u, g[1].target_u) - g[2].target_u);
    const auto& f = free.state().guidance;
    free_spread = std::max(free_spread, f[0].target_u - f[2].target_u);
    // Targets never go back.
    EXPECT_GE(g[2].target_u, 0);
  }
  EXPECT_LE(spread, 0.05 + 1e-12);
  EXPECT_GT(free_spread, 1.0);
}

// offset: a member meant to be one key behind waits at its start until the others' progress
// is within the tolerance of 1, then keeps one key behind.
TEST(SyncGroup, AnOffsetMemberKeepsThatFarBehind) {
  Model m = Line(2);
  SyncGroup g = GroupOf(2, 0.1);
  g.members[1].offset = 1;
  m.sync_groups.push_back(g);
  World w(m);
  bool checked = false;
  for (int n = 0; n < 400; ++n) {
    w.Step();
    const double u0 = w.state().guidance[0].target_u, u1 = w.state().guidance[1].target_u;
    if (u0 < 0.85) {
      EXPECT_EQ(u1, 0.0) << "t = " << w.state().time;
    }
    if (u0 >= 1.5 && u0 < 2.9) {
      EXPECT_LE(u1 + 1 - u0, 0.1 + 1e-12);
      EXPECT_GE(u1 + 1 - u0, -0.5) << "the second is meant to follow one key behind";
      checked = true;
    }
  }
  EXPECT_TRUE(checked);
  // The first one done, the second goes on alone to its end.
  EXPECT_EQ(w.state().guidance[1].target_u, 3.0);
}

// A member whose actuator is disabled, or whose body has not appeared, holds nobody back.
TEST(SyncGroup, DisabledAndUnspawnedMembersHoldNobodyBack) {
  for (const bool disabled : {true, false}) {
    Model m = Line(3);
    if (disabled) {
      m.bodies[2].translation->enabled = false;
    } else {
      m.bodies[2].spawn_time = 100;
    }
    m.sync_groups.push_back(GroupOf(3, 0.1));
    World w(m);
    for (int n = 0; n < 300; ++n) w.Step();
    EXPECT_EQ(w.state().guidance[0].target_u, 3.0) << (disabled ? "disabled" : "unspawned");
    EXPECT_EQ(w.state().guidance[2].target_u, 0.0);
    EXPECT_EQ(w.state().guidance[2].force, Vec3::Zero());
  }
}

// The bird's wings in the body's group, beats: 2 (scenes/bird/synced.yaml): at the moment the
// body's target passes key k, each wing has beaten 2k times, within the tolerance (0.1 key
// units of the body: 0.2 beats), with or without the three balls that knock the bird about.
// Without the group (scenes/bird/balls.yaml), the beats per interval run on the wings' own
// pace and vary with the interval's length and the hits.
std::vector<double> BeatsAtKeys(const Model& model) {
  const size_t body = static_cast<size_t>(model.FindBody("body"));
  const size_t wing = static_cast<size_t>(model.FindBody("right_wing"));
  const double loop_keys = static_cast<double>(model.bodies[wing].rotation_actuator->keys.size());
  World w(model);
  std::vector<double> beats;
  int k = 1;
  double u0 = 0, r0 = 0;  // the previous timestep's body and wing parameters
  while (w.state().step < model.StepCount()) {
    w.Step();
    EXPECT_FALSE(w.failed()) << w.failure();
    const double u = w.state().guidance[body].target_u, r = w.state().guidance[wing].target_ru;
    if (u >= k) {
      // The wing's beats when the body's target was at key k exactly (linear in the step).
      const double s = u > u0 ? (k - u0) / (u - u0) : 1.0;
      beats.push_back((r0 + s * (r - r0)) / loop_keys);
      ++k;
    }
    u0 = u;
    r0 = r;
  }
  return beats;
}

TEST(SyncGroup, WingBeatsPerKeyIntervalAreConstantWithAndWithoutAHit) {
  Model hit = LoadShipped("bird/synced.yaml");
  ASSERT_EQ(hit.sync_groups.size(), 1u);
  const double beats = 2, tol = hit.sync_groups[0].tolerance;
  Model calm = hit;  // the same bird, the balls never thrown
  for (Body& b : calm.bodies) {
    if (b.name.rfind("ball", 0) == 0) b.spawn_time = 1e3;
  }
  const std::vector<double> with_hit = BeatsAtKeys(hit), without = BeatsAtKeys(calm);
  ASSERT_EQ(with_hit.size(), 5u);
  ASSERT_EQ(without.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    const double expected = beats * static_cast<double>(k + 1);
    EXPECT_NEAR(with_hit[k], expected, beats * tol + 1e-9) << "key " << k + 1 << ", hit";
    EXPECT_NEAR(without[k], expected, beats * tol + 1e-9) << "key " << k + 1 << ", calm";
  }
  // Without the group the count per interval is the wings' own: not constant.
  const std::vector<double> own = BeatsAtKeys(LoadShipped("bird/balls.yaml"));
  ASSERT_EQ(own.size(), 5u);
  double lo = own[0], hi = own[0];
  for (size_t k = 1; k < own.size(); ++k) {
    lo = std::min(lo, own[k] - own[k - 1]);
    hi = std::max(hi, own[k] - own[k - 1]);
  }
  EXPECT_GT(hi - lo, 4 * beats * tol);
}

// A checkpoint of a grouped, scripted World continues bit for bit (the scripts' part of the
// State is encoded; sim/state_io.h).
TEST(SyncGroup, ACheckpointOfTheFormationContinuesBitForBit) {
  const Model model = LoadShipped("sync/formation.yaml");
  World a(model);
  for (int n = 0; n < 110; ++n) a.Step();
  State copy;
  ASSERT_TRUE(DecodeState(EncodeState(a.state()), model, &copy).ok());
  World b(model, std::move(copy));
  for (int n = 0; n < 100; ++n) {
    a.Step();
    b.Step();
  }
  EXPECT_EQ(EncodeState(a.state()), EncodeState(b.state()));
}

}  // namespace
}  // namespace guidesim
