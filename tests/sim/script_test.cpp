// Scripts, the finite-state layer (issue 14, points 3 and 6; lib/sim/scripts.cpp, lib/scene/model.h
// Script*, docs/scene-format.md "scripts"): each event fires at the exact timestep its
// semantics say (measured independently of the scripts: the clock, the target parameter of a
// World without scripts, the contact flags, the body's fall), once; chains fire in order in
// one timestep; every action does what it says to the actuators, bodies and joints; runs and
// checkpoints are deterministic; a script that does nothing changes nothing, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "scene/loader.h"
#include "scene_text.h"
#include "sim/state_io.h"
#include "sim/telemetry.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::LoadModel;

constexpr double kG = 9.81;

// A transition and the step after which it was in World::script_log (0: the World's start).
struct Fired {
  std::int64_t step = 0;
  ScriptLogEntry e;
};

// The start's entries of a new World.
std::vector<Fired> StartLog(const World& w) {
  std::vector<Fired> log;
  for (const ScriptLogEntry& e : w.script_log()) log.push_back({w.state().step, e});
  return log;
}

// Steps `w` until `steps` steps are done (or the model's end), calling `each` after every
// step; the transitions of those steps, appended to *log.
void Advance(World& w, std::int64_t steps, std::vector<Fired>* log,
         const std::function<void()>& each = nullptr) {
  while (w.state().step < steps) {
    w.Step();
    ASSERT_FALSE(w.failed()) << w.failure();
    for (const ScriptLogEntry& e : w.script_log()) log->push_back({w.state().step, e});
    if (each) each();
  }
}

// The transitions of script `s` (start entries left out).
std::vector<Fired> Transitions(const std::vector<Fired>& log, int s = 0) {
  std::vector<Fired> out;
  for (const Fired& f : log) {
    if (f.e.script == s && f.e.from >= 0) out.push_back(f);
  }
  return out;
}

std::string Name(const Model& m, const ScriptLogEntry& e, int state) {
  return m.scripts[static_cast<size_t>(e.script)].states[static_cast<size_t>(state)].name;
}

// "from->to (event)" for messages and comparisons.
std::string Text(const Model& m, const Fired& f) {
  return (f.e.from < 0 ? std::string("^") : Name(m, f.e, f.e.from)) + "->" + Name(m, f.e, f.e.to) +
         " (" + f.e.event + ")";
}

size_t Body(const Model& m, const std::string& name) {
  const int i = m.FindBody(name);
  EXPECT_GE(i, 0) << name;
  return static_cast<size_t>(i);
}

// ---- 1. time and after -------------------------------------------------------------------

// Two scripts: `clock` (time 1.0, then after 0.3) and `slack` (time 0.2, then after 0.1: 0.3 -
// 0.2 is 0.09999999999999998 in double, the event must not slip to the next step).
const char* const kClock = R"(guidesim: 1
duration: 2
timestep: 0.02
gravity: [0, 0, 0]
bodies:
  - name: ball
    shape: {sphere: {radius: 0.1}}
    position: [0, 1, 0]
scripts:
  - name: clock
    states:
      - name: a
        transitions: [{when: {time: 1.0}, to: b}]
      - name: b
        transitions: [{when: {after: 0.3}, to: c}]
      - name: c
  - name: slack
    states:
      - name: p
        transitions: [{when: {time: 0.2}, to: q}]
      - name: q
        transitions: [{when: {after: 0.1}, to: r}]
      - name: r
)";

TEST(Script, TimeFiresInTheStepEndingAtItAndAfterExactlyThatLongAfterTheEntry) {
  const Model m = LoadModel(kClock);
  World w(m);
  std::vector<Fired> log = StartLog(w);
  ASSERT_EQ(log.size(), 2u);  // both scripts' start, at t = 0
  EXPECT_EQ(log[0].e.event, "start");
  EXPECT_EQ(log[0].e.time, 0.0);
  std::vector<int> clock_state;  // after each step
  Advance(w, m.StepCount(), &log, [&]() { clock_state.push_back(w.state().script_state[0]); });
  const std::vector<Fired> clock = Transitions(log, 0), slack = Transitions(log, 1);
  ASSERT_EQ(clock.size(), 2u);
  ASSERT_EQ(slack.size(), 2u);
  // time: 1.0 in step 50 (its end is 50 x 0.02 = 1 s), not in step 49 (0.98 s).
  EXPECT_EQ(clock[0].step, 50) << Text(m, clock[0]);
  EXPECT_EQ(clock[0].e.time, 1.0);
  EXPECT_EQ(clock[0].e.event, "time 1");
  EXPECT_EQ(clock_state[48], 0) << "still in a after step 49";
  EXPECT_EQ(clock_state[49], 1) << "in b after step 50";
  // after: 0.3 from the entry at 1.0: step 65 (1.3 s), not 64.
  EXPECT_EQ(clock[1].step, 65) << Text(m, clock[1]);
  EXPECT_EQ(clock[1].e.time, 1.3);
  EXPECT_EQ(clock[1].e.event, "after 0.3");
  EXPECT_EQ(clock_state[63], 1);
  // The slack: q entered at step 10 (0.2 s), r at step 15 (0.3 s).
  EXPECT_EQ(slack[0].step, 10);
  EXPECT_EQ(slack[1].step, 15) << "after 0.1 from 0.2 s slipped: " << slack[1].e.time;
  EXPECT_EQ(w.state().script_state[0], 2);
  EXPECT_EQ(w.state().script_state[1], 2);
  EXPECT_EQ(w.state().script_entered[0], 1.3);
}

