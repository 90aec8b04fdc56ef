// Rotation in step with translation (issue 14, point 1: `sync: translation`, lib/scene/model.h
// RotationSync): rotation key i belongs to translation key i, so the rotation target's
// parameter follows the translation target's (one timestep behind), never more than the basic
// angle ahead of the body, never backward; and the scene reader's refusals, at their lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/builders.h"
#include "sim/world.h"
#include "scene/loader.h"
#include "scene_text.h"

namespace guidesim {
namespace {

using test::BoxBody;
using test::EmptyModel;
using test::SphereBody;

Quat Yaw(double deg) { return Quat(Eigen::AngleAxisd(DegToRad(deg), Vec3::UnitY())); }

// A ball along x through keys at 0, 4 and 8 m, turning 0, 90, 180 degrees about y. Its own
// angular cruise (alpha basic_angle / dt = 300 deg/s) is far faster than the translation's
// (alpha basic_distance / dt = 5 m/s, 1.6 s for 8 m): left alone, the rotation is done long
// before the ball is half way.
Model Shot(RotationSync sync, bool wall, double max_torque = 50) {
  Model m = EmptyModel(3);
  m.gravity = Vec3::Zero();
  Body b = SphereBody("ball", 0.2, Vec3(0, 1, 0));
  b.mass = 1.0;
  TranslationActuator t;
  t.max_force = 200;
  t.alpha = 0.2;
  t.basic_distance = 0.5;
  t.keys = {Vec3(0, 1, 0), Vec3(4, 1, 0), Vec3(8, 1, 0)};
  b.translation = t;
  RotationActuator r;
  r.max_torque = max_torque;
  r.alpha = 0.2;
  r.basic_angle = DegToRad(30);
  r.keys = {Yaw(0), Yaw(90), Yaw(180)};
  r.sync = sync;
  b.rotation_actuator = r;
  m.bodies.push_back(b);
  if (wall) {  // a static wall across the path at x = 3: the ball is held back before key 1
    Body w = BoxBody("wall", Vec3(0.2, 4, 4), Vec3(3, 1, 0));
    w.is_static = true;
    m.bodies.push_back(w);
  }
  return m;
}

// Steps until the translation target's parameter reaches `u` (at most `max_steps`); the
// rotation target's parameter then.
double RotationParamWhenTranslationReaches(World& w, double u, int max_steps = 1000) {
  for (int n = 0; n < max_steps && w.state().guidance[0].target_u < u; ++n) w.Step();
  EXPECT_GE(w.state().guidance[0].target_u, u) << "the translation target never got there";
  return w.state().guidance[0].target_ru;
}

TEST(RotationSync, KeyIBelongsToTranslationKeyI) {
  // Left alone, the rotation target is at its last key when the translation's passes key 1.
  const Model alone_model = Shot(RotationSync::kNone, false);  // a World keeps its Model's address
  World alone(alone_model);
  EXPECT_EQ(RotationParamWhenTranslationReaches(alone, 1.0), 2.0);
  // In step: at key 1 too, in the same timestep (it used to trail by one: 5 m/s x 0.02 s =
  // 0.1 m of a 4 m interval, 0.025 in parameter).
  const Model synced_model = Shot(RotationSync::kTranslation, false);
  World synced(synced_model);
  const double ru = RotationParamWhenTranslationReaches(synced, 1.0);
  EXPECT_EQ(ru, synced.state().guidance[0].target_u);
  EXPECT_GE(ru, 1.0);
  // And the body faces key 1's orientation there: within the basic angle.
  EXPECT_LT(QuatAngleBetween(synced.state().bodies[0].q, Yaw(90)), DegToRad(30));
}

// At every step the rotation parameter is the translation's of the same step, while the
// body keeps up (it used to be the translation's of the step before); never backward.
TEST(RotationSync, TheParameterFollowsTheTranslationTarget) {
  const Model m = Shot(RotationSync::kTranslation, false);
  World w(m);
  EXPECT_EQ(w.state().guidance[0].target_ru, w.state().guidance[0].target_u);  // t = 0 too
  EXPECT_GT(w.state().guidance[0].target_u, 0);
  double previous_ru = w.state().guidance[0].target_ru;
  int followed = 0;
  for (int n = 0; n < 150; ++n) {
    w.Step();
    const GuidanceState& g = w.state().guidance[0];
    EXPECT_LE(g.target_ru, g.target_u) << "step " << n;
    EXPECT_GE(g.target_ru, previous_ru) << "step " << n;
    followed += g.target_ru == g.target_u;
    previous_ru = g.target_ru;
  }
  // 50 N m turns the 1 kg ball's 0.016 kg m^2 at will: it keeps up at every step.
  EXPECT_EQ(followed, 150);
  EXPECT_EQ(previous_ru, 2.0);  // at the end with the translation
}

// A body held back: its rotation waits with its translation (left alone, it runs on).
TEST(RotationSync, AHeldBackBodyHoldsItsRotationBack) {
  const Model alone_model = Shot(RotationSync::kNone, true);
  const Model synced_model = Shot(RotationSync::kTranslation, true);
  World alone(alone_model);
  World synced(synced_model);
  for (int n = 0; n < 150; ++n) {
    alone.Step();
    synced.Step();
  }
  EXPECT_EQ(alone.state().guidance[0].target_ru, 2.0);
  const GuidanceState& g = synced.state().guidance[0];
  EXPECT_LT(g.target_u, 0.9);  // at the wall, x < 3.5
  EXPECT_LE(g.target_ru, g.target_u);
  EXPECT_LT(QuatAngleBetween(synced.state().bodies[0].q, Yaw(90)), DegToRad(90) * 0.3);
}

// A rotation actuator too weak to keep up: the target waits on the body (the paper's basic
// angle still holds), falling behind the translation's.
TEST(RotationSync, ARotationThatLagsStillWaitsOnTheBody) {
  const Model m = Shot(RotationSync::kTranslation, false, /*max_torque=*/0.02);
  World w(m);
  double lag = 0;
  for (int n = 0; n < 100; ++n) {
    w.Step();
    const GuidanceState& g = w.state().guidance[0];
    lag = std::max(lag, g.target_u - g.target_ru);
    // Never more than the basic angle (and the turn of one timestep) ahead of the body.
    EXPECT_LT(g.rot_err, DegToRad(30) * 1.05) << "step " << n;
  }
  EXPECT_GT(lag, 0.3);
}

// face_path on the shipped loop (scenes/sync/looping_box.yaml): once under way (after 1 s),
// the box's nose stays within the rotation's basic angle (15 degrees) of the path's tangent
// at the point of the path nearest to it, lap after lap; its own keys were not needed.
TEST(FacePath, TheLoopingBoxHeadsAlongItsPath) {
  const LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/sync/looping_box.yaml");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const Model& m = *r.model;
  const size_t box = 1;
  ASSERT_EQ(m.bodies[box].name, "box");
  ASSERT_TRUE(m.bodies[box].rotation_actuator->face_path);
  World w(m);
  const CardinalSpline& path = *w.path(box);
  double worst = 0;
  for (int n = 0; n < static_cast<int>(m.StepCount()); ++n) {
    w.Step();
    if (w.state().time < 1.0) continue;
    const Vec3 x = w.OriginPosition(box);
    const Vec3 tangent = path.Derivative(path.Nearest(x, nullptr)).normalized();
    const Vec3 nose = w.state().bodies[box].q * Vec3::UnitZ();
    worst = std::max(worst, std::acos(std::clamp(nose.dot(tangent), -1.0, 1.0)));
  }
  EXPECT_LT(worst, DegToRad(15));
  EXPECT_GT(w.state().guidance[box].target_u, 8.0) << "two laps of the 4-key loop";
}

// face_path heads along the path at the translation target of the same timestep, as
// sync: translation does (it used to take the previous timestep's: one step behind).
TEST(FacePath, FollowsTheTranslationTargetOfTheSameTimestep) {
  const LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/sync/looping_box.yaml");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const size_t box = 1;
  World w(*r.model);
  EXPECT_EQ(w.state().guidance[box].target_ru, w.state().guidance[box].target_u);  // t = 0
  double previous_u = w.state().guidance[box].target_u;
  int moved = 0;
  for (int n = 0; n < 200; ++n) {
    w.Step();
    const GuidanceState& g = w.state().guidance[box];
    ASSERT_EQ(g.target_ru, g.target_u) << "step " << n;
    moved += g.target_u > previous_u;
    previous_u = g.target_u;
  }
  EXPECT_GT(moved, 150);  // the target moved on in most timesteps
}

// ---- the scene reader ------------------------------------------------------------------

std::string Scene(const std::string& translation, const std::string& rotation) {
  return "guidesim: 1\nduration: 2\nbodies:\n  - name: box\n    shape: {box: {size: [1, 1, 1]}}\n"
         "    position: [0, 1, 0]\n    actuators:\n" +
         translation +
         "      rotation:\n        max_torque: 5\n        basic_angle: 10\n" + rotation;
}
const std::string kTranslation =
    "      translation:\n        max_force: 40\n        basic_distance: 0.5\n"
    "        keys: [[0, 1, 0], [2, 1, 0], [4, 1, 0]]\n";

TEST(RotationSyncScene, ReadsSyncTranslation) {
  const Model m = test::LoadModel(Scene(kTranslation,
                                        "        sync: translation\n"
                                        "        keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90},\n"
                                        "               {axis: [0, 1, 0], angle: 180}]\n"));
  ASSERT_EQ(m.bodies.size(), 1u);
  EXPECT_EQ(m.bodies[0].rotation_actuator->sync, RotationSync::kTranslation);
  const Model plain = test::LoadModel(Scene(kTranslation,
                                            "        sync: none\n"
                                            "        keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90}]\n"));
  EXPECT_EQ(plain.bodies[0].rotation_actuator->sync, RotationSync::kNone);
}

TEST(RotationSyncScene, Refusals) {
  const std::string two_keys =
      "        keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90}]\n";
  std::string text = Scene("", "        sync: translation\n" + two_keys);
  test::ExpectOneError(text, test::LineOf(text, "sync:"), 15,
                       "body 'box': actuators.rotation.sync is 'translation', which needs a "
                       "translation actuator on the same body");
  text = Scene(kTranslation, "        sync: translation\n" + two_keys);
  test::ExpectOneError(text, test::LineOf(text, "keys: [{"), 15,
                       "body 'box': actuators.rotation.keys must have as many orientations as "
                       "the translation has keys with sync: translation (rotation key i belongs "
                       "to translation key i): got 2 for 3");
  text = Scene(kTranslation,
               "        sync: translation\n        loop: true\n"
               "        keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90},\n"
               "               {axis: [0, 1, 0], angle: 180}]\n");
  test::ExpectOneError(text, test::LineOf(text, "sync:"), 15,
                       "body 'box': actuators.rotation.sync is 'translation', which needs the "
                       "rotation to loop as the translation does (translation loop: false, "
                       "rotation loop: true)");
  text = Scene(kTranslation, "        sync: translatoin\n" + two_keys);
  const std::string message = test::ExpectOneError(text, test::LineOf(text, "sync:"), 15, "translatoin",
                                                   /*substring=*/true);
  EXPECT_NE(message.find("translation"), std::string::npos) << message;
}

TEST(FacePathScene, ReadsItAndDerivesTheKeys) {
  const Model m = test::LoadModel(Scene(kTranslation, "        face_path: {forward: [1, 0, 0], bank: 0.5}\n"));
  const RotationActuator& ra = *m.bodies[0].rotation_actuator;
  ASSERT_TRUE(ra.face_path);
  EXPECT_EQ(ra.face_path->forward, Vec3::UnitX());
  EXPECT_EQ(ra.face_path->up, Vec3::UnitY());  // the default
  EXPECT_EQ(ra.face_path->bank, 0.5);
  EXPECT_EQ(ra.sync, RotationSync::kTranslation);
  ASSERT_EQ(ra.keys.size(), 3u);  // one per translation key: the path along +x, nose +x
  for (const Quat& q : ra.keys) EXPECT_LT(QuatAngleBetween(q, Quat::Identity()), 1e-9);
}

TEST(FacePathScene, Refusals) {
  const std::string face = "        face_path: {forward: [0, 0, 1]}\n";
  std::string text = Scene(kTranslation, face + "        keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 9}]\n");
  test::ExpectOneError(text, test::LineOf(text, "keys: [{"), 15,
                       "body 'box': actuators.rotation.keys cannot go with face_path, which "
                       "derives the orientations from the translation path: give one or the other");
  text = Scene("", face);
  test::ExpectOneError(text, test::LineOf(text, "face_path"), 20,
                       "body 'box': actuators.rotation.face_path needs a translation actuator on "
                       "the same body (the path it faces along)");
  text = Scene(kTranslation, "        face_path: {forward: [0, 0, 1], up: [0, 0, -2]}\n");
  test::ExpectOneError(text, test::LineOf(text, "face_path"), 0,
                       "must not be parallel to face_path.forward", /*substring=*/true);
  text = Scene(kTranslation, "        face_path: {bank: 2}\n");
  test::ExpectOneError(text, test::LineOf(text, "face_path"), 0, "bank", /*substring=*/true);
  text = Scene(kTranslation, face + "        sync: none\n");
  test::ExpectOneError(text, test::LineOf(text, "sync:"), 15,
                       "body 'box': actuators.rotation.sync is 'none', but face_path takes its "
                       "progress from the translation target");
  text = Scene(kTranslation, face + "        loop: true\n");
  test::ExpectOneError(text, test::LineOf(text, "loop: true"), 15,
                       "body 'box': actuators.rotation.loop must be the translation's with "
                       "face_path (it follows that path): the translation's loop is false; "
                       "leave it out");
  text = Scene(kTranslation, face + "        relative_to: box\n");
  test::ExpectOneError(text, test::LineOf(text, "relative_to"), 0,
                       "cannot go with face_path", /*substring=*/true);
}

}  // namespace
}  // namespace guidesim
