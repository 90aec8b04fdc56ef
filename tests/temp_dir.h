#pragma once
// Temporary folders for tests: fresh and empty, named by the test that uses them and the
// process id (which keeps two suites run at once, from two build folders, apart).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace guidesim::test {

// A fresh, empty folder TMP/NAME_PID.
inline std::filesystem::path ScratchDir(const std::string& name) {
  std::filesystem::path d =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A fresh, empty folder for the test running: ScratchDir("guidesim_SUITE_TEST[_name]").
inline std::filesystem::path Scratch(const std::string& name = "") {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string stem = "guidesim";
  if (info) stem += std::string("_") + info->test_suite_name() + "_" + info->name();
  if (!name.empty()) stem += "_" + name;
  for (char& c : stem) {
    if (c == '/') c = '_';  // parameterized tests' names
  }
  return ScratchDir(stem);
}

// A fixture with a fresh folder dir_ for each test, removed after it.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = Scratch(); }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  // Writes `bytes` to dir_/name; its path.
  std::string Write(const std::string& name, const std::string& bytes) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  std::filesystem::path dir_;
};

}  // namespace guidesim::test
