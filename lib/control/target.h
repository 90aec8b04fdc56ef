#pragma once
// Targets on the key-frame paths (paper section 3). The target starts at parameter 0. Each
// timestep: if the body is farther than the basic distance from the target, the target waits;
// otherwise it moves forward to the point at exactly the basic distance from the body (march,
// then bisect), never backward, stopping at the end of an open path or wrapping on a loop.
#include "math/spline.h"
#include "math/types.h"

namespace guidesim {

struct TargetUpdate {
  double u = 0;          // the new parameter (never less than before)
  bool waited = false;   // the body was too far: the target did not move
  bool at_end = false;   // an open path's end was reached
};

// Translation target (section 3.1): distance |p(u) - x|.
TargetUpdate AdvanceTranslationTarget(const CardinalSpline& path, double u, const Vec3& body,
                                      double basic_distance);

// Rotation target (section 3.2): distance d(qa, qb) = angle(qa qb^-1). `frame` composes the
// keys (relative_to: the reference body's orientation; identity otherwise): the target
// orientation is frame * path(u).
TargetUpdate AdvanceRotationTarget(const QuatSpline& path, double u, const Quat& frame,
                                   const Quat& body, double basic_angle);

}  // namespace guidesim
