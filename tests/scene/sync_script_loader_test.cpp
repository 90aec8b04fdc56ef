// Tests of the scene reader's sync groups and scripts (guidesim issue 14, points 2-4;
// docs/scene-format.md, "sync_groups" and "scripts"): `spawn_time: script`, the actuators'
// `enabled`, joint names, and every error and warning of the two new top-level keys, each at
// its line and column; a scene with every key reads into the expected Model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/loader.h"
#include "scene/model.h"
#include "scene_text.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

constexpr double kEps = 1e-12;

// The 1-based line and column of the `nth` occurrence (1 = the first) of `needle` in `text`,
// counting from `from`.
struct At {
  int line = 0;
  int col = 0;
};
At Find(const std::string& text, const std::string& needle, int nth = 1, size_t from = 0) {
  size_t pos = std::string::npos;
  for (int i = 0; i < nth; ++i) {
    pos = text.find(needle, from);
    if (pos == std::string::npos) break;
    from = pos + 1;
  }
  EXPECT_NE(pos, std::string::npos) << needle;
  if (pos == std::string::npos) return {};
  const size_t line_start = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
  At at;
  at.line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  at.col = static_cast<int>(pos - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return at;
}

// Where a test's own lines start: after kBodies when the text starts with it.
size_t OwnLines(const std::string& text);

// Exactly one error, at the `nth` occurrence of `needle` in the test's own lines (after
// kBodies), containing `message`.
std::string ExpectErrorAt(const std::string& text, const std::string& needle,
                          const std::string& message, int nth = 1) {
  const At at = Find(text, needle, nth, OwnLines(text));
  return test::ExpectOneError(text, at.line, at.col, message, /*substring=*/true);
}

// Loads with no error and exactly one warning, at `needle`'s line, containing `message`.
void ExpectOneWarning(const std::string& text, const std::string& needle,
                      const std::string& message) {
  const LoadResult r = test::LoadText(text);
  ASSERT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  ASSERT_EQ(r.diagnostics.WarningTotal(), 1) << r.diagnostics.FormatWarnings();
  const Diagnostic& d = r.diagnostics.Warnings()[0];
  const At at = Find(text, needle, 1, needle == "script\n" ? 0 : OwnLines(text));
  EXPECT_EQ(d.loc.line, at.line) << r.diagnostics.FormatWarnings();
  EXPECT_EQ(d.loc.col, at.col) << r.diagnostics.FormatWarnings();
  EXPECT_NE(d.message.find(message), std::string::npos) << d.message;
}

// Bodies for every kind of reference: `lead` an open translation (3 keys), `ring` a looped
// translation (4 keys) and rotation (2 keys), `synced` a rotation with sync: translation,
// `facer` one with face_path, `plain` no actuators, `late` spawned by a script, `thrown` at
// 1 s; the joint `tether`.
const std::string kBodies = R"(guidesim: 1
duration: 2
bodies:
  - name: lead
    shape: {sphere: {radius: 0.2}}
    actuators:
      translation: {max_force: 20, basic_distance: 0.5, keys: [[0, 1, 0], [1, 1, 0], [2, 1, 0]]}
  - name: ring
    shape: {sphere: {radius: 0.2}}
    actuators:
      translation: {max_force: 20, basic_distance: 0.5, loop: true, keys: [[0, 1, 0], [1, 1, 0], [1, 1, 1], [0, 1, 1]]}
      rotation: {max_torque: 2, basic_angle: 10, loop: true, keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90}]}
  - name: synced
    shape: {box: {size: [0.2, 0.2, 0.2]}}
    actuators:
      translation: {max_force: 20, basic_distance: 0.5, keys: [[0, 1, 0], [1, 1, 0]]}
      rotation: {max_torque: 2, basic_angle: 10, sync: translation, keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90}]}
  - name: facer
    shape: {box: {size: [0.2, 0.2, 0.2]}}
    actuators:
      translation: {max_force: 20, basic_distance: 0.5, keys: [[0, 1, 0], [1, 1, 0]]}
      rotation: {max_torque: 2, basic_angle: 10, face_path: {}}
  - name: plain
    shape: {sphere: {radius: 0.2}}
  - name: late
    shape: {sphere: {radius: 0.2}}
    spawn_time: script
  - name: thrown
    shape: {sphere: {radius: 0.2}}
    spawn_time: 1
joints:
  - {name: tether, type: ball, bodies: [lead, plain], anchor: [0, 1, 0]}
)";

size_t OwnLines(const std::string& text) {
  return text.compare(0, kBodies.size(), kBodies) == 0 ? kBodies.size() : 0;
}

// kBodies with the sync group lines `groups` (under `sync_groups:`).
std::string Groups(const std::string& groups) { return kBodies + "sync_groups:\n" + groups; }

// kBodies with one script `relay` of the state lines `states` (under `states:`), and a
// second script `spawner` that spawns `late` (so that no warning says it never appears).
std::string ScriptScene(const std::string& states) {
  return kBodies + "scripts:\n  - name: relay\n    states:\n" + states +
         "  - name: spawner\n    states:\n      - {name: s, enter: [{spawn: late}]}\n";
}

// One state `s` whose `enter` is the flow list item `action`.
std::string Action(const std::string& action) {
  return ScriptScene("      - {name: s, enter: [" + action + "]}\n");
}

// States `a` (initial) with the transition `{when: EVENT, to: b}`, and `b`.
std::string Event(const std::string& event) {
  return ScriptScene("      - {name: a, transitions: [{when: " + event +
                     ", to: b}]}\n"
                     "      - {name: b}\n");
}

// ---- defaults, body, actuator and joint keys ---------------------------------------------

TEST(sync_script_loader, DefaultsLeaveEveryExistingSceneAsItWas) {
  const Model m = test::LoadModel(R"(guidesim: 1
duration: 2
bodies:
  - name: ball
    shape: {sphere: {radius: 0.2}}
    actuators:
      translation: {max_force: 20, basic_distance: 0.5, keys: [[0, 1, 0], [1, 1, 0]]}
      rotation: {max_torque: 2, basic_angle: 10, keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90}]}
  - name: other
    shape: {sphere: {radius: 0.2}}
