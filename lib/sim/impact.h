#pragma once
// The substep guard's model of one impact (FleshContacts::ChooseSubsteps): how deep a pair's
// flesh will be pressed and how stiff it is there, from its elastic force along the normal
// sampled at a few compressions. Between two samples the force is taken as the power law
// through both, F = F_j ((x - o) / (x_j - o))^m_j, o the largest compression sampled with no
// force (0 for a pair already pressed): exact for a ball (m = 2), a flat face (m = 1) and any
// single power law, and it follows a law that stiffens as it goes (a box's corner into a
// cylinder's rim, m from 1 to 12), which the quadrature's own dF/dd at one compression did not:
// where a feature's edge bounds the surface, the surface's growth is missing from that
// derivative (a corner pressed 0.6-6.9 mm reported K d / F = 0.93 while its force grew as
// d^2.5, so the guard chose 46 substeps where 125 were needed, and the pair left with 3.5%
// more energy than it came in with).
#include <vector>

namespace guidesim {

struct ForceSample {
  double x = 0;      // compression along the normal, from the touch (m)
  double force = 0;  // the elastic force there (N), >= 0
};

struct ImpactPrediction {
  double depth = 0;      // the deepest compression (m): where the work done reaches the energy
  double stiffness = 0;  // dF/dx there (N/m)
  double exponent = 1;   // the power law's m there
  bool reached = false;  // false: the samples end before the energy is spent (depth: the last)
};

// `samples`: increasing x, samples[0] the motion's start (the state's compression and force,
// or x = 0 and no force for a pair still apart). The energy (J) is the kinetic energy the pair
// brings beyond samples[0]; `push` (N) a constant force pressing it on (gravity's, an
// actuator's; negative pulls it apart). The deepest compression is the first x where
// int_{x_0}^{x} F - push x = energy.
ImpactPrediction PredictImpact(const std::vector<ForceSample>& samples, double energy, double push);

}  // namespace guidesim
