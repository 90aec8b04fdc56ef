// The YAML reading layer on hostile and mistaken input: it never hangs, crashes, allocates
// without bound or gives a false error, and every error is `file:line:col: error: message`
// with a message that helps. Big inputs are generated here at run time, never committed.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "scene/loader.h"
#include "scene/yaml_reader.h"
#include "scene_text.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using scene_internal::EditDistance;
using scene_internal::EditDistanceAtMost;
using scene_internal::EscapeText;
using scene_internal::IsCleanText;

LoadResult Load(const std::string& text) { return test::LoadText(text); }

// Exactly one error, at line:col, whose message is `message` (or contains it), with never a
// raw control byte or invalid UTF-8 in it.
void ExpectOneError(const std::string& text, int line, int col, const std::string& message,
                    bool substring = false) {
  const std::string got = test::ExpectOneError(text, line, col, message, substring);
  EXPECT_TRUE(IsCleanText(got)) << got;
}

const char* const kHeader = "guidesim: 1\nduration: 2\n";

// ---- yaml-cpp 0.7 returns the same empty document forever at a stray ',' -------------------
// (LoadAll collected them until bad_alloc: 3.9 GB in 5.6 s for the two bytes ",a").

TEST(reader_robustness, StrayCommaAtDocumentLevelIsAnErrorNotAHang) {
  const std::string msg =
      "syntax error: unexpected ',' outside [ ] or { } (quote a value that starts with a comma)";
  ExpectOneError(",a", 1, 1, msg);
  ExpectOneError(",", 1, 1, msg);
  ExpectOneError("---\n,", 2, 1, msg);
  ExpectOneError("[a], ", 1, 4, msg);
  ExpectOneError("{a: 1},b", 1, 7, msg);
  ExpectOneError("- a\n,", 2, 1, msg);
  ExpectOneError("\"a\",", 1, 4, msg);
  ExpectOneError("|\n x\n,", 3, 1, msg);
  ExpectOneError(std::string(kHeader) + "...\n,\n", 4, 1, msg);
}

TEST(reader_robustness, StrayCommaInsideABlockMapGetsAHint) {
  ExpectOneError("a: ,b", 1, 4,
                 "syntax error: end of map not found (a ',' outside [ ] or { }: quote a value "
                 "that starts with a comma)");
  ExpectOneError(std::string(kHeader) + "name: ,b\n", 3, 7,
                 "syntax error: end of map not found (a ',' outside [ ] or { }: quote a value "
                 "that starts with a comma)");
}

TEST(reader_robustness, FlowAndIndicatorJunkFinishes) {
  // None of these may hang: each gives one syntax error.
  for (const char* text : {"- ,", "]", "}", "a: 1\n]", ": ,", "[,,,", "{,,", "? ,", "&a ,",
                           "!t ,", "*", "- - ,", "[a]: ,", "a: [1, 2]],", "a: {b: c}}, d"}) {
    SCOPED_TRACE(text);
    const LoadResult r = Load(text);
    EXPECT_FALSE(r.model.has_value());
    ASSERT_GE(r.diagnostics.Total(), 1);
    EXPECT_GE(r.diagnostics.Items()[0].loc.line, 1);
    EXPECT_NE(r.diagnostics.Items()[0].message.find("error"), std::string::npos)
        << r.diagnostics.Format();
  }
}

TEST(reader_robustness, SeveralDocumentsAreStillCounted) {
  ExpectOneError(std::string(kHeader) + "---\na: 1\n---\nb: 2\n", 4, 1,
                 "the scene file must hold one YAML document (found 3, separated by ---)");
}

// ---- aliases: cycles and bombs ------------------------------------------------------------