joints:
  - {type: ball, bodies: [ball, other], anchor: [0, 1, 0]}
)");
  ASSERT_EQ(m.bodies.size(), 2u);
  EXPECT_FALSE(m.bodies[0].spawn_by_script);
  EXPECT_TRUE(m.bodies[0].translation->enabled);
  EXPECT_TRUE(m.bodies[0].rotation_actuator->enabled);
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_EQ(m.joints[0].name, "");
  EXPECT_TRUE(m.sync_groups.empty());
  EXPECT_TRUE(m.scripts.empty());
  EXPECT_EQ(m.script_path_count, 0);
  EXPECT_EQ(m.script_rotation_path_count, 0);
}

TEST(sync_script_loader, SpawnTimeScriptIsRead) {
  const Model m = test::LoadModel(ScriptScene("      - {name: s}\n"));
  const int late = m.FindBody("late");
  ASSERT_GE(late, 0);
  EXPECT_TRUE(m.bodies[static_cast<size_t>(late)].spawn_by_script);
  EXPECT_DOUBLE_EQ(m.bodies[static_cast<size_t>(late)].spawn_time, 0);
  ASSERT_TRUE(m.bodies[static_cast<size_t>(late)].spawn_time_loc);
  EXPECT_FALSE(m.bodies[static_cast<size_t>(m.FindBody("thrown"))].spawn_by_script);
}

TEST(sync_script_loader, SpawnTimeOtherStringIsAnError) {
  const std::string text =
      "guidesim: 1\nduration: 2\nbodies:\n  - name: ball\n"
      "    shape: {sphere: {radius: 1}}\n    spawn_time: scripted\n";
  ExpectErrorAt(text, "scripted", "body 'ball': spawn_time must be a number (got scripted)");
}

TEST(sync_script_loader, SpawnByScriptBodyNoScriptSpawnsIsAWarning) {
  const std::string text = kBodies;  // `late` and no scripts at all
  ExpectOneWarning(text, "script\n",
                   "body 'late': spawn_time is script, but the body never appears: no script "
                   "spawns it");
}

TEST(sync_script_loader, EnabledIsReadOnBothActuators) {
  const Model m = test::LoadModel(R"(guidesim: 1
duration: 2
bodies:
  - name: ball
    shape: {sphere: {radius: 0.2}}
    actuators:
      translation: {max_force: 20, basic_distance: 0.5, enabled: false, keys: [[0, 1, 0], [1, 1, 0]]}
      rotation: {max_torque: 2, basic_angle: 10, enabled: false, keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90}]}
)");
  ASSERT_EQ(m.bodies.size(), 1u);
  EXPECT_FALSE(m.bodies[0].translation->enabled);
  EXPECT_FALSE(m.bodies[0].rotation_actuator->enabled);
}

TEST(sync_script_loader, EnabledMustBeABoolean) {
  const std::string text = R"(guidesim: 1
duration: 2
bodies:
  - name: ball
    shape: {sphere: {radius: 0.2}}
    actuators:
      translation: {max_force: 20, basic_distance: 0.5, enabled: no, keys: [[0, 1, 0], [1, 1, 0]]}
)";
  ExpectErrorAt(text, "no,",
                "body 'ball': actuators.translation.enabled must be true or false (got no)");
}

TEST(sync_script_loader, JointNameIsReadAndNamesTheJointInMessages) {
  const Model m = test::LoadModel(ScriptScene("      - {name: s}\n"));
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_EQ(m.joints[0].name, "tether");
  std::string text = kBodies;
  text.replace(text.find("anchor: [0, 1, 0]}"), 18, "anchor: [0, 1, 0], cone: 0}");
  ExpectErrorAt(text, "0}\n", "joint 'tether': cone must be in (0, 180] (got 0)");
}

TEST(sync_script_loader, JointNameMustBeANameAndUnique) {
  const std::string dup = kBodies + "  - {name: tether, type: fixed, bodies: [lead, thrown]}\n";
  ExpectErrorAt(dup, "tether",
                "'tether' is already used by another joint (first at line " +
                    std::to_string(Find(dup, "tether").line) + ")");
  const std::string bad = kBodies + "  - {name: a/b, type: fixed, bodies: [lead, thrown]}\n";
  ExpectErrorAt(bad, "a/b",
                "joints[1]: name must be a joint name of only letters, digits, _ and - (got a/b)");
}

// ---- sync groups -------------------------------------------------------------------------

