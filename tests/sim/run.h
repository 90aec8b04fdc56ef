#pragma once
// Running a world in tests: `seconds` of timesteps, with a callback after each.
#include <cmath>
#include <functional>

#include "sim/world.h"

namespace guidesim::test {

inline void Advance(World& w, double seconds,
                    const std::function<void(const World&)>& each = nullptr) {
  const int steps = static_cast<int>(std::lround(seconds / w.model().timestep));
  for (int s = 0; s < steps; ++s) {
    w.Step();
    if (each) each(w);
  }
}

}  // namespace guidesim::test
