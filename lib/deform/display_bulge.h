#pragma once
// Helpers of the deformed display surface (deform/display.h) that callers and tests may use:
// the bulge actually drawn for given options, and the display mesh's resolution limits.
#include "deform/display.h"

namespace guidesim::deform {

// MakeDisplayMesh's `detail` is clamped into [kMinDisplayDetail, kMaxDisplayDetail]. A
// ball's mesh has 2 x detail segments around a great circle (detail 64: 128 segments, 6146
// vertices, edges of about 10 mm on a 0.2 m ball); the rounded edges of boxes, capsules and
// cylinders have detail / 2 segments per quarter turn whatever their radius, and their flat
// parts edges of about 2 pi max(rounding, largest core half-size) / (2 detail).
inline constexpr int kMinDisplayDetail = 8;
inline constexpr int kMaxDisplayDetail = 256;

// The bulge drawn around one partner's patch: Bulge(r, width, amplitude, 1) (deform/field.h).
struct BulgeShape {
  double width = 0;              // w (unit: m)
  double amplitude = 0;          // M (unit: m)
  bool clamped = false;          // the options' M broke a condition and was moved into range
};

// The bulge for a body indented by `indentation` (its largest compression on S, m) whose rest
// surface has smallest radius `radius` (m; see RestRadius):
//   w = options.width, else 2 x indentation;
//   M = options.ratio x indentation, else the volume-preserving amplitude
//       M = 2 [d^2 (3R - d) / (6R) - w^2 / 48] / w   (= (5/12 - d/(6R)) d when w = 2d);
//   then M is clamped into [w/6, w/3): one hump (h <= M with h'(0) = 1) and no fold
//   (min h' = -3M/w > -1); the upper end is w/3 x (1 - kBulgeFoldMargin).
//   ratio == 0 exactly is the off switch: no bulge (amplitude and width 0).
//   No indentation (<= 0): no bulge.
inline constexpr double kBulgeFoldMargin = 1e-6;
BulgeShape ResolveBulge(const BulgeOptions& options, double indentation, double radius);

// The rest surface's smallest radius R used by the volume-preserving amplitude (a ball's
// equivalent): ball and capsule R = core radius + T; box T + the core's smallest half size;
// cylinder T + min(core radius, core half height).
double RestRadius(const Flesh& flesh);

}  // namespace guidesim::deform