// An `after` never holds in the timestep its state was entered, however small its delay:
// not at the times' slack (1e-9 timesteps, at which `elapsed >= delay - slack` holds with
// nothing elapsed) nor just past it. Each script's state a is entered at t = 0 and its
// `after` fires in the first step; `time: 0` leads back to a at once, whose `after` then
// waits for the next step (with a delay firing at once, the chain would go round again).
std::string TinyAfterScene(double timestep, double delay_at, double delay_past) {
  char text[1024];
  std::snprintf(text, sizeof text, R"(guidesim: 1
duration: 0.1
timestep: %.17g
gravity: [0, 0, 0]
bodies:
  - name: ball
    shape: {sphere: {radius: 0.1}}
    position: [0, 1, 0]
scripts:
  - name: at
    states:
      - name: a
        transitions: [{when: {after: %.17g}, to: b}]
      - name: b
        transitions: [{when: {time: 0}, to: a}]
  - name: past
    states:
      - name: a
        transitions: [{when: {after: %.17g}, to: b}]
      - name: b
        transitions: [{when: {time: 0}, to: a}]
)",
                timestep, delay_at, delay_past);
  return text;
}

TEST(Script, ATinyAfterDelayDoesNotFireInTheTimestepItsStateIsEntered) {
  const double dt = 0.02;
  const double slack = 1e-9 * dt;
  const Model m = LoadModel(TinyAfterScene(dt, slack, std::nextafter(slack, 1.0)));
  World w(m);
  std::vector<Fired> log = StartLog(w);
  EXPECT_TRUE(Transitions(log, 0).empty()) << "the delay of 1e-9 timesteps fired at t = 0";
  EXPECT_TRUE(Transitions(log, 1).empty()) << "the delay just past it fired at t = 0";
  Advance(w, 2, &log);
  for (int s : {0, 1}) {
    const std::vector<Fired> t = Transitions(log, s);
    // Each step: a -> b (after), then b -> a (time 0) in the same chain; a's after waits.
    ASSERT_EQ(t.size(), 4u) << "script " << s;
    for (size_t k = 0; k < t.size(); ++k) {
      EXPECT_EQ(t[k].step, static_cast<std::int64_t>(1 + k / 2)) << s << ": " << Text(m, t[k]);
      EXPECT_EQ(Text(m, t[k]).substr(0, 4), k % 2 == 0 ? "a->b" : "b->a") << Text(m, t[k]);
    }
  }
}

// ---- 2. a chain in one step --------------------------------------------------------------

const char* const kChain = R"(guidesim: 1
duration: 2
gravity: [0, 0, 0]
bodies:
  - name: ball
    shape: {sphere: {radius: 0.1}}
    mass: 1
    position: [0, 1, 0]
    actuators:
      translation: {max_force: 100, alpha: 0.2, basic_distance: 0.3, keys: [[0, 1, 0], [10, 1, 0]]}
scripts:
  - name: chain
    states:
      - name: A
        transitions: [{when: {time: 1.0}, to: B}]
      - name: B
        enter: [{set: {body: ball, max_force: 7}}]
        transitions: [{when: {time: 0.5}, to: C}]
      - name: C
        enter: [{disable: ball}]
)";

TEST(Script, AChainFiresInOneStepInOrderAndRunsEveryEnteredStatesActions) {
  const Model m = LoadModel(kChain);
  World w(m);
  std::vector<Fired> log;
  Advance(w, 49, &log);
  EXPECT_TRUE(Transitions(log).empty());
  EXPECT_GT(w.state().guidance[0].force.norm(), 0.0);
  w.Step();  // step 50: t = 1.0
  const std::vector<ScriptLogEntry>& fired = w.script_log();
  ASSERT_EQ(fired.size(), 2u);
  EXPECT_EQ(fired[0].from, 0);
  EXPECT_EQ(fired[0].to, 1);
  EXPECT_EQ(fired[0].event, "time 1");
  EXPECT_EQ(fired[1].from, 1);
  EXPECT_EQ(fired[1].to, 2);
  EXPECT_EQ(fired[1].event, "time 0.5");
  EXPECT_EQ(fired[0].time, 1.0);
  EXPECT_EQ(fired[1].time, 1.0);
  EXPECT_EQ(w.state().script_state[0], 2);
  EXPECT_EQ(w.state().script_entered[0], 1.0);
  const GuidanceState& g = w.state().guidance[0];
  EXPECT_EQ(g.max_force, 7.0) << "B's enter action ran";
  EXPECT_FALSE(g.translation_on) << "C's enter action ran";
  EXPECT_EQ(g.force, Vec3::Zero()) << "C's disable acts in the guidance of this boundary";
  EXPECT_EQ(w.DescribeTransition(fired[1]), "t = 1 s: script chain: B -> C (time 0.5)");
}

// ---- 3. key_reached and path_end ---------------------------------------------------------

