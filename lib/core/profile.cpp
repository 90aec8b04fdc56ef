#include "core/profile.h"

#include <cstdio>

namespace guidesim {

std::string FormatProfile(const StepProfile& p) {
  std::string out;
  char line[160];
  const double total = static_cast<double>(p.Total());
  std::snprintf(line, sizeof line, "%-10s %14s %10s\n", "phase", "ms per unit", "share");
  out += line;
  for (int k = 0; k < kPhaseCount; ++k) {
    const bool per_frame = k >= static_cast<int>(Phase::kSnapshot);
    const std::int64_t units = per_frame ? p.frames : p.steps;
    if (p.ns[k] == 0) continue;  // a phase this command does not have
    const double ms = units > 0 ? 1e-6 * static_cast<double>(p.ns[k]) / static_cast<double>(units) : 0.0;
    std::snprintf(line, sizeof line, "%-10s %8.3f /%-5s %9.1f%%\n", kPhaseNames[k], ms,
                  per_frame ? "frame" : "step", total > 0 ? 100.0 * static_cast<double>(p.ns[k]) / total : 0.0);
    out += line;
  }
  std::snprintf(line, sizeof line, "%-10s %8.1f ms   %9.1f%%  (%lld steps, %lld frames)\n", "total",
                1e-6 * total, 100.0, static_cast<long long>(p.steps), static_cast<long long>(p.frames));
  out += line;
  return out;
}

}  // namespace guidesim
