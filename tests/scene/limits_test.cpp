// Tests of the scene limits (docs/scene-format.md, "Limits"): names that are identifiers,
// counts computed without overflow and refused past their limits, values that cannot be
// simulated refused at their line with the bound, radian-looking angles warned about, and the
// moving follow camera's keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <string>

#include "scene/loader.h"
#include "scene/model.h"
#include "scene_text.h"

namespace guidesim {
namespace {

LoadResult Load(const std::string& text, const std::string& file = "scene.yaml") {
  LoadOptions options;
  options.check_supported = false;
  return LoadSceneFromString(text, file, "", options);
}

using test::ExpectOneError;
using test::LineOf;

// Expects the scene to load with no warnings.
void ExpectNoWarnings(const std::string& text) {
  const LoadResult r = Load(text);
  ASSERT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.WarningTotal(), 0) << r.diagnostics.FormatWarnings();
}

// Expects the scene to load with exactly one warning at `line`, with exactly `message`.
void ExpectOneWarning(const std::string& text, int line, const std::string& message) {
  const LoadResult r = Load(text);
  ASSERT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  ASSERT_EQ(r.diagnostics.WarningTotal(), 1) << r.diagnostics.FormatWarnings();
  const Diagnostic& d = r.diagnostics.Warnings()[0];
  EXPECT_EQ(d.loc.line, line) << r.diagnostics.FormatWarnings();
  EXPECT_EQ(d.message, message);
  EXPECT_EQ(FormatWarning(d),
            "scene.yaml:" + std::to_string(line) + ":" + std::to_string(d.loc.col) +
                ": warning: " + message);
}

const char* const kHeader = "guidesim: 1\nduration: 2\n";

std::string OneBody(const std::string& body_lines) {
  return std::string(kHeader) + "bodies:\n  - name: ball\n" + body_lines;
}

// ---- names ---------------------------------------------------------------------------------

TEST(scene_limits, SceneNameThatIsAPathIsRefusedAtItsLine) {
  ExpectOneError("guidesim: 1\nname: /tmp/x\nduration: 1\n", 2, 7,
                 "name must be a scene name of only letters, digits, _ and - (got /tmp/x)");
  ExpectOneError("guidesim: 1\nname: ../x\nduration: 1\n", 2, 7,
                 "name must be a scene name of only letters, digits, _ and - (got ../x)");
  ExpectOneError("guidesim: 1\nname: \"a b\"\nduration: 1\n", 2, 7,
                 "name must be a scene name of only letters, digits, _ and - (got \"a b\")");
}

TEST(scene_limits, SceneNameLengthIsLimited) {
  const std::string ok(limits::kMaxNameLength, 'a');
  const LoadResult r = Load("guidesim: 1\nname: " + ok + "\nduration: 1\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.model->name, ok);
  ExpectOneError("guidesim: 1\nname: " + ok + "b\nduration: 1\n", 2, 7,
                 "name must be at most 64 characters long (got 65)");
}

TEST(scene_limits, BodyNameLengthIsLimited) {
  const std::string long_name(limits::kMaxNameLength + 1, 'b');
  ExpectOneError(std::string(kHeader) + "bodies:\n  - name: " + long_name +
                     "\n    shape: {sphere: {radius: 1}}\n",
                 4, 11, "bodies[0]: name must be at most 64 characters long (got 65)");
}

TEST(scene_limits, DefaultNameFromTheFileIsAnIdentifier) {
  auto name_of = [](const std::string& file) {
    const LoadResult r = Load("guidesim: 1\nduration: 1\n", file);
    EXPECT_TRUE(r.model) << r.diagnostics.Format();
    return r.model ? r.model->name : std::string();
  };
  EXPECT_EQ(name_of("scenes/bird.yaml"), "bird");
  EXPECT_EQ(name_of("/x/my scene.v2.yaml"), "my_scene_v2");
  EXPECT_EQ(name_of("dir/caf\xc3\xa9.yaml"), "caf__");
  EXPECT_EQ(name_of(".yaml"), "_yaml");  // a dot file: the whole name is the stem
  EXPECT_EQ(name_of(std::string(100, 'n') + ".yaml"), std::string(limits::kMaxNameLength, 'n'));
}

// ---- counts -------------------------------------------------------------------------------

TEST(scene_limits, CountsAreComputedWithoutOverflow) {
  Model m;
  m.duration = 1e300;
  m.fps = 1e6;
  EXPECT_EQ(m.FrameCount64(), INT64_MAX);
  EXPECT_EQ(m.FrameCount(), INT_MAX);
  m.duration = 2;
  m.fps = 30;
  EXPECT_EQ(m.FrameCount(), 61);
  m.duration = 0.7;
  EXPECT_EQ(m.FrameCount(), 22);
  m.duration = 1;
  m.timestep = 1e-300;
  EXPECT_EQ(m.StepCount(), INT64_MAX);
  m.timestep = 0.02;
  EXPECT_EQ(m.StepCount(), 50);
  m.duration = 0.05;
  EXPECT_EQ(m.StepCount(), 3);  // ceil(2.5)
}

TEST(scene_limits, TooManyFramesAreRefusedAtDuration) {
  const std::string text = "guidesim: 1\nduration: 100000000\nfps: 1000\ntimestep: 100\n";
  ExpectOneError(text, 2, 11,
                 "duration gives 100000000001 frames (duration 1e+08 s at 1000 fps); the limit "
                 "is 1000000 frames");
  ExpectOneError("guidesim: 1\nduration: 1e9\ntimestep: 1000\n", 2, 11,
                 "duration gives 30000000001 frames (duration 1e+09 s at 30 fps); the limit is "
                 "1000000 frames");
  ExpectOneError("guidesim: 1\nduration: 2\nfps: 1e6\n", 2, 11,
                 "duration gives 2000001 frames (duration 2 s at 1e+06 fps); the limit is "
                 "1000000 frames");
  // At the limit: accepted.
  const LoadResult r = Load("guidesim: 1\nduration: 999.999\nfps: 1000\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.model->FrameCount(), 1000000);
}

TEST(scene_limits, TooManyTimestepsAreRefusedAtDuration) {
  ExpectOneError("guidesim: 1\nduration: 1\ntimestep: 1e-300\n", 2, 11,
                 "duration gives 1e+300 timesteps (duration 1 s / timestep 1e-300 s); the limit "
                 "is 10000000 timesteps");
  ExpectOneError("guidesim: 1\nduration: 2\ntimestep: 1e-7\nsubsteps: 1\n", 2, 11,
                 "duration gives 20000000 timesteps (duration 2 s / timestep 1e-07 s); the limit "
                 "is 10000000 timesteps");
}

TEST(scene_limits, SubstepsAreLimited) {
  ExpectOneError("guidesim: 1\nduration: 2\nsubsteps: 2147483647\n", 3, 11,
                 "substeps must be at most 1000 substeps per timestep (got 2147483647)");
  ExpectOneError("guidesim: 1\nduration: 1000\ntimestep: 0.001\nsubsteps: 1000\n", 2, 11,
                 "duration gives 1000000000 physics substeps (1000000 timesteps x 1000 "
                 "substeps); the limit is 200000000 substeps");
  const LoadResult r = Load("guidesim: 1\nduration: 2\nsubsteps: 1000\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.model->substeps, 1000);
}

TEST(scene_limits, TimestepLongerThanTheDurationIsRefused) {
  ExpectOneError("guidesim: 1\nduration: 1\ntimestep: 2\n", 3, 11,
                 "timestep must not be longer than duration (got timestep 2 s, duration 1 s)");
  ExpectOneError("guidesim: 1\nduration: 0.01\n", 2, 11,
                 "duration must not be shorter than the default timestep 0.02 s (got 0.01 s); "
                 "set timestep");
  const LoadResult r = Load("guidesim: 1\nduration: 0.5\ntimestep: 0.5\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.model->StepCount(), 1);
}

TEST(scene_limits, CsvRowsAreCheckedAtDuration) {
  const std::string body = "\n    shape: {sphere: {radius: 1}}\n";
  // 2 / 1e-6 = 2e6 timesteps (+1) x 5 bodies > 1e7 rows.
  std::string text = "guidesim: 1\nduration: 2\ntimestep: 1e-6\nsubsteps: 1\nbodies:\n";
  for (int i = 0; i < 5; ++i) text += "  - name: b" + std::to_string(i) + body;
  const LoadResult r = Load(text);
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const std::optional<Diagnostic> d = CheckCsvRows(*r.model);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->loc.line, 2);
  EXPECT_EQ(d->loc.col, 11);
  EXPECT_EQ(d->message,
            "duration 2 s at timestep 1e-06 s gives 10000005 telemetry rows (2000001 times x 5 "
            "bodies); --csv is limited to 10000000 rows (shorten the duration or lengthen the "
            "timestep)");
  // Four bodies: 8000004 rows, within the limit.
  Model four = *r.model;
  four.bodies.pop_back();
  EXPECT_FALSE(CheckCsvRows(four).has_value());
}

TEST(scene_limits, TooManyBodiesAreRefusedAtTheList) {
  // Empty maps keep the file small (400 kB) and quick to parse: the count is checked first.
  std::string text = std::string(kHeader) + "bodies: [{}";
  for (int i = 1; i <= limits::kMaxBodies; ++i) text += ", {}";
  text += "]\n";
  ExpectOneError(text, 3, 9, "bodies has 100001 bodies; the limit is 100000 bodies");
}

// ---- values that cannot be simulated -------------------------------------------------------

TEST(scene_limits, AbsurdLengthsAreRefusedWithTheBound) {
  const std::string reason = "): lengths outside this range cannot be simulated in double precision";
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1e300}}\n"), 5, 30,
                 "body 'ball': shape.sphere.radius must be between 1e-06 and 1e+06 m (got 1e300" +
                     reason);
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1e-300}}\n"), 5, 30,
                 "body 'ball': shape.sphere.radius must be between 1e-06 and 1e+06 m (got 1e-300" +
                     reason);
  ExpectOneError(OneBody("    shape: {box: {size: [1, 1e7, 1]}}\n"), 5, 29,
                 "body 'ball': shape.box.size[1] must be between 1e-06 and 1e+06 m (got 1e7" +
                     reason);
  ExpectOneError(OneBody("    shape: {capsule: {radius: 0.1, length: 2e6}}\n"), 5, 44,
                 "body 'ball': shape.capsule.length must be between 1e-06 and 1e+06 m (got 2e6" +
                     reason);
}