// A ball along four keys 2 m apart, in zero gravity; `scripts` appended.
std::string KeysScene(const std::string& scripts) {
  return std::string(R"(guidesim: 1
duration: 4
gravity: [0, 0, 0]
bodies:
  - name: ball
    shape: {sphere: {radius: 0.1}}
    mass: 1
    position: [0, 1, 0]
    actuators:
      translation: {max_force: 30, alpha: 0.2, basic_distance: 0.3, keys: [[0, 1, 0], [2, 1, 0], [4, 1, 1], [6, 1, 1]]}
)") + scripts;
}

// The first step after which `pred` holds, or -1.
std::int64_t FirstStep(World& w, std::int64_t steps, const std::function<bool(const World&)>& pred) {
  while (w.state().step < steps) {
    w.Step();
    if (pred(w)) return w.state().step;
  }
  return -1;
}

TEST(Script, KeyReachedAndPathEndFireInTheStepWhoseEndHasTheTargetThere) {
  const Model plain = LoadModel(KeysScene(""));
  const Model m = LoadModel(KeysScene(R"(scripts:
  - name: key
    states:
      - name: a
        transitions: [{when: {key_reached: {body: ball, key: 2}}, to: b}]
      - name: b
  - name: end
    states:
      - name: a
        transitions: [{when: {path_end: ball}, to: b}]
      - name: b
)"));
  // Independently: the World without scripts.
  World ref(plain);
  const std::int64_t at2 = FirstStep(ref, plain.StepCount(), [](const World& r) {
    return r.state().guidance[0].target_u >= 2;
  });
  const std::int64_t at_end = FirstStep(ref, plain.StepCount(), [](const World& r) {
    return r.state().guidance[0].target_u >= 3;
  });
  ASSERT_GT(at2, 0);
  ASSERT_GT(at_end, at2);
  World w(m);
  std::vector<Fired> log;
  Advance(w, m.StepCount(), &log);
  const std::vector<Fired> key = Transitions(log, 0), end = Transitions(log, 1);
  ASSERT_EQ(key.size(), 1u);
  ASSERT_EQ(end.size(), 1u);
  EXPECT_EQ(key[0].e.event, "key_reached ball 2");
  EXPECT_EQ(end[0].e.event, "path_end ball");
  EXPECT_EQ(key[0].step, at2) << "key_reached at t = " << key[0].e.time << ", target_u >= 2 from t = "
                              << static_cast<double>(at2) * m.timestep;
  EXPECT_EQ(end[0].step, at_end) << "path_end at t = " << end[0].e.time
                                 << ", target_u at the last key from t = " << static_cast<double>(at_end) * m.timestep;
}

// ---- 4. contact --------------------------------------------------------------------------

// A ball guided into a static wall (no bounce: restitution 0), where it stays pressed; at
// t = 2 s a second script sends it away (set_path), at 3.5 s back into the wall. `touch`
// loops wait -> touched -> (after 0.2) -> wait, and must fire once per touch.
const char* const kWall = R"(guidesim: 1
duration: 7
gravity: [0, 0, 0]
bodies:
  - name: wall
    type: static
    shape: {box: {size: [0.2, 2, 2]}}
    position: [2, 1, 0]
    restitution: 0
  - name: ball
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [0, 1, 0]
    restitution: 0
    actuators:
      translation: {max_force: 100, alpha: 0.2, basic_distance: 0.3, keys: [[0, 1, 0], [3, 1, 0]]}
scripts:
  - name: touch
    states:
      - name: wait
        transitions: [{when: {contact: [ball, wall]}, to: touched}]
      - name: touched
        transitions: [{when: {after: 0.2}, to: wait}]
  - name: mover
    states:
      - name: pressing
        transitions: [{when: {time: 2.0}, to: away}]
      - name: away
        enter: [{set_path: {body: ball, keys: [[1.6, 1, 0], [-1, 1, 0]]}}]
        transitions: [{when: {time: 3.5}, to: back}]
      - name: back
        enter: [{set_path: {body: ball, keys: [[-1, 1, 0], [3, 1, 0]]}}]
)";

TEST(Script, ContactFiresOncePerTouchNotWhileTheContactLastsAndAgainAfterASeparation) {
  const Model m = LoadModel(kWall);
  const size_t ball = Body(m, "ball");
  World w(m);
  std::vector<Fired> log;
  std::vector<char> contact;  // in_contact after each step
  Advance(w, m.StepCount(), &log, [&]() { contact.push_back(w.in_contact(ball) ? 1 : 0); });
  // Independently: the steps in which a contact starts (in_contact false -> true).
  std::vector<std::int64_t> starts;
  for (size_t k = 0; k < contact.size(); ++k) {
    if (contact[k] && (k == 0 || !contact[k - 1])) starts.push_back(static_cast<std::int64_t>(k) + 1);
  }
  ASSERT_EQ(starts.size(), 2u) << "the scene must touch, separate and touch again";
  // The first touch lasts past several after: 0.2 loops (until the ball is sent away at 2 s).
  const std::int64_t first_end = 100;
  for (std::int64_t s = starts[0]; s <= first_end; ++s) {
    ASSERT_TRUE(contact[static_cast<size_t>(s - 1)]) << "the contact broke at step " << s;
  }
  EXPECT_LT(starts[0], first_end - 25) << "the contact must last past the after: 0.2 loop";
  std::vector<std::int64_t> fired;
  for (const Fired& f : Transitions(log, 0)) {
    if (f.e.event == "contact ball wall") fired.push_back(f.step);
  }
  EXPECT_EQ(fired, starts);
  // Each touch: wait -> touched, and 0.2 s later back to wait, once.
  const std::vector<Fired> touch = Transitions(log, 0);
  ASSERT_EQ(touch.size(), 4u);
  EXPECT_EQ(touch[1].step, starts[0] + 10);
  EXPECT_EQ(touch[3].step, starts[1] + 10);
}

