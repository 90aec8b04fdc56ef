#pragma once
// Key-frame paths (paper section 3): Cardinal splines through translation keys and quaternion
// Catmull-Rom splines through rotation keys, both evaluated by a parameter u in key units:
// u = 0 at the first key, 1 at the second, ... A looping path wraps (u may grow past the key
// count and keeps going round).
#include <array>
#include <vector>

#include "math/types.h"

namespace guidesim {

// Cardinal spline: cubic Hermite segments, segment i spanning u in [i, i+1] from key i to key
// i+1, with tangents (in key units, dP/du) m_i = (1 - tension) (p_{i+1} - p_{i-1}) / 2.
// Open path: phantom end points p_{-1} = 2 p_0 - p_1 and p_K = 2 p_{K-1} - p_{K-2}, so the end
// tangents are m_0 = (1 - tension) (p_1 - p_0) and m_{K-1} = (1 - tension) (p_{K-1} - p_{K-2});
// u is clamped to [0, K - 1] (Derivative too: outside, it is the end tangent).
// Loop: indices wrap modulo K (K segments, the last from key K-1 back to key 0); any u is
// valid and taken modulo K (u = K is key 0 again); MaxParam() returns K, the period.
class CardinalSpline {
 public:
  // keys: >= 2 points. tension in [0, 1): 0 is Catmull-Rom. loop: closed path.
  CardinalSpline(std::vector<Vec3> keys, double tension, bool loop);

  Vec3 Eval(double u) const;
  Vec3 Derivative(double u) const;  // dP/du
  Vec3 SecondDerivative(double u) const;  // d2P/du2
  // Largest parameter: keys - 1 for an open path; a loop has none (returns keys, the period).
  double MaxParam() const;
  bool loop() const { return loop_; }
  const std::vector<Vec3>& keys() const { return keys_; }
  // Parameter of the point of the whole path nearest to p, and its distance (distance may be
  // null). The parameter is in [0, K-1] (open) or [0, K) (loop). Deterministic: segments whose
  // Bezier bounding sphere cannot beat the best distance so far are skipped; the others are
  // sampled (kSamples per segment, precomputed) and the best sample is refined by safeguarded
  // Newton on (P(u) - p) . P'(u) = 0.
  double Nearest(const Vec3& p, double* distance) const;

  static constexpr int kSamples = 64;  // samples per segment for Nearest

 private:
  int Segments() const { return static_cast<int>(coef_.size()); }
  // Segment index and local parameter s in [0, 1] of u (clamped or wrapped).
  int Locate(double u, double* s) const;
  // Nearest point of segment seg to p, given its best sample index j: local s and squared
  // distance.
  double RefineSegment(int seg, int j, const Vec3& p, double* dist2) const;

  std::vector<Vec3> keys_;
  double tension_;
  bool loop_;
  // Per segment, P(s) = c0 + c1 s + c2 s^2 + c3 s^3.
  std::vector<std::array<Vec3, 4>> coef_;
  // Per segment, kSamples + 1 points at s = j / kSamples (both ends included).
  std::vector<Vec3> samples_;
  // Per segment, a sphere holding its 4 Bezier control points, hence the whole segment.
  std::vector<Vec3> sphere_centre_;
  std::vector<double> sphere_radius_;
};

// Quaternion Catmull-Rom spline (paper section 3.2), segment i spanning u in [i, i+1] from key
// q01 = q_i to q02 = q_{i+1}, neighbours q00 = q_{i-1} and q03 = q_{i+2}, local s in [0, 1]:
//   q10 = slerp(q00, q01; s+1), q11 = slerp(q01, q02; s), q12 = slerp(q02, q03; s-1),
//   q20 = slerp(q10, q11; (s+1)/2), q21 = slerp(q11, q12; s/2), q30 = slerp(q20, q21; s),
// with slerp the great-circle formula of the paper (extrapolating outside [0, 1]). The result is
// normalised. Open path: phantom neighbours by reflection, q_{-1} = slerp(q_1, q_0; 2) and
// q_K = slerp(q_{K-2}, q_{K-1}; 2); u clamped to [0, K-1]. Loop: indices wrap modulo K, u is
// taken modulo K, MaxParam() returns K. Each segment's neighbours are flipped to the hemisphere
// of the key next to them (this covers the loop's wrap), so the rotation is continuous but the
// quaternion's sign may jump at the wrap of a loop: compare rotations, not coefficients.
class QuatSpline {
 public:
  // keys: >= 2 unit quaternions; each is flipped to the hemisphere of the previous one so the
  // path takes the short way. `turns` (empty, or one per interval: key i to key i + 1) are
  // rotation vectors (axis x angle, unit: rad) to turn as written instead, for keys about one
  // axis (docs/scene-format.md, "Rotation keys"): keys[i + 1] = exp(turns[i]) keys[i] up to
  // sign; a zero vector takes the short way. An interval turning |turns[i]| >= pi is split
  // into PiecesFor(|turns[i]|) equal pieces about that axis, each at most 120 degrees (under
  // 180 with room to spare, so no piece is near the half turn where the short way is
  // ambiguous), as keys of the spline between keys i and i + 1; the parameter keeps the file's key units
  // (key i at u = i), spread evenly over the pieces. Without such a turn the spline is the
  // plain one, bit for bit.
  QuatSpline(std::vector<Quat> keys, bool loop, const std::vector<Vec3>& turns = {});

  // The pieces interval i is split into (1: not split).
  int Pieces(int interval) const;
  // The pieces a turn of `angle` (unit: rad) is split into: 1 under pi, else
  // ceil(angle / (2 pi / 3)) (237 degrees: 2, 720: 6).
  static int PiecesFor(double angle);

  Quat Eval(double u) const;
  double MaxParam() const;
  bool loop() const { return loop_; }
  const std::vector<Quat>& keys() const { return coarse_; }

  // Great-circle slerp, q1 (q1^-1 q2)^t, valid (extrapolating) for any t; no hemisphere flip.
  static Quat Slerp(const Quat& q1, const Quat& q2, double t);

 private:
  std::vector<Quat> coarse_;      // the keys as given (normalized)
  std::vector<Quat> keys_;        // the spline's keys: coarse_ with the pieces' keys between
  bool loop_;
  // Per interval of coarse_: the index of its first key in keys_ and its pieces; empty when
  // nothing is split (keys_ == coarse_, u maps to itself).
  std::vector<int> first_, pieces_;
  // Per segment: q00, q01, q02, q03, in consistent hemispheres.
  std::vector<std::array<Quat, 4>> seg_;
};

}  // namespace guidesim
