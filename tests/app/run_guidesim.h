#pragma once
// Running the guidesim binary from a test, as a user would: exit status, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "temp_dir.h"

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

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Where and how Guidesim runs it.
struct RunOptions {
  fs::path cwd;     // the working folder (empty: the test's own)
  std::string env;  // assignments put before the command, e.g. "PATH=/x/bin:$PATH"
};

// Runs guidesim with `args` (already shell-quoted where needed), no standard input, bounded
// so that a regression cannot take the machine: at most 60 s, and 4 GB of address space
// (not in a sanitizer build: AddressSanitizer reserves terabytes of it for its shadow memory).
inline CmdResult Guidesim(const std::string& args, const RunOptions& options = {}) {
#if defined(__SANITIZE_ADDRESS__)
  const std::string bound = "timeout 60 ";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  const std::string bound = "timeout 60 ";
#else
  const std::string bound = "timeout 60 prlimit --as=4000000000 ";
#endif
#else
  const std::string bound = "timeout 60 prlimit --as=4000000000 ";
#endif
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path() / "guidesim_test_io";
  fs::create_directories(dir);
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const fs::path out = dir / ("out" + tag), err = dir / ("err" + tag);
  std::string cmd;
  if (!options.cwd.empty()) cmd = "cd " + ShellQuote(options.cwd.string()) + " && ";
  if (!options.env.empty()) cmd += options.env + " ";
  cmd += bound + kBinary + " " + args + " >" + ShellQuote(out.string()) + " 2>" +
         ShellQuote(err.string()) + " </dev/null";
  const int raw = std::system(cmd.c_str());
  CmdResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// Runs guidesim in `cwd` (bounded as Guidesim), with `env` before the command.
inline CmdResult RunIn(const fs::path& cwd, const std::string& args, const std::string& env = "") {
  return Guidesim(args, RunOptions{cwd, env});
}

}  // namespace guidesim::test