TEST(reader_robustness, AliasInsideItsOwnAnchorIsAnError) {
  // Used to overflow the stack in the unterminated-quote scan.
  ExpectOneError(std::string(kHeader) + "gravity: &g [0, *g, 0]\n", 3, 17,
                 "alias *g is inside the node its anchor names: a node cannot contain itself");
  ExpectOneError(std::string(kHeader) + "camera: &c\n  position: [0, 1, 2]\n  look_at: *c\n", 5,
                 12, "alias *c is inside the node its anchor names: a node cannot contain itself");
  ExpectOneError(std::string(kHeader) + "render: &r {overlay: [paths, {x: *r}]}\n", 3, 34,
                 "alias *r is inside the node its anchor names: a node cannot contain itself");
}

TEST(reader_robustness, AliasesThatDoNotNestLoad) {
  const LoadResult r = Load(std::string(kHeader) +
                            "materials:\n  red: &red {color: [1, 0, 0], specular: 0.5}\n"
                            "bodies:\n"
                            "  - {name: a, shape: &s {sphere: {radius: 1}}, material: *red}\n"
                            "  - {name: b, shape: *s, position: &p [3, 0, 0], material: *red}\n"
                            "  - {name: c, shape: *s, position: [6, 0, 0]}\n"
                            "camera: {position: [0, 0, 10], look_at: *p}\n");
  ASSERT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  EXPECT_EQ(r.model->bodies.size(), 3u);
  EXPECT_EQ(r.model->bodies[1].shape.radius, 1.0);
  EXPECT_DOUBLE_EQ(r.model->camera.look_at.x(), 3.0);
}

TEST(reader_robustness, AliasBombIsRefusedAtTheAliasThatCrossesTheLimit) {
  // Ten levels of ten aliases: 10^10 nodes when expanded, a few hundred bytes of text.
  std::string text = std::string(kHeader) + "l0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    text += "l" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(i - 1);
    text += "]\n";
  }
  // Lines 4 to 7 add 123450 nodes; each alias of line 8 adds 111111: its 8th crosses 1000000.
  ExpectOneError(text, 8, 45,
                 "aliases expand to more than 1000000 nodes (the limit); is this an alias bomb?");
}

TEST(reader_robustness, ManyAliasesOfABigNodeAreBounded) {
  // A body with 2000 path keys, named 1000 times: 2 million path points for the reader.
  std::string text = std::string(kHeader) + "keys: &k [";
  for (int i = 0; i < 2000; ++i) text += (i ? ", [" : "[") + std::to_string(i) + ", 0, 0]";
  text += "]\nbodies:\n";
  for (int i = 0; i < 1000; ++i) text += "  - {name: b" + std::to_string(i) + ", keys: *k}\n";
  const LoadResult r = Load(text);
  EXPECT_FALSE(r.model.has_value());
  ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "aliases expand to more than 1000000 nodes (the limit); is this an alias bomb?");
  // 8001 nodes per alias: the 125th alias is the first past the limit.
  EXPECT_EQ(r.diagnostics.Items()[0].loc.line, 4 + 125);
}

// ---- nesting ------------------------------------------------------------------------------

TEST(reader_robustness, DeepFlowNestingIsRefusedWithTheLimit) {
  // yaml-cpp only said "bad file", after scanning the whole run of brackets.
  ExpectOneError(std::string(kHeader) + "name: " + std::string(200000, '['), 3, 7 + 64,
                 "lists and maps are nested deeper than 64 levels (the limit)");
  ExpectOneError(std::string(kHeader) + "name: " + std::string(65, '{'), 3, 7 + 64,
                 "lists and maps are nested deeper than 64 levels (the limit)");
  // Brackets inside quotes and comments do not count: this text reaches the reader.
  ExpectOneError(std::string(kHeader) + "fps: \"" + std::string(100, '[') + "\"  # " +
                     std::string(100, '{') + "\n",
                 3, 6, "fps must be a number (got \"" + std::string(37, '[') + "...\")");
}