TEST(scene_limits, AbsurdPositionsAndSpeedsAreRefused) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    position: [0, 1e300, 0]\n"), 6,
                 19,
                 "body 'ball': position[1] must be within +-1e+06 m (got 1e300): coordinates past "
                 "this are too coarse to simulate in double precision");
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    velocity: [1e300, 0, 0]\n"), 6,
                 15, "body 'ball': velocity is a speed of magnitude 1e+300 m/s; the limit is "
                     "100000 m/s");
  ExpectOneError(
      OneBody("    shape: {sphere: {radius: 1}}\n    angular_velocity: [0, 2e6, 0]\n"), 6, 23,
      "body 'ball': angular_velocity is an angular speed of magnitude 2e+06 degrees/s; the "
      "limit is 1e+06 degrees/s");
  ExpectOneError("guidesim: 1\nduration: 1\ngravity: [0, -1e300, 0]\n", 3, 10,
                 "gravity is an acceleration of magnitude 1e+300 m/s^2; the limit is 10000 m/s^2");
  // Ordinary values pass.
  ExpectNoWarnings(OneBody("    shape: {sphere: {radius: 0.3}}\n    position: [1e5, 2, -3]\n"
                           "    velocity: [300, 0, 0]\n    angular_velocity: [0, 3600, 0]\n"));
}