// A checkpoint taken while the ball is pressed against the wall: the contact's memory is in
// the State, so the restored World does not take the lasting contact for a new one.
TEST(Script, ACheckpointInMidContactDoesNotFireTheContactAgain) {
  const Model m = LoadModel(kWall);
  World a(m);
  std::vector<Fired> log;
  Advance(a, 80, &log);  // 1.6 s: pressed since ~0.6 s, back in wait
  ASSERT_EQ(a.state().script_state[0], 0);
  ASSERT_TRUE(a.in_contact(Body(m, "ball")));
  State copy;
  ASSERT_TRUE(DecodeState(EncodeState(a.state()), m, &copy).ok());
  World b(m, std::move(copy));
  std::vector<Fired> la, lb;
  for (int n = 0; n < 30; ++n) {
    a.Step();
    b.Step();
    EXPECT_EQ(b.script_log().size(), a.script_log().size()) << "step " << a.state().step;
    ASSERT_EQ(EncodeState(a.state()), EncodeState(b.state())) << "step " << a.state().step;
  }
}

// ---- 5. path_dist ------------------------------------------------------------------------

// A ball whose translation is disabled falls under gravity from its path's first key (the
// path along x at y = 2): its path_dist is its drop. `scripts` appended.
std::string FallScene(const std::string& scripts) {
  return std::string(R"(guidesim: 1
duration: 3
bodies:
  - name: ball
    shape: {sphere: {radius: 0.1}}
    mass: 1
    position: [0, 2, 0]
    actuators:
      translation: {enabled: false, max_force: 100, alpha: 0.2, basic_distance: 0.3, keys: [[0, 2, 0], [5, 2, 0]]}
)") + scripts;
}

TEST(Script, PathDistFiresOnceThePathDistanceHasStayedAboveForThatLong) {
  const Model m = LoadModel(FallScene(R"(scripts:
  - name: watch
    states:
      - name: on_path
        transitions: [{when: {path_dist: {body: ball, above: 0.5, for: 0.3}}, to: off_path}]
      - name: off_path
)"));
  World w(m);
  std::vector<Fired> log;
  std::int64_t above_from = -1;  // the first step whose end has the ball 0.5 m below its path
  Advance(w, m.StepCount(), &log, [&]() {
    if (above_from < 0 && 2 - w.state().bodies[0].x.y() > 0.5) above_from = w.state().step;
  });
  // Free fall, symplectic Euler: the drop after N substeps of h is g h^2 N (N + 1) / 2; it
  // passes 0.5 m at 0.32 s (step 16).
  ASSERT_EQ(above_from, 16);
  const std::vector<Fired> t = Transitions(log);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].e.event, "path_dist ball above 0.5 for 0.3");
  EXPECT_EQ(t[0].step, above_from + 15) << "fired at t = " << t[0].e.time << "; above since t = "
                                        << static_cast<double>(above_from) * m.timestep;
}

// Off the path for less than `for`: nothing fires. The ball falls, then is enabled at 0.4 s and
// pulled back to its path: 0.5 m below it for 0.2 s (11 step ends), less than for: 0.3.
TEST(Script, PathDistDoesNotFireWhenThePathIsRegainedInTime) {
  const Model m = LoadModel(FallScene(R"(scripts:
  - name: watch
    states:
      - name: on_path
        transitions: [{when: {path_dist: {body: ball, above: 0.5, for: 0.3}}, to: off_path}]
      - name: off_path
  - name: rescue
    states:
      - name: falling
        transitions: [{when: {time: 0.4}, to: pulled}]
      - name: pulled
        enter: [{enable: ball}]
)"));
  World w(m);
  std::vector<Fired> log;
  double since = -1, longest = 0;
  int times_above = 0;
  Advance(w, m.StepCount(), &log, [&]() {
    const double drop = 2 - w.state().bodies[0].x.y(), t = w.state().time;
    if (drop > 0.5) {
      if (since < 0) {
        since = t;
        ++times_above;
      }
      longest = std::max(longest, t - since);
    } else {
      since = -1;
    }
  });
  EXPECT_EQ(times_above, 1);
  EXPECT_GT(longest, 0.1) << "the ball must be off its path for a while";
  EXPECT_LT(longest, 0.25) << "(for: 0.3)";
  EXPECT_LT(std::abs(2 - w.state().bodies[0].x.y()), 0.05) << "pulled back to the path";
  EXPECT_TRUE(Transitions(log, 0).empty()) << Text(m, Transitions(log, 0)[0]);
}

// ---- 6. actions --------------------------------------------------------------------------

// A ball in zero gravity along a long straight path; `extra` (body keys) and `scripts`.
std::string CruiseScene(const std::string& scripts, const std::string& gravity = "[0, 0, 0]") {
  return "guidesim: 1\nduration: 5\ngravity: " + gravity + R"(
bodies:
  - name: ball
    shape: {sphere: {radius: 0.1}}
    mass: 1
    position: [0, 1, 0]
    actuators:
      translation: {max_force: 50, alpha: 0.2, basic_distance: 0.3, keys: [[0, 1, 0], [10, 1, 0], [20, 1, 0], [30, 1, 0]]}
)" + scripts;
}

