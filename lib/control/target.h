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

// The classic keyframe drive the paper argues against (section 3: "Moving the target position
// at a constant speed would not be a good solution. Indeed, the actuated object can be slowed
// down by a collision, and it will not follow the predefined path with a sufficient precision
// if the target has run too far."; the guided target waits instead). For `render --compare
// timed`: the target is a function of the time alone, and never waits.
//
// Translation: the parameter of the point at arc length s(t) = L min(1, (t - t0) / T) from the
// first key along `path` (the same spline the guided target follows), L the path's length,
// t0 the body's spawn time, T the travel time to the last key: constant speed L / T, at the
// first key until t0, at the last key from t0 + T on. A loop has no end: s(t) = L (t - t0) / T
// goes on round (T is one lap) and the parameter grows past MaxParam() as the guided one does.
// T <= 0: at the last key from t0 on (a loop: stays at the first key). The arc length is
// integrated per segment (Gauss-Legendre, kArcPanels panels of 5 nodes) and inverted by
// bisection in the segment to 1e-13 in u.
double TimedTranslationParam(const CardinalSpline& path, double t, double t0, double T);
// The length of `path` from u = 0 to u (u clamped to [0, MaxParam()]; a loop: one lap is
// PathLength(path, MaxParam())), as TimedTranslationParam integrates it.
double PathLength(const CardinalSpline& path, double u);

// Rotation: uniform in the parameter (the keys evenly spaced in time, as a timeline of
// rotation keys is), u(t) = MaxParam() min(1, (t - t0) / T); a loop: MaxParam() (t - t0) / T,
// unbounded. Not uniform in angle: the keys of a shot are usually placed for the timing the
// designer wants, and the quaternion spline's own speed between them is what a keyframe
// player shows. T <= 0 as for translation.
double TimedRotationParam(const QuatSpline& path, double t, double t0, double T);
// The angle an orientation path turns through from u = 0 to u (u clamped to [0, MaxParam()];
// a loop: one lap at MaxParam()), the sum of the angles of kAngleChordsPerKey chords per key
// interval (unit: rad). With PathLength, what the cruise times of `check` and `report` use.
inline constexpr int kAngleChordsPerKey = 256;
double PathAngle(const QuatSpline& path, double u);

}  // namespace guidesim
