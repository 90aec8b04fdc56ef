#pragma once
// A test probe into PairPatch's quadrature (lib/deform/contact.cpp): while a recorder is set on
// the calling thread, every quadrature point PairPatch uses is appended to it. Tests check the
// contact surface with it (equal pressures on S); nothing else should use it.
#include <vector>

#include "math/types.h"

namespace guidesim::deform {

struct PatchSample {
  Vec3 point{0, 0, 0};           // on S, world (m)
  double pressure = 0;           // p (Pa)
  double depth_a = 0;            // delta_a (m)
  double depth_b = 0;            // delta_b (m); 0 for a rigid partner
};

// Starts (out != nullptr) or stops (nullptr) recording on this thread. Not owned.
void RecordPatchSamples(std::vector<PatchSample>* out);

}  // namespace guidesim::deform