TEST(sync_script_loader, GroupReadsMembersOffsetsRatesAndBeats) {
  const Model m = test::LoadModel(Groups(R"(  - name: flock
    tolerance: 0.25
    members:
      - lead
      - {body: ring, offset: 0.5}
      - {body: ring, actuator: rotation, beats: 3}
  - name: pair
    members: [{body: synced, rate: 2}, facer]
)"));
  ASSERT_EQ(m.sync_groups.size(), 2u);
  const SyncGroup& g = m.sync_groups[0];
  EXPECT_EQ(g.name, "flock");
  EXPECT_DOUBLE_EQ(g.tolerance, 0.25);
  ASSERT_EQ(g.members.size(), 3u);
  EXPECT_EQ(g.members[0].actuator.body, m.FindBody("lead"));
  EXPECT_EQ(g.members[0].actuator.kind, ActuatorKind::kTranslation);
  EXPECT_DOUBLE_EQ(g.members[0].offset, 0);
  EXPECT_DOUBLE_EQ(g.members[0].rate, 1);
  EXPECT_EQ(g.members[1].actuator.body, m.FindBody("ring"));
  EXPECT_DOUBLE_EQ(g.members[1].offset, 0.5);
  EXPECT_EQ(g.members[2].actuator.kind, ActuatorKind::kRotation);
  EXPECT_DOUBLE_EQ(g.members[2].rate, 3 * 2);  // beats x the rotation's 2 keys
  const SyncGroup& p = m.sync_groups[1];
  EXPECT_DOUBLE_EQ(p.tolerance, 0.1);  // the default
  ASSERT_EQ(p.members.size(), 2u);
  EXPECT_DOUBLE_EQ(p.members[0].rate, 2);
  EXPECT_EQ(p.members[1].actuator.body, m.FindBody("facer"));
}

TEST(sync_script_loader, GroupNameIsRequiredAndUnique) {
  const std::string missing = Groups("  - {members: [lead, ring]}\n");
  ExpectErrorAt(missing, "{members", "sync_groups[0]: missing required key 'name'");
  const std::string dup = Groups(
      "  - {name: g, members: [lead, ring]}\n"
      "  - {name: g, members: [synced, facer]}\n");
  ExpectErrorAt(dup, "g,",
                "sync group 'g': name 'g' is already used by another sync group (first at line " +
                    std::to_string(Find(dup, "g,").line) + ")",
                2);
  const std::string bad = Groups("  - {name: \"a b\", members: [lead, ring]}\n");
  ExpectErrorAt(bad, "\"a b\"", "must be a sync group name of only letters, digits, _ and -");
}

TEST(sync_script_loader, GroupToleranceMustBePositiveAndAtMostTheLimit) {
  const std::string zero = Groups("  - {name: g, tolerance: 0, members: [lead, ring]}\n");
  ExpectErrorAt(zero, "0,", "sync group 'g': tolerance must be > 0 (got 0)");
  const std::string huge = Groups("  - {name: g, tolerance: 2e6, members: [lead, ring]}\n");
  ExpectErrorAt(huge, "2e6", "sync group 'g': tolerance must be at most 1e+06 key units (got 2e6)");
}

TEST(sync_script_loader, GroupNeedsTwoMembers) {
  const std::string text = Groups("  - {name: g, members: [lead]}\n");
  ExpectErrorAt(text, "[lead]", "sync group 'g': a sync group needs at least 2 members, found 1");
  const std::string missing = Groups("  - {name: g}\n");
  ExpectErrorAt(missing, "{name: g}", "sync group 'g': missing required key 'members'");
}

TEST(sync_script_loader, MemberNamesAnUnknownBody) {
  const std::string text = Groups("  - {name: g, members: [laed, ring]}\n");
  ExpectErrorAt(text, "laed",
                "sync group 'g': members[0] names an unknown body 'laed' (did you mean 'lead'?)");
}

TEST(sync_script_loader, MemberBodyHasNoSuchActuator) {
  const std::string text = Groups("  - {name: g, members: [plain, ring]}\n");
  ExpectErrorAt(text, "plain,",
                "sync group 'g': members[0] names the translation actuator of body 'plain', "
                "which it does not have");
  const std::string rot =
      Groups("  - {name: g, members: [ring, {body: lead, actuator: rotation}]}\n");
  ExpectErrorAt(rot, "{body: lead",
                "sync group 'g': members[1] names the rotation actuator of body 'lead', which it "
                "does not have");
}

TEST(sync_script_loader, MemberActuatorMustBeTranslationOrRotation) {
  const std::string text = Groups("  - {name: g, members: [ring, {body: lead, actuator: spin}]}\n");
  ExpectErrorAt(text, "spin", "members[1].actuator must be translation or rotation (got spin)");
}

TEST(sync_script_loader, TheSameActuatorTwiceInAGroupIsAnError) {
  const std::string text = Groups(
      "  - name: g\n    members:\n      - lead\n      - ring\n"
      "      - {body: lead, offset: 1}\n");
  ExpectErrorAt(text, "{body: lead",
                "sync group 'g': members[2] is the translation actuator of body 'lead', already a "
                "member of this sync group (line " +
                    std::to_string(Find(text, "- lead").line) + ")");
}

TEST(sync_script_loader, TheSameActuatorInTwoGroupsIsAnError) {
  const std::string text = Groups(
      "  - {name: g, members: [lead, ring]}\n"
      "  - {name: h, members: [synced, lead]}\n");
  ExpectErrorAt(text, "lead]",
                "sync group 'h': members[1] is the translation actuator of body "
                "'lead', already a member of sync group 'g' (line " +
                    std::to_string(Find(text, "[lead", 1, OwnLines(text)).line) +
                    "): an actuator can be in one sync group only");
}

TEST(sync_script_loader, TheOtherGroupIsNamedWhenAnEarlierGroupHadErrors) {
  const std::string text = Groups(
      "  - 5\n  - {name: g, members: [lead, ring]}\n"
      "  - {name: h, members: [synced, lead]}\n");
  const LoadResult r = test::LoadText(text);
  ASSERT_EQ(r.diagnostics.Total(), 2) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message, "sync_groups[0] must be a map (got 5)");
  EXPECT_NE(
      r.diagnostics.Items()[1].message.find("already a member of sync group 'g' (line " +
                                            std::to_string(Find(text, "{name: g").line) + ")"),
      std::string::npos)
      << r.diagnostics.Format();
}

TEST(sync_script_loader, RotationMemberThatFollowsItsTranslationIsRefused) {
  const std::string text =
      Groups("  - {name: g, members: [lead, {body: synced, actuator: rotation}]}\n");
  ExpectErrorAt(text, "rotation}",
                "members[1].actuator is rotation, but that rotation has sync: translation: its "
                "progress already follows its translation: put the translation in the group");
  const std::string face =
      Groups("  - {name: g, members: [lead, {body: facer, actuator: rotation}]}\n");
  ExpectErrorAt(face, "rotation}",
                "but that rotation has face_path: its progress already follows "
                "its translation: put the translation in the group");
}

TEST(sync_script_loader, BeatsOnAnOpenPathIsRefused) {
  const std::string text = Groups("  - {name: g, members: [ring, {body: lead, beats: 2}]}\n");
  ExpectErrorAt(text, "2}",
                "members[1].beats is only for a looped actuator (rate = beats x its number of "
                "keys), but the translation actuator of body 'lead' is an open path: give rate "
                "instead");
}

TEST(sync_script_loader, RateAndBeatsTogetherAreRefused) {
  const std::string text =
      Groups("  - {name: g, members: [lead, {body: ring, rate: 2, beats: 2}]}\n");
  ExpectErrorAt(text, "beats",
                "sync group 'g': members[1].rate and members[1].beats are given together; give "
                "only one");
}

TEST(sync_script_loader, OffsetRateAndBeatsAreRangeChecked) {
  ExpectErrorAt(Groups("  - {name: g, members: [lead, {body: ring, offset: -2e6}]}\n"), "-2e6",
                "members[1].offset must be within +-1e+06 key units (got -2e6)");
  ExpectErrorAt(Groups("  - {name: g, members: [lead, {body: ring, rate: 0}]}\n"), "0}",
                "members[1].rate must be > 0 (got 0)");
  ExpectErrorAt(Groups("  - {name: g, members: [lead, {body: ring, rate: 1e7}]}\n"), "1e7",
                "members[1].rate must be at most 1e+06 key units (got 1e7)");
  ExpectErrorAt(Groups("  - {name: g, members: [lead, {body: ring, beats: -1}]}\n"), "-1",
                "members[1].beats must be > 0 (got -1)");
}

