#pragma once
// A guidesim process run in the background by a CLI test (to signal it, or to race it), and
// the polling helpers such tests use.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "run_guidesim.h"

namespace guidesim::test {

// A guidesim process in the background (stdout and stderr into files of its folder); killed
// and reaped when it goes out of scope.
struct Child {
  pid_t pid = -1;
  std::filesystem::path out, err;
  // Waits for it; its exit status, or -1.
  int Wait() {
    int raw = 0;
    if (pid <= 0 || ::waitpid(pid, &raw, 0) != pid) return -1;
    pid = -1;
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      Wait();
    }
  }
};

// Starts `guidesim ARGS...` with stdin from /dev/null, stdout and stderr into dir/child.out
// and dir/child.err.
inline void Spawn(Child* c, const std::filesystem::path& dir, const std::vector<std::string>& args) {
  c->out = dir / "child.out";
  c->err = dir / "child.err";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(c->out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(c->err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::dup2(in, 0);
    std::vector<std::string> all = {kBinary};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(kBinary.c_str(), argv.data());
    ::_exit(127);
  }
  c->pid = pid;
}

// Polls `ready` every 10 ms for up to 30 s.
inline bool WaitFor(const std::function<bool()>& ready) {
  for (int i = 0; i < 3000; ++i) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Whether a file or folder of `dir` has `part` in its name.
inline bool HasEntryContaining(const std::filesystem::path& dir, const std::string& part) {
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().find(part) != std::string::npos) return true;
  }
  return false;
}

}  // namespace guidesim::test
