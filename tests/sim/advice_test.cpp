// `guidesim check`'s warnings (sim/advice.h; issue 12, point 5): each with its reason, its
// numbers and its line, and none for a sound scene.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scene/loader.h"
#include "sim/advice.h"

namespace guidesim {
namespace {

std::vector<Diagnostic> AdviceOf(const std::string& text) {
  const LoadResult r = LoadSceneFromString(text, "scene.yaml", "");
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
  return r.model ? Advise(*r.model) : std::vector<Diagnostic>{};
}

const char* const kSound = R"(guidesim: 1
duration: 6
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - name: ball
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [0, 1, 0]
    deformable: {thickness: 0.05, stiffness: 1.0e6}
    actuators:
      translation:
        max_force: 30
        alpha: 0.2
        basic_distance: 0.5
        keys: [[0, 1, 0], [5, 1, 0]]
)";

TEST(Advice, ASoundSceneHasNone) { EXPECT_TRUE(AdviceOf(kSound).empty()); }

TEST(Advice, EachTroubleIsNamedWithItsNumbersAtItsLine) {
  std::string text = kSound;
  text.replace(text.find("duration: 6"), 11, "duration: 2\ntimestep: 0.2");
  text.replace(text.find("max_force: 30"), 13, "max_force: 5");
  text.replace(text.find("stiffness: 1.0e6"), 16, "stiffness: 1.0e11");
  text.replace(text.find("[5, 1, 0]"), 9, "[50, 1, 0]");
  const std::vector<Diagnostic> w = AdviceOf(text);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0].loc.line, 3);  // timestep
  EXPECT_NE(w[0].message.find("timestep 0.2 s is longer than the sensor's time constant, 0.1 s"),
            std::string::npos)
      << w[0].message;
  EXPECT_EQ(w[1].loc.line, 12);  // translation
  EXPECT_EQ(w[1].message,
            "body 'ball': max_force 5 N cannot hold the body against gravity, its weight m |g| "
            "being 9.81 N (1 kg): it will sag below its path");
  EXPECT_EQ(w[2].loc.line, 12);
  EXPECT_EQ(w[2].message,
            "body 'ball': at its cruise speed alpha x basic_distance / timestep = 0.5 m/s, its "
            "50 m path takes 100 s, longer than the 2 s the shot gives it: it will not reach its "
            "last key");
  EXPECT_EQ(w[3].loc.line, 10);  // deformable
  EXPECT_NE(w[3].message.find("body 'ball': its flesh (stiffness 1e+11 N/m^3) landing at 4.43 m/s "
                              "would need about"),
            std::string::npos)
      << w[3].message;
  EXPECT_NE(w[3].message.find("more than the 256 allowed"), std::string::npos) << w[3].message;
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// An orientation path the rotation actuator's cruise speed alpha x basic_angle / dt cannot
// turn through in the shot (the shipped wheel had basic_angle 1.4, meant as radians, read as
// degrees: 10.5 deg/s for 2250 degrees of keys); and the same path with a basic angle that
// can: no warning.
TEST(Advice, AnOrientationPathTooLongForItsCruiseSpeed) {
  const std::string text = R"(guidesim: 1
duration: 5
bodies:
  - name: wheel
    shape: {sphere: {radius: 0.3}}
    mass: 1
    actuators:
      rotation:
        max_torque: 10
        alpha: 0.15
        basic_angle: 1.4
        keys: [{axis: [0, 0, 1], angle: 0}, {axis: [0, 0, 1], angle: 90}, {axis: [0, 0, 1], angle: 180}]
)";
  const std::vector<Diagnostic> w = AdviceOf(text);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].loc.line, 8);
  // 0.15 x 1.4 deg / 0.02 s = 10.5 deg/s; 180 deg of keys (the spline's own turn, within
  // its chords' error) in 17.1 s.
  EXPECT_EQ(w[0].message,
            "body 'wheel': at its cruise speed alpha x basic_angle / timestep = 10.5 deg/s, its "
            "180 deg orientation path takes 17.1 s, longer than the 5 s the shot gives it: it "
            "will not reach its last key");
  std::string fast = text;
  fast.replace(fast.find("basic_angle: 1.4"), 16, "basic_angle: 10");
  EXPECT_TRUE(AdviceOf(fast).empty());
}

}  // namespace
}  // namespace guidesim