TEST(sync_script_loader, UnknownGroupAndMemberKeysAreReported) {
  ExpectErrorAt(Groups("  - {name: g, members: [lead, {body: ring, ofset: 1}]}\n"), "ofset",
                "sync group 'g': unknown key 'members[1].ofset' (did you mean 'offset'?)");
  ExpectErrorAt(Groups("  - {name: g, tolerence: 1, members: [lead, ring]}\n"), "tolerence",
                "sync group 'g': unknown key 'tolerence' (did you mean 'tolerance'?)");
}

TEST(sync_script_loader, TooManyGroupsOrMembers) {
  std::string groups;
  for (int i = 0; i <= limits::kMaxSyncGroups; ++i) {
    groups += "  - {name: g" + std::to_string(i) + ", members: [lead, ring]}\n";
  }
  // Only the count is reported (the groups themselves are not read).
  const std::string text = Groups(groups);
  const At at = Find(text, "  - {name: g0");
  test::ExpectOneError(text, at.line, 3,
                       "sync_groups has 1001 sync groups; the limit is 1000 sync groups");
  std::string members;
  for (int i = 0; i <= limits::kMaxSyncMembers; ++i) members += "lead, ";
  const std::string many = Groups("  - {name: g, members: [" + members + "ring]}\n");
  ExpectErrorAt(
      many, "[lead",
      "sync group 'g': members has 1002 members; the limit is 1000 members per sync group");
}

// ---- scripts: names, states, transitions ---------------------------------------------------

TEST(sync_script_loader, ScriptNameIsRequiredAndUnique) {
  const std::string missing =
      kBodies + "scripts:\n  - {states: [{name: s, enter: [{spawn: late}]}]}\n";
  ExpectErrorAt(missing, "{states", "scripts[0]: missing required key 'name'");
  const std::string dup =
      ScriptScene("      - {name: s}\n") + "  - {name: relay, states: [{name: t}]}\n";
  ExpectErrorAt(dup, "relay,",
                "script 'relay': name 'relay' is already used by another script (first at line " +
                    std::to_string(Find(dup, "relay").line) + ")");
}

TEST(sync_script_loader, ScriptNeedsStates) {
  const std::string text = kBodies + "scripts:\n  - {name: r, states: []}\n" +
                           "  - {name: spawner, states: [{name: s, enter: [{spawn: late}]}]}\n";
  ExpectErrorAt(text, "[]",
                "script 'r': states must have at least 1 state {name, enter, transitions}");
}

TEST(sync_script_loader, StateNameIsRequiredAndUniqueInItsScript) {
  const std::string missing = ScriptScene("      - {enter: []}\n");
  ExpectErrorAt(missing, "{enter", "script 'relay', states[0]: missing required key 'name'");
  const std::string dup = ScriptScene("      - {name: s}\n      - {name: s}\n");
  ExpectErrorAt(dup, "s}",
                "script 'relay', state 's': name 's' is already used by another state "
                "of this script (first at line " +
                    std::to_string(Find(dup, "{name: s}").line) + ")",
                2);
}

TEST(sync_script_loader, TransitionToAnUnknownStateListsTheStates) {
  const std::string text = ScriptScene(
      "      - {name: wait, transitions: [{when: {time: 1}, to: rnu}]}\n"
      "      - {name: run}\n      - {name: done}\n");
  ExpectErrorAt(text, "rnu",
                "script 'relay', state 'wait': transitions[0].to names an unknown state 'rnu' "
                "(did you mean 'run'?) (the script's states: wait, run and done)");
}

TEST(sync_script_loader, InitialNamesAState) {
  const std::string text = kBodies +
                           "scripts:\n  - name: relay\n    initial: stop\n    states:\n"
                           "      - {name: wait, transitions: [{when: {time: 1}, to: run}]}\n"
                           "      - {name: run, enter: [{spawn: late}]}\n";
  ExpectErrorAt(
      text, "stop",
      "script 'relay': initial names an unknown state 'stop' (the script's states: wait and run)");
}

TEST(sync_script_loader, TransitionNeedsWhenAndTo) {
  ExpectErrorAt(ScriptScene("      - {name: a, transitions: [{to: a}]}\n"), "{to",
                "script 'relay', state 'a': missing required key 'transitions[0].when'");
  ExpectErrorAt(ScriptScene("      - {name: a, transitions: [{when: {after: 1}}]}\n"), "{when",
                "script 'relay', state 'a': missing required key 'transitions[0].to'");
  ExpectErrorAt(
      ScriptScene("      - {name: a, transitions: [{when: {after: 1}, to: a, then: a}]}\n"), "then",
      "unknown key 'transitions[0].then'");
}

// ---- actions -----------------------------------------------------------------------------

TEST(sync_script_loader, ActionMustHaveExactlyOneKey) {
  const std::string two = Action("{enable: lead, spawn: late}");
  ExpectErrorAt(two, "{enable",
                "script 'relay', state 's': enter[0] has 2 keys (enable and spawn); an action is "
                "a map of exactly one key: give each its own item of the list");
  const std::string none = Action("{}");
  ExpectErrorAt(none, "{}]",
                "script 'relay', state 's': enter[0] must have one key, an action: set_path, "
                "set, enable, disable, spawn and break_joint (got an empty map)");
  ExpectErrorAt(
      Action("{enabel: lead}"), "enabel",
      "script 'relay', state 's': unknown key 'enter[0].enabel' (did you mean 'enable'?)");
  ExpectErrorAt(Action("enable"), "enable]", "enter[0] must be a map (got enable)");
}

