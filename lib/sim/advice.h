#pragma once
// What `guidesim check` warns of (issue 12, point 5): parameters of a valid scene that predict
// trouble, each with its reason and its numbers, at the value's line. Estimates from the
// closed forms, not a simulation: a warning is advice (exit 0), never an error.
#include <vector>

#include "core/diagnostics.h"
#include "scene/model.h"

namespace guidesim {

// The warnings of `model`, in body order:
// - a translation actuator that cannot hold its body against gravity (max_force < m |g|);
// - a path its cruise speed alpha D / dt cannot cover before the shot ends;
// - a timestep longer than the sensor's time constant, so that a collision would be learned
//   as a lasting action and compensated (World::kSensorTime);
// - a deformable body whose flesh, in the impact its fall to y = 0 would give, needs more
//   substeps than the step allows (FleshContacts::kMaxSubsteps), so it would be softened.
std::vector<Diagnostic> Advise(const Model& model);

// What `guidesim check` notes, at the value's line: facts of a valid scene worth knowing, that
// are not trouble. A rotation key that turns more than 180 degrees from the key before it
// (keys about one axis turn as written, docs/scene-format.md "Rotation keys"): it is said
// where, how far, about which axis, and the short way it does not take.
std::vector<Diagnostic> Notes(const Model& model);

}  // namespace guidesim