TEST(scene_limits, AbsurdMassesAreRefused) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    mass: 1e300\n"), 6, 11,
                 "body 'ball': mass must be between 1e-09 and 1e+12 kg (got 1e300): masses "
                 "outside this range cannot be simulated");
  // The computed mass: density x volume, at the density key.
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    density: 1e300\n"), 6, 5,
                 "body 'ball': the mass from density 1e+300 kg/m^3 and the shape's volume 4.18879 "
                 "m^3 is 4.18879e+300 kg, outside the limits 1e-09 .. 1e+12 kg; give a density "
                 "or a mass in range");
  // A micron sphere at the default density: at the shape key.
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1e-5}}\n"), 5, 5,
                 "body 'ball': the mass from density 1000 kg/m^3 and the shape's volume "
                 "4.18879e-15 m^3 is 4.18879e-12 kg, outside the limits 1e-09 .. 1e+12 kg; give "
                 "a density or a mass in range");
  // ... which a given mass makes fine; static bodies have no mass.
  ExpectNoWarnings(OneBody("    shape: {sphere: {radius: 1e-5}}\n    mass: 0.001\n"));
  ExpectNoWarnings(OneBody("    type: static\n    shape: {sphere: {radius: 1e-5}}\n"));
}

TEST(scene_limits, AbsurdForcesAreRefused) {
  const std::string text = OneBody(
      "    shape: {sphere: {radius: 0.3}}\n"
      "    actuators:\n"
      "      translation: {max_force: 1e300, basic_distance: 0.5, keys: [[0, 0, 0], [1, 0, 0]]}\n");
  ExpectOneError(text, LineOf(text, "max_force"), 0,
                 "body 'ball': actuators.translation.max_force must be at most 1e+12 N (got 1e300)");
}