TEST(sync_script_loader, EnableAndDisableNameAnActuator) {
  ExpectErrorAt(Action("{enable: laed}"), "laed",
                "enter[0].enable names an unknown body 'laed' (did you mean 'lead'?)");
  ExpectErrorAt(Action("{enable: plain}"), "plain}",
                "script 'relay', state 's': enter[0].enable names the translation actuator of "
                "body 'plain', which it does not have (give it a translation actuator with "
                "enabled: false, for the script to enable)");
  ExpectErrorAt(Action("{disable: {body: lead, actuator: rotation}}"), "{body",
                "enter[0].disable names the rotation actuator of body 'lead', which it does not "
                "have (give it a rotation actuator with enabled: false");
  ExpectErrorAt(Action("{disable: {body: ring, actuator: rotation, key: 1}}"), "key",
                "unknown key 'enter[0].disable.key'");
}

TEST(sync_script_loader, SetPathOfATranslationChecksItsPoints) {
  ExpectErrorAt(Action("{set_path: {body: lead, keys: [[0, 0, 0]]}}"), "[[0",
                "enter[0].set_path.keys must have at least 2 points (got 1)");
  ExpectErrorAt(Action("{set_path: {body: lead, keys: [[0, 0, 0], [0, 2e6, 0]]}}"), "2e6",
                "enter[0].set_path.keys[1][1] must be within +-1e+06 m (got 2e6)");
  ExpectErrorAt(Action("{set_path: {body: lead}}"), "{body",
                "script 'relay', state 's': missing required key 'enter[0].set_path.keys'");
  ExpectErrorAt(Action("{set_path: {body: lead, tension: 1, keys: [[0, 0, 0], [1, 0, 0]]}}"),
                "1, keys", "enter[0].set_path.tension must be in [0, 1) (got 1)");
  ExpectErrorAt(Action("{set_path: {body: plain, keys: [[0, 0, 0], [1, 0, 0]]}}"), "{body",
                "names the translation actuator of body 'plain', which it does not have (give it "
                "a translation actuator with enabled: false");
}

TEST(sync_script_loader, SetPathOfATranslationWhoseRotationIsInStepIsRefused) {
  ExpectErrorAt(Action("{set_path: {body: synced, keys: [[0, 0, 0], [1, 0, 0]]}}"), "{body",
                "enter[0].set_path gives the translation actuator of body 'synced' a new path, but "
                "its rotation has sync: translation, whose keys belong to the old translation "
                "keys");
  // face_path derives the orientation from whatever the path is: allowed.
  const Model m =
      test::LoadModel(Action("{set_path: {body: facer, keys: [[0, 0, 0], [1, 0, 0]]}}"));
  EXPECT_EQ(m.script_path_count, 1);
}

TEST(sync_script_loader, SetPathOfARotation) {
  ExpectErrorAt(
      Action("{set_path: {body: ring, actuator: rotation, keys: [{axis: [0, 1, 0], angle: 0}]}}"),
      "[{axis", "enter[0].set_path.keys must have at least 2 orientations (got 1)");
  ExpectErrorAt(Action("{set_path: {body: ring, actuator: rotation, tension: 0.5, keys: "
                       "[{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 9}]}}"),
                "tension",
                "enter[0].set_path.tension is only for a translation path (a rotation path has no "
                "tension)");
  ExpectErrorAt(Action("{set_path: {body: facer, actuator: rotation, keys: "
                       "[{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 9}]}}"),
                "{body",
                "its orientations come from face_path (the translation path): give the "
                "translation a new path instead");
  ExpectErrorAt(Action("{set_path: {body: synced, actuator: rotation, keys: [{axis: [0, 1, 0], "
                       "angle: 0}, {axis: [0, 1, 0], angle: 9}, {axis: [0, 1, 0], angle: 18}]}}"),
                "[{axis",
                "must have as many orientations as the translation has keys with sync: "
                "translation (rotation key i belongs to translation key i): got 3 for 2");
  ExpectErrorAt(Action("{set_path: {body: ring, actuator: rotation, keys: "
                       "[{axis: [0, 1, 0], angle: 0}, {axis: [0, 0, 0], angle: 9}]}}"),
                "[0, 0, 0]", "enter[0].set_path.keys[1].axis must be a non-zero vector");
}

TEST(sync_script_loader, SetNeedsOneOfItsKeysOfTheRightKind) {
  ExpectErrorAt(Action("{set: {body: lead}}"), "{body",
                "script 'relay', state 's': enter[0].set must give max_force, basic_distance or "
                "both (the values of the translation actuator of body 'lead' to change)");
  ExpectErrorAt(Action("{set: {body: lead, max_torque: 2}}"), "max_torque",
                "script 'relay', state 's': enter[0].set.max_torque is not a key of the "
                "translation actuator of body 'lead': give max_force");
  ExpectErrorAt(Action("{set: {body: ring, actuator: rotation, max_force: 2}}"), "max_force",
                "enter[0].set.max_force is not a key of the rotation actuator of body 'ring': give "
                "max_torque");
  ExpectErrorAt(Action("{set: {body: ring, actuator: rotation, basic_distance: 2}}"),
                "basic_distance",
                "enter[0].set.basic_distance is not a key of the rotation "
                "actuator of body 'ring': give basic_angle");
  ExpectErrorAt(Action("{set: {body: lead, max_force: 2e12}}"), "2e12",
                "enter[0].set.max_force must be at most 1e+12 N (got 2e12)");
  ExpectErrorAt(Action("{set: {body: lead, basic_distance: 0}}"), "0}",
                "enter[0].set.basic_distance must be > 0 (got 0)");
  ExpectErrorAt(Action("{set: {body: ring, actuator: rotation, basic_angle: -5}}"), "-5",
                "enter[0].set.basic_angle must be > 0 (got -5)");
}

TEST(sync_script_loader, SpawnNamesABodyThatIsNotThereFromTheStart) {
  ExpectErrorAt(Action("{spawn: lead}"), "lead}",
                "script 'relay', state 's': enter[0].spawn names body 'lead', which is there from "
                "the start: give it spawn_time: script (or a spawn_time > 0) to spawn it");
  ExpectErrorAt(Action("{spawn: lat}"), "lat}",
                "enter[0].spawn names an unknown body 'lat' (did you mean 'late'?)");
  const Model m = test::LoadModel(Action("{spawn: thrown}"));  // spawn_time > 0: earlier
  EXPECT_EQ(m.scripts[0].states[0].enter[0].body, m.FindBody("thrown"));
}

