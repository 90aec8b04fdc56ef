#pragma once
// An orientation derived from a translation path (scene key `face_path`, docs/guidance.md,
// "Synchronisation"): not in the paper, whose targets are key-framed orientations; it lets a
// body head along its path with no rotation keys at all.
#include "math/spline.h"
#include "math/types.h"

namespace guidesim {

// g for banking where the scene has no gravity (unit: m/s^2).
inline constexpr double kStandardGravity = 9.81;

// The world orientation that turns the body's `forward` onto the unit tangent f = P'(u)/|P'(u)|
// of `path` at u, and its `up` onto the world's up made perpendicular to f, rolled about f
// towards the inside of the turn by
//     phi = bank atan(v^2 kappa_l / g),
// the bank angle of a coordinated turn at speed v, scaled by `bank` in [0, 1]: kappa_l is the
// path's curvature towards the body's left, k . l with k = (P'' - (P'' . f) f) / |P'|^2 the
// curvature vector and l = up x f; g > 0. `forward` and `up` are unit and not parallel (up's
// part along forward is ignored). Where the path stops (P' = 0) or heads straight up or down
// (the world's up along f), `previous` lends its own heading or up; `previous` is returned
// when neither helps.
Quat PathFrameOrientation(const CardinalSpline& path, double u, const Vec3& forward, const Vec3& up,
                          const Vec3& world_up, double bank, double speed, double g,
                          const Quat& previous);

}  // namespace guidesim
