#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/diagnostics.h"

#include <filesystem>
#include <fstream>

namespace guidesim {
namespace {

TEST(Diagnostics, FormatsFileLineColumn) {
  EXPECT_EQ(FormatDiagnostic({{"scene.yaml", 12, 5}, "bad"}), "scene.yaml:12:5: error: bad");
  EXPECT_EQ(FormatDiagnostic({{"scene.yaml", 0, 0}, "missing"}), "scene.yaml: error: missing");
}

TEST(Diagnostics, KeepsTwentyAndCountsTheRest) {
  Diagnostics d;
  EXPECT_FALSE(d.HasErrors());
  for (int i = 1; i <= 25; ++i) d.Error({"f", i, 1}, "e" + std::to_string(i));
  EXPECT_TRUE(d.HasErrors());
  EXPECT_EQ(d.Total(), 25);
  ASSERT_EQ(d.Items().size(), 20u);
  EXPECT_EQ(d.Items()[19].loc.line, 20);
  EXPECT_NE(d.Format().find("5 more error(s) not shown"), std::string::npos);
}

TEST(AtomicFile, UncommittedLeavesNoFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "guidesim_atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  {
    AtomicFile f(path);
    ASSERT_EQ(f.Open().message(), "");
    std::fputs("partial", f.file());
  }  // destroyed without Commit: as if interrupted
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir));
  ASSERT_EQ(WriteFileAtomically(path, "whole").message(), "");
  std::ifstream in(path);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "whole");
}

}  // namespace
}  // namespace guidesim
