#pragma once
// Running the guidesim binary from a test, as a user would: exit status, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace guidesim::test {

namespace fs = std::filesystem;

inline const std::string kBinary = std::string(GUIDESIM_BINARY_DIR) + "/app/guidesim";

struct CmdResult {
  int status = -1;
  std::string out, err;
};

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh, empty folder for one test.
inline fs::path ScratchDir(const std::string& name) {
  // The process id keeps two suites run at once (two build folders) out of each other's way.
  fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs guidesim with `args` (already shell-quoted where needed), no standard input.
inline CmdResult Guidesim(const std::string& args) {
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path() / "guidesim_test_io";
  fs::create_directories(dir);
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const fs::path out = dir / ("out" + tag), err = dir / ("err" + tag);
  const std::string cmd = kBinary + " " + args + " >" + out.string() + " 2>" + err.string() +
                          " </dev/null";
  const int raw = std::system(cmd.c_str());
  CmdResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

}  // namespace guidesim::test