TEST(sync_script_loader, BreakJointNamesANamedJoint) {
  ExpectErrorAt(Action("{break_joint: teter}"), "teter",
                "enter[0].break_joint names an unknown joint 'teter' (did you mean 'tether'?)");
  std::string unnamed = Action("{break_joint: tether}");
  unnamed.replace(unnamed.find("{name: tether, "), 15, "{");
  ExpectErrorAt(unnamed, "tether}]",
                "enter[0].break_joint names an unknown joint 'tether'; give the joint a name "
                "(joints' key name)");
}

// ---- events ------------------------------------------------------------------------------

TEST(sync_script_loader, EventMustHaveExactlyOneKey) {
  ExpectErrorAt(Event("{time: 1, after: 2}"), "{time",
                "script 'relay', state 'a': transitions[0].when has 2 keys (time and after); an "
                "event is a map of exactly one key");
  ExpectErrorAt(Event("{}"), "{},",
                "transitions[0].when must have one key, an event: key_reached, path_end, contact, "
                "time, after and path_dist (got an empty map)");
  ExpectErrorAt(Event("{tiem: 1}"), "tiem",
                "unknown key 'transitions[0].when.tiem' (did you mean 'time'?)");
}

TEST(sync_script_loader, KeyReachedNamesAKeyOfTheActuator) {
  ExpectErrorAt(Event("{key_reached: {body: lead, key: 3}}"), "3}",
                "script 'relay', state 'a': transitions[0].when.key_reached.key must be a key of "
                "the translation actuator of body 'lead', 0 .. 2 (got 3)");
  ExpectErrorAt(Event("{key_reached: {body: ring, actuator: rotation, key: -1}}"), "-1",
                "must be a key of the rotation actuator of body 'ring', 0 .. 1 (got -1)");
  ExpectErrorAt(Event("{key_reached: {body: lead, key: 1.5}}"), "1.5",
                "transitions[0].when.key_reached.key must be an integer (got 1.5)");
  ExpectErrorAt(Event("{key_reached: {body: plain, key: 0}}"), "{body",
                "names the translation actuator of body 'plain', which it does not have");
  ExpectErrorAt(Event("{key_reached: {body: lead}}"), "{body",
                "missing required key 'transitions[0].when.key_reached.key'");
}

TEST(sync_script_loader, PathEndOfALoopIsRefused) {
  ExpectErrorAt(Event("{path_end: ring}"), "ring}",
                "script 'relay', state 'a': transitions[0].when.path_end names the translation "
                "actuator of body 'ring', which loops: a loop has no end (use key_reached)");
  ExpectErrorAt(Event("{path_end: {body: ring, actuator: rotation}}"), "{body: ring",
                "names the rotation actuator of body 'ring', which loops: a loop has no end");
  ExpectErrorAt(Event("{path_end: {body: plain}}"), "{body: plain",
                "names the translation actuator of body 'plain', which it does not have");
}

TEST(sync_script_loader, ContactNamesTwoDifferentBodies) {
  ExpectErrorAt(Event("{contact: [lead, lead]}"), "[lead",
                "transitions[0].when.contact must name two different bodies (got 'lead' twice)");
  ExpectErrorAt(Event("{contact: [lead, ring, plain]}"), "[lead",
                "transitions[0].when.contact must be a list of two body names [a, b] (got a list "
                "of 3)");
  ExpectErrorAt(
      Event("{contact: [lead, rign]}"), "rign",
      "transitions[0].when.contact[1] names an unknown body 'rign' (did you mean 'ring'?)");
}

TEST(sync_script_loader, TimeAndAfter) {
  ExpectErrorAt(Event("{time: -1}"), "-1", "transitions[0].when.time must be >= 0 (got -1)");
  ExpectErrorAt(Event("{after: 0}"), "0}",
                "script 'relay', state 'a': transitions[0].when.after must be > 0 (got 0): "
                "`after` is a delay since the state was entered; to go on at once, use the event "
                "itself, or a positive delay");
  ExpectErrorAt(Event("{after: -2}"), "-2", "transitions[0].when.after must be > 0 (got -2)");
}

TEST(sync_script_loader, PathDist) {
  ExpectErrorAt(Event("{path_dist: {body: plain, above: 1}}"), "plain",
                "transitions[0].when.path_dist.body names the translation actuator of body "
                "'plain', which it does not have (give it a translation actuator with enabled: "
                "false");
  ExpectErrorAt(Event("{path_dist: {body: lead, above: 0}}"), "0}",
                "transitions[0].when.path_dist.above must be > 0 (got 0)");
  ExpectErrorAt(Event("{path_dist: {body: lead, above: 1, for: -1}}"), "-1",
                "transitions[0].when.path_dist.for must be >= 0 (got -1)");
  ExpectErrorAt(Event("{path_dist: {body: lead}}"), "{body",
                "missing required key 'transitions[0].when.path_dist.above'");
  ExpectErrorAt(Event("{path_dist: {body: lead, above: 1, actuator: rotation}}"), "actuator",
                "unknown key 'transitions[0].when.path_dist.actuator'");
}

// ---- the graph: cycles without a delay, states never entered ------------------------------

TEST(sync_script_loader, ACycleWithoutADelayIsRefused) {
  const std::string text = ScriptScene(
      "      - {name: a, transitions: [{when: {time: 1}, to: b}]}\n"
      "      - {name: b, transitions: [{when: {contact: [lead, ring]}, to: c}]}\n"
      "      - {name: c, transitions: [{when: {after: 1}, to: c}, {when: {time: 2}, to: a}]}\n");
  ExpectErrorAt(text, "{when: {time: 2}",
                "script 'relay', state 'c': transitions[1] closes a cycle of transitions without "
                "a delay, 'a' -> 'b' -> 'c' -> 'a': it could run for ever in one timestep; add an "
                "`after:` delay to one of them");
}

TEST(sync_script_loader, ASelfTransitionWithoutADelayIsACycle) {
  const std::string text =
      ScriptScene("      - {name: a, transitions: [{when: {path_end: lead}, to: a}]}\n");
  ExpectErrorAt(text, "{when",
                "script 'relay', state 'a': transitions[0] closes a cycle of transitions without "
                "a delay, 'a' -> 'a'");
}

