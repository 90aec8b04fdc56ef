// Tests of the scene key `deformable` (issue 11, docs/scene-format.md "deformable"): every
// accepted form with its defaults, and every refusal with its message, line and column.
#include <gtest/gtest.h>

#include <string>

#include "scene/loader.h"
#include "scene/model.h"
#include "scene_text.h"

namespace guidesim {
namespace {

using test::ExpectOneError;
using test::LineOf;
using test::LoadText;

// Lines 1-4; the body's keys start at line 5.
const char* const kHead = "guidesim: 1\nduration: 2\nbodies:\n  - name: ball\n";

// A scene whose body `ball` has `shape` on line 5 and `deformable:` on line 6, followed by
// `keys` (lines of the deformable map, indented by 6 spaces, from line 7).
std::string Scene(const std::string& keys, const std::string& shape = "{sphere: {radius: 0.3}}",
                  const std::string& type = "") {
  std::string text = std::string(kHead) + "    shape: " + shape + "\n    deformable:\n" + keys;
  if (!type.empty()) text += "    type: " + type + "\n";
  return text;
}

const std::string kRequired = "      thickness: 0.1\n      stiffness: 1.0e5\n";

// The deformable part of the one body of `text`, which must load (with the "not supported"
// checks on, as the program reads it).
Deformable Loaded(const std::string& text, const std::string& base_dir = "") {
  const LoadResult r = LoadSceneFromString(text, "scene.yaml", base_dir);
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
  if (!r.model || r.model->bodies.empty() || !r.model->bodies[0].deformable) {
    ADD_FAILURE() << "no deformable body";
    return {};
  }
  EXPECT_EQ(r.diagnostics.WarningTotal(), 0) << r.diagnostics.FormatWarnings();
  return *r.model->bodies[0].deformable;
}

// ---- accepted forms --------------------------------------------------------------------

TEST(scene_deformable, EveryKeyIsRead) {
  const Deformable d = Loaded(Scene(kRequired +
                                    "      damping: 2\n"
                                    "      bulge: 0.9\n"
                                    "      bulge_width: 0.02\n"));
  EXPECT_DOUBLE_EQ(d.thickness, 0.1);
  EXPECT_DOUBLE_EQ(d.stiffness, 1e5);
  EXPECT_DOUBLE_EQ(d.damping, 2);
  ASSERT_TRUE(d.bulge);
  EXPECT_DOUBLE_EQ(*d.bulge, 0.9);  // any ratio once the width is given
  ASSERT_TRUE(d.bulge_width);
  EXPECT_DOUBLE_EQ(*d.bulge_width, 0.02);
  EXPECT_EQ(d.loc.file, "scene.yaml");
  EXPECT_EQ(d.loc.line, 6);  // the `deformable` key
  EXPECT_EQ(d.loc.col, 5);
}

TEST(scene_deformable, OnlyTheRequiredKeysGiveTheDefaults) {
  const Deformable d = Loaded(Scene(kRequired));
  EXPECT_DOUBLE_EQ(d.thickness, 0.1);
  EXPECT_DOUBLE_EQ(d.stiffness, 1e5);
  EXPECT_EQ(d.damping, 0);          // elastic
  EXPECT_FALSE(d.bulge);            // the volume-preserving ratio, about 0.41
  EXPECT_FALSE(d.bulge_width);      // twice the indentation
}

TEST(scene_deformable, FlowMapIsRead) {
  const Deformable d = Loaded(std::string(kHead) +
                              "    shape: {sphere: {radius: 0.3}}\n"
                              "    deformable: {thickness: 0.05, stiffness: 2e6, damping: 0}\n");
  EXPECT_DOUBLE_EQ(d.thickness, 0.05);
  EXPECT_DOUBLE_EQ(d.stiffness, 2e6);
  EXPECT_EQ(d.damping, 0);
  EXPECT_EQ(d.loc.line, 6);
}

TEST(scene_deformable, RigidBodiesHaveNone) {
  const Model m = test::LoadModel(std::string(kHead) + "    shape: {sphere: {radius: 0.3}}\n");
  ASSERT_EQ(m.bodies.size(), 1u);
  EXPECT_FALSE(m.bodies[0].deformable);
}

TEST(scene_deformable, EveryShapeWithACoreIsAccepted) {
  EXPECT_DOUBLE_EQ(Loaded(Scene(kRequired, "{capsule: {radius: 0.2, length: 1}}")).thickness, 0.1);
  EXPECT_DOUBLE_EQ(Loaded(Scene(kRequired, "{box: {size: [1, 0.3, 2]}}")).thickness, 0.1);
  EXPECT_DOUBLE_EQ(Loaded(Scene(kRequired, "{cylinder: {radius: 0.5, length: 0.25}}")).thickness,
                   0.1);
  // Static bodies too (a soft floor block), with their own damping.
  const Deformable d =
      Loaded(Scene(kRequired + "      damping: 5\n", "{box: {size: [4, 0.5, 4]}}", "static"));
  EXPECT_DOUBLE_EQ(d.damping, 5);
}

TEST(scene_deformable, BulgeWithoutWidthIsZeroOrBetweenAThirdAndTwoThirds) {
  EXPECT_EQ(*Loaded(Scene(kRequired + "      bulge: 0\n")).bulge, 0);  // no bulge
  EXPECT_DOUBLE_EQ(*Loaded(Scene(kRequired + "      bulge: 0.41\n")).bulge, 0.41);
  EXPECT_DOUBLE_EQ(*Loaded(Scene(kRequired + "      bulge: 0.3333333333333333\n")).bulge, 1.0 / 3);
  EXPECT_DOUBLE_EQ(*Loaded(Scene(kRequired + "      bulge: 0.666\n")).bulge, 0.666);
  // The largest accepted values of the ranges.
  EXPECT_DOUBLE_EQ(Loaded(Scene("      thickness: 0.1\n      stiffness: 1e12\n"
                                "      damping: 1000\n      bulge: 100\n      bulge_width: 1\n"))
                       .stiffness,
                   1e12);
}

TEST(scene_deformable, ThicknessJustUnderTheHalfSizeIsAccepted) {
  EXPECT_DOUBLE_EQ(Loaded(Scene("      thickness: 0.2999\n      stiffness: 1e5\n")).thickness,
                   0.2999);
  // A cylinder whose length is its smallest size: thickness under half the length only.
  EXPECT_DOUBLE_EQ(Loaded(Scene("      thickness: 0.1999\n      stiffness: 1e5\n",
                                "{cylinder: {radius: 1, length: 0.4}}"))
                       .thickness,
                   0.1999);
}

TEST(scene_deformable, TheFormatReferenceExampleLoads) {
  // docs/scene-format.md, "deformable": the 0.5 kg ball.
  const Model m = test::LoadModel(R"(guidesim: 1
duration: 3
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
  - name: ball
    shape: {sphere: {radius: 0.2}}
    mass: 0.5
    position: [0, 2.2, 0]     # its lowest point 2 m above a floor at y = 0
    deformable: {thickness: 0.08, stiffness: 1.0e6, damping: 0.1}
)");
  ASSERT_EQ(m.bodies.size(), 2u);
  EXPECT_FALSE(m.bodies[0].deformable);
  ASSERT_TRUE(m.bodies[1].deformable);
  EXPECT_DOUBLE_EQ(m.bodies[1].deformable->thickness, 0.08);
  EXPECT_DOUBLE_EQ(m.bodies[1].deformable->stiffness, 1e6);
  EXPECT_DOUBLE_EQ(m.bodies[1].deformable->damping, 0.1);
  EXPECT_EQ(m.bodies[1].deformable->loc.line, 11);
}

// ---- refusals ----------------------------------------------------------------------------

TEST(scene_deformable, ShapesWithoutACoreAreRefusedAtTheKey) {
  const std::string tail =
      " shape: a deformable body's shape must be a sphere, capsule, box or cylinder (its core "
      "is the shape shrunk by the thickness)";
  ExpectOneError(Scene(kRequired, "{plane: {}}", "static"), 6, 5,
                 "body 'ball': deformable is not allowed on a body with a plane" + tail);
  ExpectOneError(Scene(kRequired, "{compound: [{shape: {sphere: {radius: 0.5}}}]}"), 6, 5,
                 "body 'ball': deformable is not allowed on a body with a compound" + tail);
  ExpectOneError(Scene(kRequired, "{mesh: {file: cube.obj}}"), 6, 5,
                 "body 'ball': deformable is not allowed on a body with a mesh" + tail,
                 /*substring=*/false, test::kAssetsDir);
  ExpectOneError(Scene(kRequired, "{mesh: {file: floor_bumps.obj, collision: mesh}}", "static"),
                 6, 5, "body 'ball': deformable is not allowed on a body with a mesh" + tail,
                 /*substring=*/false, test::kAssetsDir);
}

TEST(scene_deformable, RequiredKeysAreRefusedWhenMissing) {
  // A missing key is reported at its map (the first key of the block, line 7 column 7).
  ExpectOneError(Scene("      stiffness: 1e5\n"), 7, 7,
                 "body 'ball': missing required key 'deformable.thickness'");
  ExpectOneError(Scene("      thickness: 0.1\n"), 7, 7,
                 "body 'ball': missing required key 'deformable.stiffness'");
  // Both at once, at the empty map.
  const LoadResult r =
      LoadText(std::string(kHead) + "    shape: {sphere: {radius: 0.3}}\n    deformable: {}\n");
  EXPECT_FALSE(r.model);
  EXPECT_EQ(r.diagnostics.Format(),
            "scene.yaml:6:17: error: body 'ball': missing required key 'deformable.thickness'\n"
            "scene.yaml:6:17: error: body 'ball': missing required key 'deformable.stiffness'\n");
}

TEST(scene_deformable, NotAMapIsRefused) {
  ExpectOneError(std::string(kHead) + "    shape: {sphere: {radius: 0.3}}\n    deformable: true\n",
                 6, 17, "body 'ball': deformable must be a map (got true)");
}

TEST(scene_deformable, UnknownAndDuplicateKeysAreRefused) {
  ExpectOneError(Scene(kRequired + "      stifness: 3\n"), 9, 7,
                 "body 'ball': unknown key 'deformable.stifness' (did you mean 'stiffness'?)");
  ExpectOneError(Scene(kRequired + "      restitution: 0.5\n"), 9, 7,
                 "body 'ball': unknown key 'deformable.restitution'", /*substring=*/true);
  ExpectOneError(Scene(kRequired + "      thickness: 0.2\n"), 9, 7, "thickness",
                 /*substring=*/true);
}

TEST(scene_deformable, ThicknessMustBeAPositiveLength) {
  ExpectOneError(Scene("      thickness: 0\n      stiffness: 1e5\n"), 7, 18,
                 "body 'ball': deformable.thickness must be > 0 (got 0)");
  ExpectOneError(Scene("      thickness: -0.1\n      stiffness: 1e5\n"), 7, 18,
                 "body 'ball': deformable.thickness must be > 0 (got -0.1)");
  ExpectOneError(Scene("      thickness: 1e-9\n      stiffness: 1e5\n"), 7, 18,
                 "body 'ball': deformable.thickness must be between 1e-06 and 1e+06 m (got "
                 "1e-9): lengths outside this range cannot be simulated in double precision");
  ExpectOneError(Scene("      thickness: thin\n      stiffness: 1e5\n"), 7, 18,
                 "body 'ball': deformable.thickness must be a number (got thin)");
}

TEST(scene_deformable, ThicknessMustBeUnderTheSmallestHalfSize) {
  const std::string why = "): the core is the shape shrunk by the thickness";
  ExpectOneError(Scene("      thickness: 0.3\n      stiffness: 1e5\n"), 7, 18,
                 "body 'ball': deformable.thickness must be less than the shape's smallest "
                 "half-size, here the sphere's radius 0.3 m (got 0.3" + why);
  ExpectOneError(Scene("      thickness: 0.5\n      stiffness: 1e5\n",
                       "{capsule: {radius: 0.2, length: 2}}"),
                 7, 18,
                 "body 'ball': deformable.thickness must be less than the shape's smallest "
                 "half-size, here the capsule's radius 0.2 m (got 0.5" + why);
  ExpectOneError(Scene("      thickness: 0.15\n      stiffness: 1e5\n",
                       "{box: {size: [1, 0.3, 2]}}"),
                 7, 18,
                 "body 'ball': deformable.thickness must be less than the shape's smallest "
                 "half-size, here half the box's smallest edge 0.15 m (got 0.15" + why);
  ExpectOneError(Scene("      thickness: 0.25\n      stiffness: 1e5\n",
                       "{cylinder: {radius: 0.2, length: 1}}"),
                 7, 18,
                 "body 'ball': deformable.thickness must be less than the shape's smallest "
                 "half-size, here the cylinder's radius 0.2 m (got 0.25" + why);
  ExpectOneError(Scene("      thickness: 0.25\n      stiffness: 1e5\n",
                       "{cylinder: {radius: 1, length: 0.4}}"),
                 7, 18,
                 "body 'ball': deformable.thickness must be less than the shape's smallest "
                 "half-size, here half the cylinder's length 0.2 m (got 0.25" + why);
}

TEST(scene_deformable, ThicknessIsNotCheckedAgainstAShapeInError) {
  // Only the radius is reported: the shape's size is unknown.
  ExpectOneError(Scene("      thickness: 0.5\n      stiffness: 1e5\n", "{sphere: {radius: -1}}"),
                 5, 30, "body 'ball': shape.sphere.radius must be > 0 (got -1)");
}

TEST(scene_deformable, StiffnessMustBePositiveAndAtMostTheLimit) {
  ExpectOneError(Scene("      thickness: 0.1\n      stiffness: 0\n"), 8, 18,
                 "body 'ball': deformable.stiffness must be > 0 (got 0)");
  ExpectOneError(Scene("      thickness: 0.1\n      stiffness: -5\n"), 8, 18,
                 "body 'ball': deformable.stiffness must be > 0 (got -5)");
  ExpectOneError(Scene("      thickness: 0.1\n      stiffness: 1.5e12\n"), 8, 18,
                 "body 'ball': deformable.stiffness must be at most 1e+12 N/m^3 (got 1.5e12)");
  ExpectOneError(Scene("      thickness: 0.1\n      stiffness: .inf\n"), 8, 18,
                 "body 'ball': deformable.stiffness must be a finite number (got .inf)");
  ExpectOneError(Scene("      thickness: 0.1\n      stiffness: [1]\n"), 8, 18,
                 "body 'ball': deformable.stiffness must be a number (got a list)");
}

TEST(scene_deformable, DampingMustBeNonNegativeAndAtMostTheLimit) {
  ExpectOneError(Scene(kRequired + "      damping: -0.5\n"), 9, 16,
                 "body 'ball': deformable.damping must be >= 0 (got -0.5)");
  ExpectOneError(Scene(kRequired + "      damping: 1001\n"), 9, 16,
                 "body 'ball': deformable.damping must be at most 1000 s/m (got 1001)");
  ExpectOneError(Scene(kRequired + "      damping: .nan\n"), 9, 16,
                 "body 'ball': deformable.damping must be a finite number (got .nan)");
}

TEST(scene_deformable, BulgeIsRefusedOutsideItsRange) {
  const std::string fold =
      "): with the default width, twice the indentation, the bulge folds over from 2/3 and has "
      "more than one hump below 1/3";
  const std::string must = "body 'ball': deformable.bulge must be 0 or at least 1/3 and less "
                           "than 2/3 when bulge_width is not given (got ";
  ExpectOneError(Scene(kRequired + "      bulge: 0.2\n"), 9, 14, must + "0.2" + fold);
  ExpectOneError(Scene(kRequired + "      bulge: 0.3333\n"), 9, 14, must + "0.3333" + fold);
  ExpectOneError(Scene(kRequired + "      bulge: 0.67\n"), 9, 14, must + "0.67" + fold);
  ExpectOneError(Scene(kRequired + "      bulge: 0.6666666666666666\n"), 9, 14,
                 must + "0.6666666666666666" + fold);
  ExpectOneError(Scene(kRequired + "      bulge: 1\n"), 9, 14, must + "1" + fold);
  ExpectOneError(Scene(kRequired + "      bulge: -0.1\n"), 9, 14,
                 "body 'ball': deformable.bulge must be >= 0 (got -0.1)");
  ExpectOneError(Scene(kRequired + "      bulge: 101\n      bulge_width: 1\n"), 9, 14,
                 "body 'ball': deformable.bulge must be at most 100 (got 101): the bulge's "
                 "height over the indentation");
  // A bulge_width in error still counts as given: only its own error.
  ExpectOneError(Scene(kRequired + "      bulge: 0.9\n      bulge_width: 0\n"), 10, 20,
                 "body 'ball': deformable.bulge_width must be > 0 (got 0)");
}

TEST(scene_deformable, BulgeWidthMustBeAPositiveLength) {
  ExpectOneError(Scene(kRequired + "      bulge_width: -1\n"), 9, 20,
                 "body 'ball': deformable.bulge_width must be > 0 (got -1)");
  ExpectOneError(Scene(kRequired + "      bulge_width: 2e6\n"), 9, 20,
                 "body 'ball': deformable.bulge_width must be between 1e-06 and 1e+06 m (got "
                 "2e6): lengths outside this range cannot be simulated in double precision");
}

TEST(scene_deformable, EveryErrorIsReportedAtOnceInFileOrder) {
  const std::string text = std::string(kHead) +
                           "    shape: {mesh: {file: cube.obj}}\n"
                           "    deformable:\n"
                           "      thickness: 0\n"
                           "      stiffness: 1e13\n"
                           "      damping: -1\n"
                           "      bulge: 0.1\n"
                           "      bulge_width: 0\n"
                           "      squish: 1\n"
                           "  - name: pebble\n"
                           "    shape: {sphere: {radius: 0.1}}\n"
                           "    deformable: {stiffness: 1e5, thickness: 0.1}\n";
  const LoadResult r = LoadText(text, test::kAssetsDir);
  EXPECT_FALSE(r.model);
  struct Expected {
    int line, col;
    std::string message;
  };
  const std::vector<Expected> expected = {
      {6, 5,
       "body 'ball': deformable is not allowed on a body with a mesh shape: a deformable body's "
       "shape must be a sphere, capsule, box or cylinder (its core is the shape shrunk by the "
       "thickness)"},
      {7, 18, "body 'ball': deformable.thickness must be > 0 (got 0)"},
      {8, 18, "body 'ball': deformable.stiffness must be at most 1e+12 N/m^3 (got 1e13)"},
      {9, 16, "body 'ball': deformable.damping must be >= 0 (got -1)"},
      {11, 20, "body 'ball': deformable.bulge_width must be > 0 (got 0)"},
      {12, 7, "body 'ball': unknown key 'deformable.squish'"},
      {15, 45,
       "body 'pebble': deformable.thickness must be less than the shape's smallest half-size, "
       "here the sphere's radius 0.1 m (got 0.1): the core is the shape shrunk by the "
       "thickness"},
  };
  ASSERT_EQ(r.diagnostics.Total(), static_cast<int>(expected.size())) << r.diagnostics.Format();
  for (size_t i = 0; i < expected.size(); ++i) {
    const Diagnostic& d = r.diagnostics.Items()[i];
    EXPECT_EQ(d.loc.line, expected[i].line) << i << ": " << d.message;
    EXPECT_EQ(d.loc.col, expected[i].col) << i << ": " << d.message;
    EXPECT_EQ(d.message, expected[i].message);
  }
  EXPECT_EQ(LineOf(text, "squish"), 12);
}

TEST(scene_deformable, ErrorsArePrintedAsFileLineColumn) {
  const LoadResult r = LoadText(Scene("      thickness: 0.1\n      stiffness: 0\n"));
  EXPECT_EQ(r.diagnostics.Format(),
            "scene.yaml:8:18: error: body 'ball': deformable.stiffness must be > 0 (got 0)\n");
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// A visual mesh would be drawn instead of the deformed surface: refused, at the key.
TEST(scene_deformable, VisualIsRefused) {
  const std::string text = std::string(kHead) +
                           "    shape: {sphere: {radius: 0.3}}\n"
                           "    visual: {mesh: {file: ball.obj}}\n"
                           "    deformable: {thickness: 0.1, stiffness: 1e5}\n";
  const LoadResult r = LoadText(text);
  EXPECT_FALSE(r.model.has_value());
  bool found = false;
  for (const Diagnostic& d : r.diagnostics.Items()) {
    if (d.message.find("deformable cannot go with visual") == std::string::npos) continue;
    found = true;
    EXPECT_EQ(d.loc.line, 7);
    EXPECT_EQ(d.loc.col, 5);
  }
  EXPECT_TRUE(found) << r.diagnostics.Format();
}

}  // namespace
}  // namespace guidesim