TEST(reader_robustness, DeepBlockNestingIsRefusedWithTheLimit) {
  std::string text = kHeader;
  text += "name:\n";
  for (int i = 1; i <= 100; ++i) text += std::string(static_cast<size_t>(i), ' ') + "-\n";
  // The root map is level 1, `name`'s list level 2: the 64th `-` opens level 65.
  ExpectOneError(text, 3 + 64, 65,
                 "lists and maps are nested deeper than 64 levels (the limit)");
  // 63 levels below the root are fine for the parser (the reader then says what is wrong).
  std::string fine = std::string(kHeader) + "name: " + std::string(63, '[') + std::string(63, ']');
  const LoadResult r = Load(fine);
  ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message, "name must be a name (got a list)");
}

// ---- what yaml-cpp holds in memory ---------------------------------------------------------

TEST(reader_robustness, NodeCountIsLimited) {
  // yaml-cpp spends ~500 bytes per node: 9 MB of "1, " took 1.4 GB. Checked with a small limit.
  scene_internal::ParseLimits limits;
  limits.max_nodes = 1000;
  std::string text = "a: [";
  for (int i = 0; i < 2000; ++i) text += "1, ";
  text += "]\n";
  const scene_internal::ParsedText p = scene_internal::ParseYaml(text, "scene.yaml", limits);
  ASSERT_TRUE(p.error.has_value());
  EXPECT_EQ(p.error->message, "the scene has more than 1000 values (the limit)");
  // Nodes 1 to 3 are the map, `a` and the list: node 1001 is item 998, at column 5 + 3 * 997.
  EXPECT_EQ(p.error->loc.line, 1);
  EXPECT_EQ(p.error->loc.col, 5 + 3 * 997);
  EXPECT_FALSE(scene_internal::ParseYaml(text, "scene.yaml").error.has_value());
}

TEST(reader_robustness, LookaheadIsLimited) {
  // An item of a flow list inside a flow list is scanned whole before the parser produces
  // any of it: 3 MB took 21 s and 276 MB. Checked with a small limit.
  scene_internal::ParseLimits limits;
  limits.max_lookahead_bytes = 64 * 1024;
  std::string text = std::string(kHeader) + "name: [[";
  for (int i = 0; i < 50000; ++i) text += "1, ";
  text += "]]\n";
  const scene_internal::ParsedText p = scene_internal::ParseYaml(text, "scene.yaml", limits);
  ASSERT_TRUE(p.error.has_value());
  EXPECT_EQ(p.error->message,
            "syntax error: more than 65536 bytes of text after this point before the next value: "
            "one value, or one item of a flow list [ ], is larger than 65536 bytes (the limit); "
            "write long lists in block style, one '- ' per line");
  EXPECT_EQ(p.error->loc.line, 3);
  EXPECT_EQ(p.error->loc.col, 7);
  EXPECT_FALSE(scene_internal::ParseYaml(text, "scene.yaml").error.has_value());
}

TEST(reader_robustness, BracketsThatTheTextScanMissesAreStillBounded) {
  // The quote makes the text scan skip the brackets, but to yaml-cpp they continue the plain
  // scalar `x '` and open 3 million lists: the lookahead limit stops it at 1 MiB.
  ExpectOneError(std::string(kHeader) + "name: x\n  '" + std::string(3000000, '['), 3, 1,
                 "syntax error: more than 1 MiB of text after this point before the next value: "
                 "one value, or one item of a flow list [ ], is larger than 1 MiB (the limit); "
                 "write long lists in block style, one '- ' per line");
}

// ---- one mistake, one error ---------------------------------------------------------------
// A misspelt key made the following keys read the next entries' values: MapView erased the
// unknown entries from a vector, and the moves assigned YAML::Nodes, which rebinds the
// document's nodes.