TEST(sync_script_loader, OnlyTheFirstCycleOfAScriptIsReported) {
  const std::string text = ScriptScene(
      "      - {name: a, transitions: [{when: {time: 1}, to: a}, {when: {time: 1}, to: b}]}\n"
      "      - {name: b, transitions: [{when: {time: 1}, to: b}]}\n");
  ExpectErrorAt(text, "{when", "'a' -> 'a'");
}

TEST(sync_script_loader, ACycleWithADelayIsFine) {
  const LoadResult r =
      test::LoadText(ScriptScene("      - {name: a, transitions: [{when: {time: 1}, to: b}]}\n"
                                 "      - {name: b, transitions: [{when: {after: 0.5}, to: a}, "
                                 "{when: {after: 0.1}, to: b}]}\n"));
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.WarningTotal(), 0) << r.diagnostics.FormatWarnings();
}

TEST(sync_script_loader, AStateNeverEnteredIsAWarning) {
  const std::string text = ScriptScene(
      "      - {name: a, transitions: [{when: {after: 1}, to: c}]}\n"
      "      - {name: b, transitions: [{when: {after: 1}, to: c}]}\n"
      "      - {name: c}\n");
  ExpectOneWarning(text, "{name: b",
                   "state 'b' of script 'relay' is never entered: no transition leads to it (from "
                   "the initial state 'a')");
}

TEST(sync_script_loader, TheInitialStateDecidesWhatIsEntered) {
  const std::string text = kBodies +
                           "scripts:\n  - name: relay\n    initial: b\n    states:\n"
                           "      - {name: a, enter: [{spawn: late}]}\n"
                           "      - {name: b, transitions: [{when: {time: 1}, to: c}]}\n"
                           "      - {name: c}\n";
  ExpectOneWarning(text, "{name: a", "state 'a' of script 'relay' is never entered");
}

TEST(sync_script_loader, TooManyScriptsOrStates) {
  std::string scripts;
  for (int i = 0; i <= limits::kMaxScripts; ++i) {
    scripts += "  - {name: s" + std::to_string(i) + ", states: [{name: a}]}\n";
  }
  const std::string text = kBodies + "scripts:\n" + scripts;
  const At at = Find(text, "  - {name: s0");
  test::ExpectOneError(text, at.line, 3, "scripts has 1001 scripts; the limit is 1000 scripts");
  std::string states;
  for (int i = 0; i <= limits::kMaxScriptStates; ++i)
    states += "{name: a" + std::to_string(i) + "}, ";
  const std::string many = kBodies + "scripts:\n  - {name: r, states: [" + states + "{name: z}]}\n";
  ExpectErrorAt(many, "[{name: a0",
                "script 'r': states has 1002 states; the limit is 1000 states per script");
}

// ---- a scene with every key --------------------------------------------------------------

const std::string kFullScene = kBodies + R"(sync_groups:
  - name: flock
    tolerance: 0.2
    members:
      - lead
      - {body: ring, offset: 0.5, beats: 2}
scripts:
  - name: relay
    initial: wait
    states:
      - name: start
        transitions:
          - {when: {after: 1}, to: wait}
      - name: wait
        enter:
          - {enable: lead}
          - {disable: {body: ring, actuator: rotation}}
          - {set_path: {body: lead, keys: [[0, 0, 0], [1, 0, 0], [2, 0, 0]], tension: 0.5, loop: true}}
          - {set: {body: lead, max_force: 30, basic_distance: 0.25}}
          - {set: {body: ring, actuator: rotation, max_torque: 3, basic_angle: 20}}
          - {spawn: late}
          - {break_joint: tether}
        transitions:
          - {when: {contact: [lead, ring]}, to: run}
          - {when: {key_reached: {body: ring, actuator: rotation, key: 1}}, to: done}
          - {when: {path_end: lead}, to: done}
          - {when: {time: 4.0}, to: done}
          - {when: {path_dist: {body: lead, above: 0.5, for: 0.3}}, to: done}
          - {when: {path_dist: {body: ring, above: 0.75}}, to: done}
      - name: run
        enter:
          - {set_path: {body: ring, actuator: rotation, keys: [{axis: [0, 1, 0], angle: 90}, {axis: [0, 1, 0], angle: 180}]}}
          - {set_path: {body: ring, keys: [[0, 0, 0], [0, 1, 0]]}}
        transitions:
          - {when: {after: 1.5}, to: wait}
      - name: done
  - name: second
    states:
      - {name: only, enter: [{set_path: {body: facer, keys: [[0, 0, 0], [0, 0, 1]]}}]}
)";