// ---- radian-looking angles -----------------------------------------------------------------

TEST(scene_limits, SmallFovWarns) {
  const std::string text = "guidesim: 1\nduration: 1\ncamera: {position: [0, 1, 5], fov: 0.8}\n";
  ExpectOneWarning(text, 3, "camera.fov is 0.8 degrees, which looks like an angle in radians (0.8 "
                            "rad = 45.8 degrees); fov is in degrees");
  ExpectNoWarnings("guidesim: 1\nduration: 1\ncamera: {position: [0, 1, 5], fov: 5}\n");
  ExpectNoWarnings("guidesim: 1\nduration: 1\ncamera: {position: [0, 1, 5], fov: 30}\n");
}

TEST(scene_limits, RadianLookingRotationAnglesWarn) {
  const std::string text =
      OneBody("    shape: {sphere: {radius: 0.3}}\n    rotation: {axis: [0, 1, 0], angle: 1.5708}\n");
  ExpectOneWarning(text, 6,
                   "body 'ball': rotation.angle is 1.5708 degrees, which looks like an angle in "
                   "radians (1.5708 rad = 90 degrees); angles in scene files are in degrees");
  const LoadResult r = Load(OneBody("    shape: {sphere: {radius: 0.3}}\n"
                                    "    rotation: {axis: [0, 1, 0], angle: -3.1416}\n"));
  ASSERT_EQ(r.diagnostics.WarningTotal(), 1);
  EXPECT_NE(r.diagnostics.Warnings()[0].message.find("(-3.1416 rad = -180 degrees)"),
            std::string::npos);
  // Ordinary degrees do not: whole and half numbers, and values far from k pi/12.
  for (const char* deg : {"30", "2.5", "5.5", "90", "3", "0.1", "1.2", "3.6", "45", "180"}) {
    ExpectNoWarnings(OneBody("    shape: {sphere: {radius: 0.3}}\n    rotation: {axis: [0, 1, 0], "
                             "angle: " + std::string(deg) + "}\n"));
  }
  for (const char* rad : {"0.7854", "3.14", "6.2832", "1.57", "0.5236"}) {
    const LoadResult w = Load(OneBody("    shape: {sphere: {radius: 0.3}}\n    rotation: {axis: "
                                      "[0, 1, 0], angle: " + std::string(rad) + "}\n"));
    EXPECT_EQ(w.diagnostics.WarningTotal(), 1) << rad;
  }
}

TEST(scene_limits, RadianLookingBasicAngleAndLimitsWarn) {
  const std::string text =
      std::string(kHeader) +
      "bodies:\n"
      "  - name: a\n    shape: {sphere: {radius: 0.3}}\n"
      "  - name: b\n    shape: {sphere: {radius: 0.3}}\n    position: [1, 0, 0]\n"
      "    actuators:\n"
      "      rotation:\n"
      "        max_torque: 1\n"
      "        basic_angle: 0.7854\n"
      "        keys: [{axis: [0, 1, 0], angle: 0}, {axis: [0, 1, 0], angle: 90}]\n"
      "joints:\n"
      "  - {type: hinge, bodies: [a, b], anchor: [0.5, 0, 0], axis: [0, 0, 1], limits: [-1.5708, "
      "45]}\n";
  const LoadResult r = Load(text);
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  ASSERT_EQ(r.diagnostics.WarningTotal(), 2) << r.diagnostics.FormatWarnings();
  EXPECT_EQ(r.diagnostics.Warnings()[0].loc.line, LineOf(text, "basic_angle"));
  EXPECT_EQ(r.diagnostics.Warnings()[0].message,
            "body 'b': actuators.rotation.basic_angle is 0.7854 degrees, which looks like an "
            "angle in radians (0.7854 rad = 45 degrees); angles in scene files are in degrees");
  EXPECT_EQ(r.diagnostics.Warnings()[1].loc.line, LineOf(text, "limits"));
  EXPECT_EQ(r.diagnostics.Warnings()[1].message,
            "joints[0]: limits[0] is -1.5708 degrees, which looks like an angle in radians "
            "(-1.5708 rad = -90 degrees); angles in scene files are in degrees");
}