TEST(reader_robustness, MisspeltMaterialKeyGivesOneError) {
  ExpectOneError(std::string(kHeader) +
                     "materials:\n  red: {specularr: 0.3, shininess: 32, color: [1, 0, 0]}\n",
                 4, 9, "material 'red': unknown key 'specularr' (did you mean 'specular'?)");
  ExpectOneError(std::string(kHeader) +
                     "materials:\n  red:\n    specularr: 0.3\n    shininess: 32\n"
                     "    color: [1, 0, 0]\n    checker: {color: [0, 0, 0], size: 0.5}\n",
                 5, 5, "material 'red': unknown key 'specularr' (did you mean 'specular'?)");
}

TEST(reader_robustness, MisspeltCameraKeyGivesOneError) {
  ExpectOneError(std::string(kHeader) +
                     "camera: {position: [0, 0, 5], look_att: [0, 1, 0], fov: 40, up: [0, 1, 0]}\n",
                 3, 31, "unknown key 'camera.look_att' (did you mean 'look_at'?)");
}

TEST(reader_robustness, MisspeltLightKeyGivesOneError) {
  ExpectOneError(std::string(kHeader) +
                     "lights:\n  - {type: point, positon: [0, 1, 0], intensity: 2, "
                     "color: [1, 1, 1]}\n",
                 4, 19, "lights[0]: unknown key 'positon' (did you mean 'position'?)");
}

TEST(reader_robustness, MisspeltBodyKeyGivesOneError) {
  ExpectOneError(std::string(kHeader) +
                     "bodies:\n  - {name: a, shape: {sphere: {radius: 1}}, masss: 2, "
                     "position: [0, 1, 0], friction: 0.5, restitution: 0.5}\n",
                 4, 45, "body 'a': unknown key 'masss' (did you mean 'mass'?)");
  ExpectOneError(std::string(kHeader) +
                     "bodies:\n  - name: a\n    shapee: {sphere: {radius: 1}}\n"
                     "    shape: {sphere: {radius: 1}}\n    mass: 2\n    friction: 0.5\n",
                 5, 5, "body 'a': unknown key 'shapee' (did you mean 'shape'?)");
}

TEST(reader_robustness, TwoMisspeltKeysGiveTwoErrors) {
  const LoadResult r = Load(std::string(kHeader) +
                            "lights:\n  - {type: point, positon: [0, 1, 0], intensty: 2, "
                            "color: [1, 1, 1], shadows: false}\n");
  ASSERT_EQ(r.diagnostics.Total(), 3) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "lights[0]: unknown key 'positon' (did you mean 'position'?)");
  EXPECT_EQ(r.diagnostics.Items()[1].message,
            "lights[0]: unknown key 'intensty' (did you mean 'intensity'?)");
  // The one real second mistake: shadows on a point light.
  EXPECT_EQ(r.diagnostics.Items()[2].message,
            "lights[0]: key 'shadows' is not used by point lights");
}

// ---- near-linear reading ------------------------------------------------------------------

TEST(reader_robustness, ManyMaterialsWithADuplicateAtTheEnd) {
  // The duplicate-key search was a linear scan per key (quadratic in the keys).
  std::string text = std::string(kHeader) + "materials:\n";
  const int n = 20000;
  for (int i = 0; i < n; ++i) text += "  m" + std::to_string(i) + ": {specular: 0.5}\n";
  text += "  m7: {specular: 0.25}\n";
  ExpectOneError(text, 4 + n, 3, "duplicate key 'materials.m7' (first at line 11)");
}

TEST(reader_robustness, LongUnknownNameAmongManyBodies) {
  // Edit distances against every body with no length cut-off took a minute.
  std::string text = std::string(kHeader) + "bodies:\n";
  for (int i = 0; i < 2000; ++i) {
    text += "  - {name: b" + std::to_string(i) + ", shape: {sphere: {radius: 1}}, position: [" +
            std::to_string(3 * i) + ", 0, 0]}\n";
  }
  const std::string long_name(200000, 'x');
  // The message is cut at 2048 bytes (kMaxMessageBytes).
  const std::string start = "camera.follow names an unknown body '";
  ExpectOneError(text + "camera: {position: [0, 0, 10], follow: " + long_name + "}\n", 2004, 40,
                 start + std::string(2048 - 3 - start.size(), 'x') + "...");
  // A near miss still gets its hint.
  ExpectOneError(text + "camera: {position: [0, 0, 10], follow: b1998x}\n", 2004, 40,
                 "camera.follow names an unknown body 'b1998x' (did you mean 'b1998'?)");
}