TEST(sync_script_loader, EveryKeyReadsIntoTheModel) {
  const LoadResult r = test::LoadText(kFullScene);
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  // The state `start` is never entered (initial: wait): the one warning.
  ASSERT_EQ(r.diagnostics.WarningTotal(), 1) << r.diagnostics.FormatWarnings();
  EXPECT_EQ(r.diagnostics.Warnings()[0].loc.line, Find(kFullScene, "name: start").line);
  const Model& m = *r.model;
  const int lead = m.FindBody("lead"), ring = m.FindBody("ring"), late = m.FindBody("late");

  ASSERT_EQ(m.sync_groups.size(), 1u);
  const SyncGroup& g = m.sync_groups[0];
  EXPECT_EQ(g.name, "flock");
  EXPECT_DOUBLE_EQ(g.tolerance, 0.2);
  EXPECT_EQ(g.loc.line, Find(kFullScene, "- name: flock").line);
  ASSERT_EQ(g.members.size(), 2u);
  EXPECT_EQ(g.members[0].actuator.body, lead);
  EXPECT_EQ(g.members[1].actuator.body, ring);
  EXPECT_DOUBLE_EQ(g.members[1].offset, 0.5);
  EXPECT_DOUBLE_EQ(g.members[1].rate, 2 * 4);  // beats x the loop's 4 keys
  EXPECT_EQ(g.members[1].loc.line, Find(kFullScene, "{body: ring, offset").line);

  ASSERT_EQ(m.scripts.size(), 2u);
  const Script& s = m.scripts[0];
  EXPECT_EQ(s.name, "relay");
  EXPECT_EQ(s.initial, 1);
  ASSERT_EQ(s.states.size(), 4u);
  EXPECT_EQ(s.states[0].name, "start");
  ASSERT_EQ(s.states[0].transitions.size(), 1u);
  EXPECT_EQ(s.states[0].transitions[0].when.kind, ScriptEvent::Kind::kAfter);
  EXPECT_DOUBLE_EQ(s.states[0].transitions[0].when.seconds, 1);
  EXPECT_EQ(s.states[0].transitions[0].to, 1);

  const ScriptStateDef& wait = s.states[1];
  EXPECT_EQ(wait.name, "wait");
  ASSERT_EQ(wait.enter.size(), 7u);
  EXPECT_EQ(wait.enter[0].kind, ScriptAction::Kind::kEnable);
  EXPECT_EQ(wait.enter[0].actuator.body, lead);
  EXPECT_EQ(wait.enter[0].actuator.kind, ActuatorKind::kTranslation);
  EXPECT_EQ(wait.enter[0].loc.line, Find(kFullScene, "{enable: lead}").line);
  EXPECT_EQ(wait.enter[1].kind, ScriptAction::Kind::kDisable);
  EXPECT_EQ(wait.enter[1].actuator.body, ring);
  EXPECT_EQ(wait.enter[1].actuator.kind, ActuatorKind::kRotation);
  const ScriptAction& path = wait.enter[2];
  EXPECT_EQ(path.kind, ScriptAction::Kind::kSetPath);
  ASSERT_EQ(path.keys.size(), 3u);
  EXPECT_TRUE(path.keys[2].isApprox(Vec3(2, 0, 0)));
  EXPECT_DOUBLE_EQ(path.tension, 0.5);
  EXPECT_TRUE(path.loop);
  EXPECT_EQ(path.slot, 0);
  const ScriptAction& set = wait.enter[3];
  EXPECT_EQ(set.kind, ScriptAction::Kind::kSet);
  EXPECT_DOUBLE_EQ(*set.limit, 30);
  EXPECT_DOUBLE_EQ(*set.basic, 0.25);
  const ScriptAction& set_rot = wait.enter[4];
  EXPECT_EQ(set_rot.actuator.kind, ActuatorKind::kRotation);
  EXPECT_DOUBLE_EQ(*set_rot.limit, 3);
  EXPECT_NEAR(*set_rot.basic, 20 * kPi / 180, kEps);  // degrees in the file, radians here
  EXPECT_EQ(wait.enter[5].kind, ScriptAction::Kind::kSpawn);
  EXPECT_EQ(wait.enter[5].body, late);
  EXPECT_EQ(wait.enter[6].kind, ScriptAction::Kind::kBreakJoint);
  EXPECT_EQ(wait.enter[6].joint, 0);

  ASSERT_EQ(wait.transitions.size(), 6u);
  const ScriptEvent& contact = wait.transitions[0].when;
  EXPECT_EQ(contact.kind, ScriptEvent::Kind::kContact);
  EXPECT_EQ(contact.bodies[0], lead);
  EXPECT_EQ(contact.bodies[1], ring);
  EXPECT_EQ(wait.transitions[0].to, 2);
  EXPECT_EQ(wait.transitions[0].loc.line, Find(kFullScene, "{when: {contact").line);
  const ScriptEvent& key = wait.transitions[1].when;
  EXPECT_EQ(key.kind, ScriptEvent::Kind::kKeyReached);
  EXPECT_EQ(key.actuator.body, ring);
  EXPECT_EQ(key.actuator.kind, ActuatorKind::kRotation);
  EXPECT_EQ(key.key, 1);
  EXPECT_EQ(wait.transitions[1].to, 3);
  EXPECT_EQ(wait.transitions[2].when.kind, ScriptEvent::Kind::kPathEnd);
  EXPECT_EQ(wait.transitions[2].when.actuator.body, lead);
  EXPECT_EQ(wait.transitions[3].when.kind, ScriptEvent::Kind::kTime);
  EXPECT_DOUBLE_EQ(wait.transitions[3].when.seconds, 4);
  const ScriptEvent& dist = wait.transitions[4].when;
  EXPECT_EQ(dist.kind, ScriptEvent::Kind::kPathDist);
  EXPECT_EQ(dist.actuator.body, lead);
  EXPECT_DOUBLE_EQ(dist.above, 0.5);
  EXPECT_DOUBLE_EQ(dist.seconds, 0.3);
  EXPECT_DOUBLE_EQ(wait.transitions[5].when.seconds, 0);  // for: default 0

  const ScriptStateDef& run = s.states[2];
  ASSERT_EQ(run.enter.size(), 2u);
  const ScriptAction& rot_path = run.enter[0];
  EXPECT_EQ(rot_path.actuator.kind, ActuatorKind::kRotation);
  ASSERT_EQ(rot_path.rotation_keys.size(), 2u);
  const Quat q90(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()));
  EXPECT_NEAR(rot_path.rotation_keys[0].angularDistance(q90), 0, 1e-9);
  EXPECT_TRUE(rot_path.loop);  // the actuator's
  EXPECT_EQ(rot_path.slot, 0);
  const ScriptAction& ring_path = run.enter[1];
  EXPECT_EQ(ring_path.slot, 1);
  EXPECT_TRUE(ring_path.loop);             // the ring translation's own
  EXPECT_DOUBLE_EQ(ring_path.tension, 0);  // the ring translation's own
  EXPECT_EQ(run.transitions[0].to, 1);
  EXPECT_TRUE(s.states[3].enter.empty());
  EXPECT_TRUE(s.states[3].transitions.empty());

  // Slots count on across scripts, in file order.
  EXPECT_EQ(m.scripts[1].states[0].enter[0].slot, 2);
  EXPECT_EQ(m.script_path_count, 3);
  EXPECT_EQ(m.script_rotation_path_count, 1);
}

// ---- the shipped scenes ------------------------------------------------------------------

TEST(sync_script_loader, EveryShippedSceneLoadsWithoutWarnings) {
  int count = 0;
  for (const auto& e :
       fs::recursive_directory_iterator(std::string(GUIDESIM_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    ++count;
    const LoadResult r = LoadScene(e.path().string());
    EXPECT_TRUE(r.model.has_value()) << e.path() << "\n" << r.diagnostics.Format();
    EXPECT_EQ(r.diagnostics.WarningTotal(), 0) << e.path() << "\n"
                                               << r.diagnostics.FormatWarnings();
  }
  EXPECT_GE(count, 1);
}

}  // namespace
}  // namespace guidesim