TEST(Script, DisableZeroesTheForceAndHoldsTheTargetEnableMovesItAgain) {
  const Model m = LoadModel(CruiseScene(R"(scripts:
  - name: s
    states:
      - name: run
        transitions: [{when: {time: 0.5}, to: off}]
      - name: off
        enter: [{disable: ball}]
        transitions: [{when: {time: 1.0}, to: on}]
      - name: on
        enter: [{enable: ball}]
)"));
  World w(m);
  std::vector<Fired> log;
  Advance(w, 24, &log);
  EXPECT_GT(w.state().guidance[0].force.norm(), 0.0);
  w.Step();  // step 25, t = 0.5: disabled
  ASSERT_EQ(w.state().script_state[0], 1);
  const double u_held = w.state().guidance[0].target_u;
  const Vec3 v_held = w.state().bodies[0].v;
  EXPECT_GT(u_held, 0.0);
  EXPECT_GT(v_held.norm(), 1.0) << "the ball is cruising";
  while (w.state().step < 49) {
    const GuidanceState& g = w.state().guidance[0];
    EXPECT_EQ(g.force, Vec3::Zero()) << "t = " << w.state().time;
    EXPECT_FALSE(g.force_saturated);
    EXPECT_EQ(g.target_u, u_held) << "t = " << w.state().time;
    w.Step();
    // No force in zero gravity: the ball coasts at exactly its velocity.
    EXPECT_EQ(w.state().bodies[0].v, v_held) << "t = " << w.state().time;
  }
  w.Step();  // step 50, t = 1.0: enabled
  ASSERT_EQ(w.state().script_state[0], 2);
  EXPECT_GT(w.state().guidance[0].force.norm(), 0.0);
  for (int n = 0; n < 25; ++n) w.Step();
  EXPECT_GT(w.state().guidance[0].target_u, u_held + 0.05) << "the target moves again";
}

TEST(Script, SetMaxForceClampsTheForceAtTheNewValue) {
  // Under gravity, 4 N cannot hold up a 1 kg ball: the law asks for more, the clamp gives 4.
  const Model m = LoadModel(CruiseScene(R"(scripts:
  - name: s
    states:
      - name: strong
        transitions: [{when: {time: 1.0}, to: weak}]
      - name: weak
        enter: [{set: {body: ball, max_force: 4}}]
)", "[0, -9.81, 0]"));
  World w(m);
  std::vector<Fired> log;
  double before = 0;
  Advance(w, 50, &log, [&]() {
    if (w.state().step < 50) before = std::max(before, w.state().guidance[0].force.norm());
  });
  EXPECT_GT(before, kG - 0.5) << "it held its weight before";
  int saturated = 0, steps = 0;
  Advance(w, m.StepCount(), &log, [&]() {
    const GuidanceState& g = w.state().guidance[0];
    EXPECT_LE(g.force.norm(), 4 * (1 + 1e-12)) << "t = " << w.state().time;
    EXPECT_EQ(g.max_force, 4.0);
    saturated += g.force_saturated ? 1 : 0;
    ++steps;
  });
  EXPECT_EQ(saturated, steps);
  EXPECT_NEAR(w.state().guidance[0].force.norm(), 4.0, 1e-9);
}

TEST(Script, SetBasicDistanceKeepsTheTargetAtTheNewDistanceInCruise) {
  const Model m = LoadModel(CruiseScene(R"(scripts:
  - name: s
    states:
      - name: near
        transitions: [{when: {time: 1.0}, to: far}]
      - name: far
        enter: [{set: {body: ball, basic_distance: 0.8}}]
)"));
  World w(m);
  std::vector<Fired> log;
  double lo = 1e9, hi = 0;
  auto gap = [&]() { return (w.state().guidance[0].target - w.state().bodies[0].x).norm(); };
  Advance(w, 50, &log, [&]() {
    if (w.state().time >= 0.6 && w.state().step < 50) {
      lo = std::min(lo, gap());
      hi = std::max(hi, gap());
    }
  });
  EXPECT_NEAR(lo, 0.3, 1e-6);
  EXPECT_NEAR(hi, 0.3, 1e-6);
  lo = 1e9;
  hi = 0;
  // Cruise at the new distance (the ball speeds up to 0.2 x 0.8 / 0.02 = 8 m/s: 30 m by ~4.5 s).
  Advance(w, 175, &log, [&]() {
    if (w.state().time >= 2.0) {
      lo = std::min(lo, gap());
      hi = std::max(hi, gap());
    }
  });
  EXPECT_EQ(w.state().guidance[0].basic_distance, 0.8);
  EXPECT_NEAR(lo, 0.8, 1e-6);
  EXPECT_NEAR(hi, 0.8, 1e-6);
}

TEST(Script, SetPathRestartsTheTargetAtTheNewFirstKeyAndTheBodyReachesTheNewLastKey) {
  const Model m = LoadModel(R"(guidesim: 1
duration: 7
gravity: [0, 0, 0]
bodies:
  - name: ball
    shape: {sphere: {radius: 0.1}}
    mass: 1
    position: [0, 1, 0]
    actuators:
      translation: {max_force: 50, alpha: 0.2, basic_distance: 0.3, keys: [[0, 1, 0], [2, 1, 0]]}
scripts:
  - name: s
    states:
      - name: first
        transitions: [{when: {path_end: ball}, to: pause}]
      - name: pause
        transitions: [{when: {after: 0.5}, to: second}]
      - name: second
        enter: [{set_path: {body: ball, keys: [[0, 1, 3], [2, 1, 3], [4, 1, 4]]}}]
)");
  World w(m);
  std::vector<Fired> log;
  Advance(w, m.StepCount(), &log, [&]() {
    if (w.script_log().empty() || w.state().script_state[0] != 2) return;
    // The step that entered `second`: the target at the new path's start (3.6 m from the
    // ball, far more than the basic distance: it waits there).
    const GuidanceState& g = w.state().guidance[0];
    EXPECT_EQ(g.path_slot, 0);
    EXPECT_EQ(g.target_u, 0.0);
    EXPECT_NEAR((g.target - Vec3(0, 1, 3)).norm(), 0.0, 1e-12);
    EXPECT_NE(w.CurrentPath(0), w.path(0));
  });
  ASSERT_EQ(Transitions(log).size(), 2u);
  const GuidanceState& g = w.state().guidance[0];
  EXPECT_EQ(g.target_u, 2.0);
  EXPECT_LT((w.state().bodies[0].x - Vec3(4, 1, 4)).norm(), 0.02)
      << "at " << w.state().bodies[0].x.transpose();
}

TEST(Script, SpawnMakesTheBodyAppearAtItsFilePoseThen) {
  const Model m = LoadModel(R"(guidesim: 1
duration: 2
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
  - name: late
    shape: {sphere: {radius: 0.1}}
    position: [1, 2, 0]
    velocity: [1, 0, 0]
    spawn_time: script
scripts:
  - name: s
    states:
      - name: wait
        transitions: [{when: {time: 1.0}, to: go}]
      - name: go
        enter: [{spawn: late}]
)");
  const size_t late = Body(m, "late");
  World w(m);
  EXPECT_FALSE(w.state().bodies[late].active);
  while (w.state().step < 49) {
    w.Step();
    EXPECT_FALSE(w.state().bodies[late].active) << "t = " << w.state().time;
    EXPECT_EQ(w.state().bodies[late].x, Vec3(1, 2, 0));
  }
  w.Step();  // t = 1.0: spawned, at its file pose
  EXPECT_TRUE(w.state().bodies[late].active);
  EXPECT_EQ(w.state().bodies[late].x, Vec3(1, 2, 0));
  EXPECT_EQ(w.state().bodies[late].v, Vec3(1, 0, 0));
  w.Step();  // one free step: 10 substeps of h = 2 ms, symplectic Euler
  const double h = m.timestep / m.substeps;
  EXPECT_NEAR(w.state().bodies[late].x.x(), 1 + m.timestep, 1e-12);
  EXPECT_NEAR(w.state().bodies[late].x.y(), 2 - kG * h * h * 55, 1e-12);
}

TEST(Script, BreakJointLetsTheChildFallWhileTheParentIsHeld) {
  const Model m = LoadModel(R"(guidesim: 1
duration: 2
bodies:
  - name: post
    type: static
    shape: {sphere: {radius: 0.05}}
    position: [0, 1, 0]
  - name: bob
    shape: {box: {size: [0.2, 0.4, 0.2]}}
    mass: 1
    position: [0, 0.6, 0]
joints:
  - {name: hook, type: hinge, bodies: [post, bob], anchor: [0, 0.85, 0], axis: [0, 0, 1]}
scripts:
  - name: s
    states:
      - name: hang
        transitions: [{when: {time: 1.0}, to: drop}]
      - name: drop
        enter: [{break_joint: hook}]
)");
  World w(m);
  double before = 0;
  while (w.state().step < 50) {
    w.Step();
    before = std::max(before, w.JointAnchorSeparation(0));
  }
  EXPECT_LT(before, 1e-3);
  ASSERT_EQ(w.state().script_state[0], 1);
  EXPECT_EQ(w.state().joints_broken[0], 1);
  const double y0 = w.state().bodies[1].x.y();
  std::int64_t past = -1;
  while (w.state().step < 75) {
    w.Step();
    if (past < 0 && w.JointAnchorSeparation(0) > 0.1) past = w.state().step;
  }
  // Free fall from rest: g t^2 / 2 > 0.1 m after 0.143 s, so in step 58 (t = 1.16 s).
  EXPECT_EQ(past, 58);
  const double h = m.timestep / m.substeps, n = 25.0 * m.substeps;
  EXPECT_NEAR(y0 - w.state().bodies[1].x.y(), kG * h * h * n * (n + 1) / 2, 1e-4);
}

// ---- 7. determinism ----------------------------------------------------------------------

Model Relay() {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/sync/relay.yaml");
  EXPECT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  return r.model ? std::move(*r.model) : Model{};
}

bool SameEntry(const ScriptLogEntry& a, const ScriptLogEntry& b) {
  return a.time == b.time && a.script == b.script && a.from == b.from && a.to == b.to &&
         a.event == b.event;
}

TEST(Script, TwoRunsOfTheRelayGiveTheSameTransitionsAndBytes) {
  const Model m = Relay();
  World a(m), b(m);
  std::vector<Fired> la = StartLog(a), lb = StartLog(b);
  Advance(a, m.StepCount(), &la);
  Advance(b, m.StepCount(), &lb);
  ASSERT_EQ(la.size(), lb.size());
  for (size_t k = 0; k < la.size(); ++k) {
    EXPECT_EQ(la[k].step, lb[k].step);
    EXPECT_TRUE(SameEntry(la[k].e, lb[k].e)) << Text(m, la[k]) << " vs " << Text(m, lb[k]);
  }
  EXPECT_EQ(EncodeState(a.state()), EncodeState(b.state()));
}

// A checkpoint after the first transition (the runner enabled, the striker on its set_path
// slot) continues bit for bit, with the same transitions after it.
TEST(Script, ACheckpointOfTheRelayAfterItsFirstTransitionContinuesBitForBit) {
  const Model m = Relay();
  World a(m);
  std::vector<Fired> log;
  while (Transitions(log).empty()) {
    Advance(a, a.state().step + 1, &log);
    ASSERT_LT(a.state().step, m.StepCount());
  }
  Advance(a, a.state().step + 10, &log);
  State copy;
  ASSERT_TRUE(DecodeState(EncodeState(a.state()), m, &copy).ok());
  EXPECT_EQ(copy.script_state, a.state().script_state);
  EXPECT_EQ(copy.script_entered, a.state().script_entered);
  const size_t runner = Body(m, "runner"), striker = Body(m, "striker");
  EXPECT_TRUE(copy.guidance[runner].translation_on);
  EXPECT_EQ(copy.guidance[striker].path_slot, 0);
  World b(m, std::move(copy));
  std::vector<Fired> la, lb;
  Advance(a, m.StepCount(), &la);
  Advance(b, m.StepCount(), &lb);
  ASSERT_EQ(la.size(), 2u);  // key_reached, path_end
  ASSERT_EQ(lb.size(), la.size());
  for (size_t k = 0; k < la.size(); ++k) EXPECT_TRUE(SameEntry(la[k].e, lb[k].e)) << Text(m, lb[k]);
  EXPECT_EQ(EncodeState(a.state()), EncodeState(b.state()));
}

// A checkpoint after a break_joint and while path_dist is being timed (its `since` in the
// State) continues bit for bit too.
TEST(Script, ACheckpointKeepsBrokenJointsAndPathDistTimers) {
  const Model m = LoadModel(R"(guidesim: 1
duration: 2
bodies:
  - name: post
    type: static
    shape: {sphere: {radius: 0.05}}
    position: [0, 1, 0]
  - name: bob
    shape: {sphere: {radius: 0.1}}
    mass: 1
    position: [0, 0.7, 0]
    actuators:
      translation: {enabled: false, max_force: 30, basic_distance: 0.3, keys: [[0, 0.7, 0], [1, 0.7, 0]]}
joints:
  - {name: hook, type: ball, bodies: [post, bob], anchor: [0, 0.85, 0]}
scripts:
  - name: s
    states:
      - name: hang
        transitions: [{when: {time: 0.5}, to: drop}]
      - name: drop
        enter: [{break_joint: hook}]
        transitions: [{when: {path_dist: {body: bob, above: 0.2, for: 0.3}}, to: caught}]
      - name: caught
        enter: [{enable: bob}]
)");
  World a(m);
  std::vector<Fired> log;
  Advance(a, 40, &log);  // 0.8 s: broken at 0.5, 0.2 m below the path from ~0.7 s
  ASSERT_EQ(a.state().script_state[0], 1);
  ASSERT_EQ(a.state().joints_broken[0], 1);
  ASSERT_GE(a.state().above_since[0], 0.0) << "path_dist must be being timed";
  State copy;
  ASSERT_TRUE(DecodeState(EncodeState(a.state()), m, &copy).ok());
  World b(m, std::move(copy));
  std::vector<Fired> la, lb;
  Advance(a, m.StepCount(), &la);
  Advance(b, m.StepCount(), &lb);
  ASSERT_EQ(la.size(), 1u);
  ASSERT_EQ(lb.size(), 1u);
  EXPECT_EQ(la[0].step, lb[0].step);
  EXPECT_EQ(EncodeState(a.state()), EncodeState(b.state()));
}

// ---- 8. the shipped relay ----------------------------------------------------------------

TEST(Script, TheRelayFiresEachTransitionOnceInOrderAtTheStepsItsEventsHappen) {
  const Model m = Relay();
  const size_t striker = Body(m, "striker"), runner = Body(m, "runner"), anchor = Body(m, "anchor");
  World w(m);
  std::vector<Fired> log = StartLog(w);
  std::int64_t pushed = -1, runner_key3 = -1, anchor_end = -1;
  std::vector<double> runner_force, anchor_force;  // |force| after each step
  std::vector<double> anchor_u;
  Advance(w, m.StepCount(), &log, [&]() {
    const State& s = w.state();
    const Vec3& v = s.bodies[runner].v;
    // The runner rests on the floor: only the striker can move it sideways.
    if (pushed < 0 && (v.x() != 0 || v.z() != 0)) pushed = s.step;
    if (runner_key3 < 0 && s.guidance[runner].target_u >= 3) runner_key3 = s.step;
    if (anchor_end < 0 && s.guidance[anchor].target_u >= 3) anchor_end = s.step;
    runner_force.push_back(s.guidance[runner].force.norm());
    anchor_force.push_back(s.guidance[anchor].force.norm());
    anchor_u.push_back(s.guidance[anchor].target_u);
  });
  ASSERT_EQ(log.size(), 4u);
  const char* const expected[] = {"^->approach (start)", "approach->first_leg (contact striker runner)",
                                  "first_leg->second_leg (key_reached runner 3)",
                                  "second_leg->finished (path_end anchor)"};
  for (size_t k = 0; k < 4; ++k) EXPECT_EQ(Text(m, log[k]), expected[k]);
  ASSERT_GT(pushed, 0);
  // The contact: the first timestep in which the striker pushed the runner.
  EXPECT_EQ(log[1].step, pushed) << "contact at t = " << log[1].e.time << ", runner pushed at t = "
                                 << static_cast<double>(pushed) * m.timestep;
  EXPECT_EQ(log[2].step, runner_key3) << "key_reached at t = " << log[2].e.time
                                      << ", runner's target at key 3 from t = "
                                      << static_cast<double>(runner_key3) * m.timestep;
  EXPECT_EQ(log[3].step, anchor_end) << "path_end at t = " << log[3].e.time
                                     << ", anchor's target at its end from t = "
                                     << static_cast<double>(anchor_end) * m.timestep;
  EXPECT_TRUE(log[0].step < log[1].step && log[1].step < log[2].step && log[2].step < log[3].step);
  auto at = [](const std::vector<double>& v, std::int64_t step) { return v[static_cast<size_t>(step - 1)]; };
  for (std::int64_t s = 1; s < log[1].step; ++s) ASSERT_EQ(at(runner_force, s), 0.0) << "step " << s;
  EXPECT_GT(at(runner_force, log[1].step), 0.0);
  for (std::int64_t s = 1; s < log[2].step; ++s) {
    ASSERT_EQ(at(anchor_force, s), 0.0) << "step " << s;
    ASSERT_EQ(at(anchor_u, s), 0.0) << "step " << s;
  }
  EXPECT_GT(at(anchor_force, log[2].step), 0.0);
  EXPECT_EQ(w.state().guidance[anchor].basic_distance, 0.5);
  EXPECT_EQ(w.state().guidance[anchor].max_force, 20.0);
  EXPECT_EQ(w.state().guidance[striker].path_slot, 0);
}

// ---- 9. a script that does nothing changes nothing ---------------------------------------

// The relay's bodies with `scripts` instead of its own.
std::string RelayBodies(const std::string& scripts) {
  std::ifstream in(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/sync/relay.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const size_t at = text.find("\nscripts:");
  EXPECT_NE(at, std::string::npos);
  return text.substr(0, at + 1) + scripts;
}

TEST(Script, AScriptWithoutActionsGivesTheSameTelemetryAsNoScript) {
  const Model plain = LoadModel(RelayBodies(""));
  // Never fires: the time is past the end, the anchor never moves (disabled), the striker
  // never meets it; and a second script that fires but has no actions.
  const Model inert = LoadModel(RelayBodies(R"(scripts:
  - name: idle
    states:
      - name: waiting
        transitions:
          - {when: {time: 100}, to: never}
          - {when: {contact: [striker, anchor]}, to: never}
          - {when: {key_reached: {body: anchor, key: 1}}, to: never}
          - {when: {path_end: anchor}, to: never}
          - {when: {path_dist: {body: anchor, above: 50, for: 0}}, to: never}
          - {when: {after: 50}, to: never}
      - name: never
  - name: ticking
    states:
      - name: tick
        transitions: [{when: {time: 1}, to: tock}]
      - name: tock
        transitions: [{when: {after: 0.5}, to: tick}]
)"));
  ASSERT_TRUE(plain.scripts.empty());
  ASSERT_EQ(inert.scripts.size(), 2u);
  World a(plain), b(inert);
  std::string ra, rb;
  AppendTelemetryRows(a, &ra);
  AppendTelemetryRows(b, &rb);
  ASSERT_EQ(ra, rb);
  std::vector<Fired> log;
  while (a.state().step < plain.StepCount()) {
    a.Step();
    b.Step();
    ASSERT_FALSE(a.failed() || b.failed());
    for (const ScriptLogEntry& e : b.script_log()) log.push_back({b.state().step, e});
    ra.clear();
    rb.clear();
    AppendTelemetryRows(a, &ra);
    AppendTelemetryRows(b, &rb);
    ASSERT_EQ(ra, rb) << "t = " << a.state().time;
  }
  EXPECT_TRUE(Transitions(log, 0).empty()) << Text(inert, Transitions(log, 0)[0]);
  EXPECT_GT(Transitions(log, 1).size(), 10u) << "the ticking script must fire";
}

}  // namespace
}  // namespace guidesim