TEST(reader_robustness, SuggestionsStopAtTheirBudget) {
  // 20000 unknown joint bodies among 20000 bodies were 8e8 edit distances (over a minute):
  // the reader's hints have a work budget, after which errors come without a hint.
  std::vector<std::string> names;
  for (int i = 0; i < 1000; ++i) names.push_back("body_" + std::to_string(100000 + i));
  const std::string source;
  scene_internal::Reader r("scene.yaml", source);
  EXPECT_EQ(r.Suggest("body_100500x", names), "body_100500");
  int hints = 0;
  for (int i = 0; i < 3000; ++i) {
    hints += !r.Suggest("body_10050" + std::to_string(i % 10) + "x", names).empty();
  }
  // Each call compares 1000 * (5 * 11 + 1) characters: the budget lasts for ~890 calls.
  EXPECT_GT(hints, 800);
  EXPECT_LT(hints, 1000);
  EXPECT_EQ(r.Suggest("body_100500x", names), "");
  // The free function has no budget.
  EXPECT_EQ(scene_internal::Suggest("body_100500x", names), "body_100500");
}

TEST(reader_robustness, BoundedEditDistanceAgreesWithTheFullOne) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> len(0, 9), letter(0, 2);
  for (int t = 0; t < 5000; ++t) {
    std::string a, b;
    for (int i = len(rng); i > 0; --i) a += static_cast<char>('a' + letter(rng));
    for (int i = len(rng); i > 0; --i) b += static_cast<char>('a' + letter(rng));
    const int full = EditDistance(a, b);
    for (int limit = 0; limit <= 3; ++limit) {
      ASSERT_EQ(EditDistanceAtMost(a, b, limit), std::min(full, limit + 1))
          << a << " / " << b << " limit " << limit;
    }
  }
}

// ---- what the scene file is -----------------------------------------------------------------

class reader_files : public test::TempDirTest {
 protected:
  static void ExpectFileError(const std::string& path, const std::string& message) {
    const LoadResult r = LoadScene(path);
    EXPECT_FALSE(r.model.has_value());
    ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
    EXPECT_EQ(r.diagnostics.Format(), path + ": error: " + message + "\n");
  }
};

TEST_F(reader_files, DirectoryIsNotAFile) {
  ExpectFileError(dir_.string(), "cannot read the scene file: it is a directory");
}

TEST_F(reader_files, FifoIsRefusedWithoutBlocking) {
  const fs::path fifo = dir_ / "scene.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectFileError(fifo.string(), "cannot read the scene file: it is not a regular file but a FIFO");
}

TEST_F(reader_files, DeviceIsRefusedWithoutReading) {
  ExpectFileError("/dev/zero",
                  "cannot read the scene file: it is not a regular file but a character device");
}

TEST_F(reader_files, MissingFile) {
  ExpectFileError((dir_ / "nope.yaml").string(), "cannot read the scene file: no such file");
  ExpectFileError((dir_ / "nope" / "x.yaml").string(), "cannot read the scene file: no such file");
}

TEST_F(reader_files, FileOverTheSizeLimit) {
  const fs::path big = dir_ / "big.yaml";
  std::ofstream(big) << "guidesim: 1\n";
  fs::resize_file(big, 64ull * 1024 * 1024 + 1);  // sparse: no disk space used
  ExpectFileError(big.string(),
                  "cannot read the scene file: it is 67108865 bytes, more than the limit of "
                  "67108864 bytes (64 MiB)");
}

