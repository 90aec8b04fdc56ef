// Rotation keys about one axis turn as written (issue 23.6; docs/scene-format.md, "Rotation
// keys"): a wheel keyed 0 then 237 degrees turns 237 about its axle (the short way was 123 the
// other way round, and the rolling wheel slid), 0 then 720 turns twice; keys about different
// axes keep the short way; `check` notes every key that turns more than 180 degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scene_text.h"
#include "sim/advice.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::LoadModel;

// A 2 kg ball (zero gravity) guided in rotation only through `keys` (YAML list items).
std::string Wheel(const std::string& keys, double duration = 8) {
  return R"(guidesim: 1
duration: )" + std::to_string(duration) + R"(
gravity: [0, 0, 0]
bodies:
  - name: wheel
    shape: {sphere: {radius: 0.3}}
    mass: 2
    actuators:
      rotation:
        max_torque: 50
        alpha: 0.2
        basic_angle: 10
        keys:
)" + keys;
}

// The angle turned about `axis` over the run, the integral of w . axis (unit: degrees), and
// the largest angular velocity off the axis (rad/s).
struct Turned {
  double about = 0, off = 0;
};
Turned RunWheel(const Model& m, const Vec3& axis) {
  World w(m);
  Turned t;
  test::Advance(w, m.duration, [&](const World& world) {
    const Vec3& om = world.state().bodies[0].w;
    t.about += RadToDeg(om.dot(axis) * m.timestep);
    t.off = std::max(t.off, (om - axis * om.dot(axis)).norm());
  });
  return t;
}

TEST(RotationKeys, TheLoaderKeepsTheTurnAsWritten) {
  const Model m = LoadModel(Wheel("          - {axis: [0, 0, 1], angle: 0}\n"
                                  "          - {axis: [0, 0, -1], angle: -237}\n"
                                  "          - {axis: [1, 0, 0], angle: 0}\n"
                                  "          - {axis: [0, 0, 1], angle: 10}\n"
                                  "          - {axis: [0, 1, 0], angle: 300}\n"
                                  "          - {quaternion: [1, 0, 0, 0]}\n"));
  const std::vector<Vec3>& t = m.bodies[0].rotation_actuator->turns;
  ASSERT_EQ(t.size(), 5u);
  EXPECT_LT((t[0] - Vec3(0, 0, DegToRad(237))).norm(), 1e-12);  // -z by -237: z by 237
  EXPECT_LT((t[1] - Vec3(0, 0, DegToRad(-237))).norm(), 1e-12); // to a 0 angle: any axis
  EXPECT_LT((t[2] - Vec3(0, 0, DegToRad(10))).norm(), 1e-12);   // from a 0 angle
  EXPECT_EQ(t[3], Vec3::Zero());  // different axes: the short way
  EXPECT_EQ(t[4], Vec3::Zero());  // a quaternion: the short way
}

TEST(RotationKeys, AWheelKeyed0Then237Turns237AboutItsAxle) {
  const Turned t = RunWheel(LoadModel(Wheel("          - {axis: [0, 0, 1], angle: 0}\n"
                                       "          - {axis: [0, 0, 1], angle: 237}\n")),
                       Vec3::UnitZ());
  std::printf("0 then 237: turned %.4f degrees about z, off-axis spin %.2g rad/s\n", t.about,
              t.off);
  EXPECT_NEAR(t.about, 237, 0.05);
  EXPECT_LT(t.off, 1e-9);
}

TEST(RotationKeys, AWheelKeyed0Then720TurnsTwice) {
  const Turned t = RunWheel(LoadModel(Wheel("          - {axis: [0, 0, 1], angle: 0}\n"
                                       "          - {axis: [0, 0, 1], angle: 720}\n", 14)),
                       Vec3::UnitZ());
  std::printf("0 then 720: turned %.4f degrees about z\n", t.about);
  EXPECT_NEAR(t.about, 720, 0.05);
  EXPECT_LT(t.off, 1e-9);
}

// Keys about different axes: the short way, as before. 0 about x, then 300 about y: the
// short way is 60 degrees about -y.
TEST(RotationKeys, KeysAboutDifferentAxesTakeTheShortWay) {
  const Model m = LoadModel(Wheel("          - {axis: [1, 0, 0], angle: 5}\n"
                                  "          - {axis: [0, 1, 0], angle: 300}\n"));
  World w(m);
  double turned = 0;
  test::Advance(w, m.duration, [&](const World& world) {
    turned += world.state().bodies[0].w.norm() * m.timestep;
  });
  const Quat a(Eigen::AngleAxisd(DegToRad(5), Vec3::UnitX()));
  const Quat b(Eigen::AngleAxisd(DegToRad(300), Vec3::UnitY()));
  const double shortest = RadToDeg(QuatAngleBetween(a, b));
  std::printf("different axes: turned %.3f degrees in all, the short way is %.3f\n",
              RadToDeg(turned), shortest);
  EXPECT_LT(shortest, 70);
  EXPECT_NEAR(RadToDeg(turned), shortest, 1.0);  // (a geodesic; the spline bends a little)
  EXPECT_LT(RadToDeg(QuatAngleBetween(w.state().bodies[0].q, b)), 0.1);
}

// check notes each key that turns more than 180 degrees, at the key's line and column; a
// turn of 170 degrees, or one about another axis, is not noted.
TEST(RotationKeys, CheckNotesEveryKeyPast180Degrees) {
  const std::string text = Wheel("          - {axis: [0, 0, 1], angle: 0}\n"
                                 "          - {axis: [0, 0, 1], angle: 237}\n"
                                 "          - {axis: [0, 0, 1], angle: 407}\n"
                                 "          - {axis: [0, 0, 1], angle: 1127}\n"
                                 "          - {axis: [1, 0, 0], angle: 300}\n", 30);
  const std::vector<Diagnostic> notes = Notes(LoadModel(text));
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0].loc.line, test::LineOf(text, "angle: 237"));
  EXPECT_EQ(notes[0].loc.col, 13);
  EXPECT_EQ(notes[1].loc.line, test::LineOf(text, "angle: 1127"));
  EXPECT_EQ(FormatNote(notes[0]),
            "scene.yaml:" + std::to_string(notes[0].loc.line) +
                ":13: note: body 'wheel': rotation key 1 turns 237 degrees about [0, 0, 1] from "
                "key 0, as written (in 2 pieces), not the short way (123 degrees)");
  EXPECT_NE(notes[1].message.find("turns 720 degrees"), std::string::npos) << notes[1].message;
  EXPECT_NE(notes[1].message.find("in 6 pieces"), std::string::npos) << notes[1].message;
  EXPECT_TRUE(Advise(LoadModel(text)).empty());
}

}  // namespace
}  // namespace guidesim
