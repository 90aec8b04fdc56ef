// `guidesim report` end to end on shipped scenes: exit status, the files, the summary line,
// the red flags (too_weak.yaml saturates and never arrives; hover.yaml raises none), the same
// bytes from a simulation cache, scene errors, the default folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/run_guidesim.h"
#include "temp_dir.h"

namespace guidesim::test {
namespace {

const std::string kSource = GUIDESIM_SOURCE_DIR;

std::string Scene(const std::string& rel) { return ShellQuote(kSource + "/" + rel); }

class ReportCliTest : public TempDirTest {};

TEST_F(ReportCliTest, TooWeakRaisesTheSaturationAndArrivalFlags) {
  const fs::path out = dir_ / "too_weak";
  const CmdResult r = Guidesim("report " + Scene("scenes/examples/too_weak.yaml") + " -o " +
                               ShellQuote(out.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = (out / "report.html").string(), md = (out / "report.md").string();
  EXPECT_EQ(r.out.rfind("report: " + html + ", " + md + " (1 guided body, 2 red flags, ", 0), 0u)
      << r.out;
  ASSERT_TRUE(fs::is_regular_file(html));
  ASSERT_TRUE(fs::is_regular_file(md));
  const std::string h = Slurp(html), m = Slurp(md);
  EXPECT_NE(h.find("<section class=\"flags\" id=\"red-flags\"><h2>Red flags: 2</h2>"),
            std::string::npos);
  EXPECT_NE(h.find("ball: the translation actuator was saturated 100.0% of the shot (201 of 201 "
                   "timesteps), more than 50%"),
            std::string::npos);
  EXPECT_NE(m.find("1. **RED FLAG (saturated)**: ball: the translation actuator was saturated "
                   "100.0%"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("2. **RED FLAG (never arrived)**: ball never reached its last key"),
            std::string::npos)
      << m;
  EXPECT_EQ(m.find("RED FLAG (off the path)"), std::string::npos);
  // No temporary file left next to them; the folder's lock file (as in a render's folder).
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(out)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{".guidesim.lock", "report.html", "report.md"}));
}

TEST_F(ReportCliTest, HoverRaisesNoFlag) {
  const fs::path out = dir_ / "hover";
  const CmdResult r = Guidesim("report " + Scene("scenes/examples/hover.yaml") + " -o " +
                               ShellQuote(out.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(1 guided body, 0 red flags, "), std::string::npos) << r.out;
  const std::string h = Slurp(out / "report.html"), m = Slurp(out / "report.md");
  EXPECT_NE(h.find("No red flags"), std::string::npos);
  EXPECT_EQ(h.find("class=\"flags\""), std::string::npos);
  EXPECT_EQ(m.find("RED FLAG"), std::string::npos);
  EXPECT_NE(m.find("| ball | translation |"), std::string::npos) << m;
}

TEST_F(ReportCliTest, FromACacheTheSameBytes) {
  const std::string cache = (dir_ / "hover.gsc").string();
  const CmdResult s = Guidesim("simulate " + Scene("scenes/examples/hover.yaml") + " -q --cache " +
                               ShellQuote(cache));
  ASSERT_EQ(s.status, 0) << s.err;
  const CmdResult a = Guidesim("report " + Scene("scenes/examples/hover.yaml") + " -o " +
                               ShellQuote((dir_ / "a").string()));
  const CmdResult b = Guidesim("report " + Scene("scenes/examples/hover.yaml") + " -o " +
                               ShellQuote((dir_ / "b").string()) + " --cache " + ShellQuote(cache));
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(Slurp(dir_ / "a" / "report.html"), Slurp(dir_ / "b" / "report.html"));
  EXPECT_EQ(Slurp(dir_ / "a" / "report.md"), Slurp(dir_ / "b" / "report.md"));
  // Another scene's cache is refused (exit 1), nothing written: not even the folder it made.
  const CmdResult c = Guidesim("report " + Scene("scenes/examples/too_weak.yaml") + " -o " +
                               ShellQuote((dir_ / "c").string()) + " --cache " + ShellQuote(cache));
  EXPECT_EQ(c.status, 1) << c.err;
  EXPECT_NE(c.err.find("guidesim report: error: "), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(dir_ / "c"));
}

TEST_F(ReportCliTest, SceneErrorsExit2AndWriteNothing) {
  const fs::path out = dir_ / "bad";
  const CmdResult r = Guidesim("report " + Scene("tests/report/data/bad.yaml") + " -o " +
                               ShellQuote(out.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("tests/report/data/bad.yaml:7:30: error: body 'ball': "
                       "shape.sphere.radius must be > 0 (got -1)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(ReportCliTest, WithoutGuidedBodiesAReportThatSaysSo) {
  const fs::path out = dir_ / "unguided";
  const CmdResult r = Guidesim("report " + Scene("tests/report/data/unguided.yaml") + " -o " +
                               ShellQuote(out.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(0 guided bodies, 0 red flags, "), std::string::npos) << r.out;
  EXPECT_NE(Slurp(out / "report.html").find("no guided body: no body of the scene has an actuator"),
            std::string::npos);
  EXPECT_NE(Slurp(out / "report.md").find("no guided body"), std::string::npos);
}

TEST_F(ReportCliTest, DefaultFolderIsOutNameReport) {
  fs::copy_file(kSource + "/tests/report/data/unguided.yaml", dir_ / "unguided.yaml");
  const CmdResult r = RunIn(dir_, "report unguided.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("report: out/unguided/report/report.html, out/unguided/report/report.md "
                        "(0 guided bodies, 0 red flags, ", 0),
            0u)
      << r.out;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "unguided" / "report" / "report.html"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "unguided" / "report" / "report.md"));
}

TEST_F(ReportCliTest, AnUnwritableFolderIsARuntimeError) {
  fs::create_directories(dir_ / "ro");
  std::ofstream(dir_ / "ro" / "file") << "x";
  // A folder under a regular file cannot be made.
  const CmdResult r = Guidesim("report " + Scene("tests/report/data/unguided.yaml") + " -o " +
                               ShellQuote((dir_ / "ro" / "file" / "sub").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("guidesim report: error: cannot create output folder '"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace guidesim::test