TEST_F(reader_files, EmptyFileIsAnErrorAtLine1) {
  for (const char* content : {"", "\n\n", "# just a comment\n", "---\n", "~\n"}) {
    const fs::path path = dir_ / "empty.yaml";
    std::ofstream(path) << content;
    const LoadResult r = LoadScene(path.string());
    EXPECT_FALSE(r.model.has_value());
    EXPECT_EQ(r.diagnostics.Format(),
              path.string() + ":1:1: error: the scene file is empty (it needs at least "
                              "guidesim: 1 and duration)\n")
        << content;
  }
}

TEST(reader_robustness, TextOverTheSizeLimit) {
  const std::string text(64u * 1024 * 1024 + 1, ' ');
  const LoadResult r = Load(text);
  ASSERT_EQ(r.diagnostics.Total(), 1);
  EXPECT_EQ(r.diagnostics.Format(),
            "scene.yaml: error: the scene is larger than the limit of 64 MiB (67108864 bytes): "
            "it has 67108865 bytes\n");
}

// ---- messages that help -------------------------------------------------------------------

TEST(reader_robustness, UnquotedColourInFlowStyle) {
  ExpectOneError(std::string(kHeader) + "materials:\n  red: {color: #ff0000}\n", 4, 16,
                 "syntax error: unquoted colour #ff0000 inside [ ] or { }: an unquoted # starts a "
                 "comment, which hides the rest of the line; quote it: \"#ff0000\"");
  ExpectOneError(std::string(kHeader) + "render: {background: #abc, width: 64}\n", 3, 22,
                 "syntax error: unquoted colour #abc inside [ ] or { }: an unquoted # starts a "
                 "comment, which hides the rest of the line; quote it: \"#abc\"");
}

TEST(reader_robustness, TabInIndentation) {
  ExpectOneError(std::string(kHeader) + "bodies:\n  - name: a\n    shape:\n\tsphere: {radius: 1}\n",
                 6, 1,
                 "syntax error: end of map not found (a tab in the indentation: YAML indents with "
                 "spaces only)");
}

TEST(reader_robustness, NulByteIsNotText) {
  ExpectOneError(std::string(kHeader) + "name: a" + std::string(1, '\0') + "b\n", 3, 8,
                 "not a text file: it contains a NUL byte (a scene is UTF-8 text; control "
                 "characters other than tab and line breaks may appear only as escapes in double "
                 "quotes)");
}