TEST(scene_limits, WarningsDoNotHideErrors) {
  const LoadResult r = Load("guidesim: 1\nduration: -1\ncamera: {fov: 0.5}\n");
  EXPECT_FALSE(r.model);
  EXPECT_EQ(r.diagnostics.Total(), 1);
  EXPECT_EQ(r.diagnostics.WarningTotal(), 1);
  EXPECT_EQ(r.diagnostics.Format(), "scene.yaml:2:11: error: duration must be > 0 (got -1)\n");
  EXPECT_EQ(r.diagnostics.FormatWarnings().rfind("scene.yaml:3:15: warning: camera.fov is 0.5", 0),
            0u)
      << r.diagnostics.FormatWarnings();
}

TEST(scene_limits, WarningsAreCappedAndCounted) {
  std::string text = std::string(kHeader) + "bodies:\n";
  for (int i = 0; i < 25; ++i) {
    text += "  - {name: b" + std::to_string(i) +
            ", shape: {sphere: {radius: 0.3}}, rotation: {axis: [0, 1, 0], angle: 1.5708}}\n";
  }
  const LoadResult r = Load(text);
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.WarningTotal(), 25);
  EXPECT_EQ(r.diagnostics.Warnings().size(), static_cast<size_t>(Diagnostics::kMaxWarnings));
  const std::string all = r.diagnostics.FormatWarnings();
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 21);
  EXPECT_NE(all.find("\nwarning: 5 more warning(s) not shown\n"), std::string::npos) << all;
}

// ---- follow camera ---------------------------------------------------------------------------

const char* const kBall =
    "bodies:\n  - name: ball\n    shape: {sphere: {radius: 0.3}}\n    position: [1, 2, 3]\n";

TEST(scene_limits, FollowCameraMapForm) {
  const LoadResult r = Load(std::string(kHeader) + kBall +
                            "camera: {follow: {body: ball, offset: [0, 1, 6], smoothing: 0.5}}\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const Camera& c = r.model->camera;
  EXPECT_TRUE(c.follow_moves);
  EXPECT_EQ(c.follow, "ball");
  EXPECT_EQ(c.follow_index, 0);
  EXPECT_EQ(c.follow_offset, Vec3(0, 1, 6));
  EXPECT_EQ(c.follow_smoothing, 0.5);
}

TEST(scene_limits, FollowCameraDefaultOffsetKeepsTheFilesView) {
  const LoadResult r =
      Load(std::string(kHeader) + kBall + "camera: {position: [1, 4, 13], follow: {body: ball}}\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_TRUE(r.model->camera.follow_moves);
  EXPECT_EQ(r.model->camera.follow_offset, Vec3(0, 2, 10));
  EXPECT_EQ(r.model->camera.follow_smoothing, 0);
  // The aim-only form does not move.
  const LoadResult aim = Load(std::string(kHeader) + kBall + "camera: {follow: ball}\n");
  ASSERT_TRUE(aim.model) << aim.diagnostics.Format();
  EXPECT_FALSE(aim.model->camera.follow_moves);
}

TEST(scene_limits, FollowCameraErrors) {
  const std::string base = std::string(kHeader) + kBall;
  ExpectOneError(base + "camera: {follow: {body: bal}}\n", 7, 25,
                 "camera.follow.body names an unknown body 'bal' (did you mean 'ball'?)");
  ExpectOneError(base + "camera: {follow: {body: ball, smoothing: -1}}\n", 7, 42,
                 "camera.follow.smoothing must be >= 0 (got -1)");
  ExpectOneError(base + "camera: {follow: {body: ball, offset: [0, 0, 0]}}\n", 7, 39,
                 "camera.follow.offset must not be zero: the camera would sit at the body's "
                 "origin");
  ExpectOneError(base + "camera: {follow: {body: ball, offset: [0, 5, 0]}}\n", 7, 39,
                 "camera.follow.offset gives a view direction parallel to camera.up [0, 1, 0]; "
                 "set camera.up");
  ExpectOneError(base + "camera: {position: [0, 1, 5], follow: {body: ball, offset: [0, 1, 5]}}\n",
                 7, 52,
                 "camera.follow.offset and camera.position are given together; give only one (the "
                 "camera starts at the body's position + offset)");
  ExpectOneError(base + "camera: {position: [1, 2, 3], follow: {body: ball}}\n", 7, 20,
                 "camera.position is the followed body's initial position: the camera would sit "
                 "at its origin; move it or give follow.offset");
  ExpectOneError(base + "camera: {follow: {body: ball, zoom: 2}}\n", 7, 31,
                 "unknown key 'camera.follow.zoom'");
}

}  // namespace
}  // namespace guidesim
