#pragma once
// Per-phase timing of the shot (simulate --profile, render --profile): wall time spent in
// each phase of the paper's step and of the frame pipeline. Timing never changes results.
#include <array>
#include <chrono>
#include <cstdint>
#include <string>

namespace guidesim {

enum class Phase { kGuide, kDetect, kSolve, kIntegrate, kSnapshot, kRender, kEncode, kWrite };
inline constexpr int kPhaseCount = 8;
inline constexpr std::array<const char*, kPhaseCount> kPhaseNames = {
    "guide", "detect", "solve", "integrate", "snapshot", "render", "encode", "write"};

struct StepProfile {
  std::array<std::int64_t, kPhaseCount> ns{};  // nanoseconds per phase
  std::int64_t steps = 0;        // control timesteps timed
  std::int64_t frames = 0;       // frames timed

  void Add(Phase p, std::int64_t nanoseconds) { ns[static_cast<int>(p)] += nanoseconds; }
  std::int64_t Total() const {
    std::int64_t t = 0;
    for (const std::int64_t v : ns) t += v;
    return t;
  }
};

// Adds the time from construction to destruction to one phase (nothing when profile is null).
class PhaseTimer {
 public:
  PhaseTimer(StepProfile* profile, Phase phase) : profile_(profile), phase_(phase) {
    if (profile_) start_ = std::chrono::steady_clock::now();
  }
  ~PhaseTimer() {
    if (!profile_) return;
    profile_->Add(phase_, std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::steady_clock::now() - start_).count());
  }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  StepProfile* profile_;
  Phase phase_;
  std::chrono::steady_clock::time_point start_{};
};

// The table `--profile` prints: per phase, ms per step (simulation phases) or per frame
// (frame phases), and its share of the total.
std::string FormatProfile(const StepProfile& profile);

}  // namespace guidesim
