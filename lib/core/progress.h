#pragma once
// A progress bar on standard error for long runs: done out of total, rate and ETA, redrawn
// in place at most ten times a second. It draws only when enabled (stderr is a terminal and
// the user did not ask for quiet), so batch logs and pipes stay clean.
#include <chrono>
#include <string>

namespace guidesim {

class Progress {
 public:
  // `unit` names what is counted ("frames", "steps").
  Progress(long total, std::string unit, bool enabled);
  ~Progress();
  void Update(long done);
  // Erases the bar (the caller then prints its summary line).
  void Finish();

  // True when standard error is a terminal.
  static bool StderrIsTerminal();

 private:
  using Clock = std::chrono::steady_clock;
  long total_;
  std::string unit_;
  bool enabled_;
  bool drawn_ = false;
  Clock::time_point start_, last_;
};

}  // namespace guidesim