TEST(reader_robustness, BinaryFileIsNotText) {
  const std::string png("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  ExpectOneError(png, 1, 1, "not a text file: it contains invalid UTF-8 (byte 0x89)", true);
  ExpectOneError(std::string("\xff\xfeg\0u\0", 6), 1, 1,
                 "not a text file this program reads: it is UTF-16; save it as UTF-8");
}

TEST(reader_robustness, InvalidUtf8AndControlCharactersAreRefusedAtTheirLine) {
  ExpectOneError(std::string(kHeader) + "# caf\xe9\nname: x\n", 3, 6,
                 "not a text file: it contains invalid UTF-8 (byte 0xe9)", true);
  ExpectOneError(std::string(kHeader) + "name: \xc3\xa9t\xc3\n", 3, 10,
                 "not a text file: it contains invalid UTF-8 (byte 0xc3)", true);
  ExpectOneError(std::string(kHeader) + "name: a\x1b[31mb\n", 3, 8,
                 "not a text file: it contains the control character 0x1b", true);
  // Valid UTF-8 is fine in comments and values (and echoed as it is).
  ExpectOneError(std::string(kHeader) + "# café\nfps: été\n", 4, 6,
                 "fps must be a number (got été)");
}

TEST(reader_robustness, EscapedControlCharactersInNamesAreRefusedAndEscaped) {
  ExpectOneError(std::string(kHeader) + "name: \"a\\x01b\"\n", 3, 7,
                 "name must be a name without control characters or invalid UTF-8 (got "
                 "\"a\\x01b\")");
  ExpectOneError(std::string(kHeader) + "materials:\n  \"r\\0d\": {specular: 0.5}\n", 4, 3,
                 "keys must be text without control characters or invalid UTF-8 (got "
                 "\"r\\x00d\")");
  ExpectOneError(std::string(kHeader) +
                     "bodies:\n  - {name: a, shape: {sphere: {radius: 1}}}\n"
                     "camera: {follow: \"\\e[31mred\"}\n",
                 5, 18,
                 "camera.follow must be a name without control characters or invalid UTF-8 (got "
                 "\"\\x1b[31mred\")");
}

TEST(reader_robustness, EchoedValuesAreEscapedAndCutAtACharacter) {
  // "(got X)" with a tab, a C1 control and a long run of 2-byte characters.
  ExpectOneError(std::string(kHeader) + "fps: \"a\\tb\\u009bc\"\n", 3, 6,
                 "fps must be a number (got \"a\\tb\\u009bc\")");
  std::string e;
  for (int i = 0; i < 30; ++i) e += "\xc3\xa9";
  const std::string got = e.substr(0, 36) + "...";  // 18 characters, not 18.5
  ExpectOneError(std::string(kHeader) + "fps: " + e + "\n", 3, 6,
                 "fps must be a number (got " + got + ")");
}

TEST(reader_robustness, UnderflowIsNotCalledNotFinite) {
  ExpectOneError(std::string(kHeader) + "gravity: [0, 1e-400, 0]\n", 3, 14,
                 "gravity[1] is too close to zero for a double (got 1e-400; the smallest is about "
                 "4.9e-324): write 0 if you mean zero");
  ExpectOneError(std::string(kHeader) + "fps: 1e-330\n", 3, 6,
                 "fps is too close to zero for a double (got 1e-330; the smallest is about "
                 "4.9e-324): write 0 if you mean zero");
  ExpectOneError(std::string(kHeader) + "fps: 0.0000e-999\n", 3, 6,
                 "fps must be > 0 (got 0.0000e-999)");
  ExpectOneError(std::string(kHeader) + "fps: 1e400\n", 3, 6,
                 "fps must be a finite number (got 1e400)");
  ExpectOneError(std::string(kHeader) + "fps: 0.001e312\n", 3, 6,
                 "fps must be a finite number (got 0.001e312)");
}

TEST(reader_robustness, PositionsAfterAByteOrderMark) {
  // yaml-cpp counts positions after the mark: the checks that look at the text must too.
  const std::string bom = "\xEF\xBB\xBF";
  ExpectOneError(bom + kHeader + "fps: \"x\n", 3, 6, "syntax error: unterminated quoted string");
  ExpectOneError(bom + kHeader + "gravity: &g [0, *g, 0]\n", 3, 17,
                 "alias *g is inside the node its anchor names: a node cannot contain itself");
  ExpectOneError(bom + "fps: 1\x01\n", 1, 7, "not a text file: it contains the control character "
                 "0x01", true);
  const LoadResult r = Load(bom + kHeader);
  EXPECT_TRUE(r.model.has_value()) << r.diagnostics.Format();
}

TEST(reader_robustness, EscapeText) {
  EXPECT_EQ(EscapeText("plain été"), "plain été");
  EXPECT_EQ(EscapeText(std::string("a\0b\n\x7f", 5)), "a\\x00b\\n\\x7f");
  EXPECT_EQ(EscapeText("\xff\xc3"), "\\xff\\xc3");
  EXPECT_EQ(EscapeText("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a UTF-16 surrogate
  EXPECT_EQ(EscapeText("\xc0\xaf"), "\\xc0\\xaf");          // overlong '/'
  EXPECT_EQ(EscapeText(EscapeText("\x01")), "\\x01");       // idempotent
  EXPECT_TRUE(IsCleanText("été"));
  EXPECT_FALSE(IsCleanText("a\tb"));
  EXPECT_FALSE(IsCleanText("\xc2\x9b"));
}

}  // namespace
}  // namespace guidesim
