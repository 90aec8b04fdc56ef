// The deformable contact quadrature (issue 11; shared/research/implicit-model.md, sections 1
// and 3): PairPatch integrates the pressure over the exact contact surface S.
//
// Rigid partner, planar pieces (planes, convex polygons, a cylinder's caps as disks): S lies in
// the piece's plane, and is the piece's part inside the flesh whatever the core does with that
// plane (at an edge or a corner the core may reach past a face's plane while outside its
// polygon: the face still counts; where the plane passes through the core, delta = T). The
// flesh's region there, K = {delta_a > 0}, is convex (the distance to a convex core is a convex
// function). The piece is first cut along the core's kink planes (body x_i = +-c, where the
// core's nearest feature changes: a box's face, edge and corner regions, a capsule's side and
// ends) into convex cells; in each cell K's rim is smooth and the depth has one closed form.
// Each cell's part of K is integrated in polar coordinates about c, the cell's point nearest
// the foot (the foot of the cell's core feature): along each ray the region is [0, rho_end),
// rho_end the nearer of the exact exit from the cell and the exit from K (closed form on each
// piece of the ray; Newton where the form is general). Angles: 16 equal ones when nothing cuts
// K (spectral for a smooth periodic integrand); otherwise Gauss sectors between K's corners
// (cell corners inside K, edge/rim crossings), each swept along its chord (the gnomonic
// substitution: exact area for a straight edge) or by angle (exact for an arc about c),
// whichever the sector's middle ray says it is. Radially, the squared distance to the core's
// skeleton is Q = A (rho - rho*)^2 + m and delta = T + r - sqrt(Q), integrated by Gauss in
//   u = sqrt(Q), u = u0 + (u1 - u0) s^2 from the foot, when rho* = 0 (the static pressure is a
//       polynomial: the ball on a plane is exact, so are a lying capsule's and a box's cells),
//   rho = rho* + sqrt(m/A) sinh(t) otherwise (the sqrt's branch points removed: an entire
//       integrand), or plain rho where delta is constant or not of that form (cylinder rims).
//
// A rigid cylinder's side (its caps are planar, since no one direction sees both at a rim):
// integrated in its own coordinates, (phi, y), line by line along its generators (SidePatch).
//
// Deformable partner, and curved rigid pieces (spheres, capsules): S is the graph
// of h = 0 over the plane perpendicular to the normal hint e, h = k_a delta_a - k_b delta_b
// (pair) or the piece's signed distance (rigid). A polar grid of 32 rays about a centre line
// inside S (the deepest of a few candidate lines: the supports' and, for a rigid piece, its
// point deepest in the flesh); on each line parallel to e, S's point by Newton on h (monotone
// along e between the cores' support planes; warm-started from the neighbouring ray,
// bracketed search as the fallback); each ray's rim (delta_a = delta_b = 0) by a 2-D Newton
// from the previous ray's; Gauss along the ray (the substitution above for rounded cores).
// The vector area element is grad h / (grad h . e) dA_plane.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "deform/contact.h"
#include "deform/quadrature_probe.h"

namespace guidesim::deform {
namespace {

constexpr int kUniformAngles = 32;     // rays of the graph method (pairs, curved pieces)
// Planar cells that nothing cuts: K is then a disc about the foot (a ball, an upright capsule or
// cylinder), the static integrand is the same on every ray and the damping adds first
// harmonics: 16 equal angles are exact for both.
constexpr int kDiscAngles = 16;
constexpr int kSectorAngles = 24;     // Gauss angles per turn in sectors (at least 4 a sector)
constexpr int kRadialPoints = 4;
constexpr int kFootRadialPoints = 6;   // Gauss points per radial piece from a feature's foot (planar)
constexpr int kPairRadialPoints = 4;   // Gauss points per ray (graph method, rounded cores)
constexpr int kPairRadialPointsFlat = 6;  // (graph method, box and cylinder cores)
constexpr int kRootIterations = 60;    // safeguarded Newton / bisection cap
constexpr double kInf = std::numeric_limits<double>::infinity();

thread_local std::vector<PatchSample>* g_recorder = nullptr;

// ---------------------------------------------------------------------------------------------
// Gauss-Legendre rules on [0, 1], computed once (Newton on P_n; deterministic).
struct GaussRule {
  int n = 0;
  std::array<double, 16> x{}, w{};
};

GaussRule MakeGauss(int n) {
  GaussRule g;
  g.n = n;
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    // P_n(z) by the three-term recurrence, and P_n'(z).
    auto legendre = [n](double x, double* dp) {
      double p0 = 1, p1 = x;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      *dp = n * (x * p1 - p0) / (x * x - 1);
      return p1;
    };
    double dp = 1;
    for (int it = 0; it < 100; ++it) {
      const double dz = legendre(z, &dp) / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    legendre(z, &dp);  // the derivative at the converged node, for the weight
    const double wz = 2 / ((1 - z * z) * dp * dp);
    // Nodes in increasing order on [0, 1].
    g.x[n - 1 - i] = 0.5 * (1 + z);
    g.w[n - 1 - i] = 0.5 * wz;
  }
  return g;
}

const GaussRule& Gauss(int n) {
  static const GaussRule g3 = MakeGauss(3), g4 = MakeGauss(4), g6 = MakeGauss(6), g8 = MakeGauss(8),
                         g12 = MakeGauss(12), g16 = MakeGauss(16);
  if (n <= 3) return g3;
  if (n <= 4) return g4;
  if (n <= 6) return g6;
  if (n <= 8) return g8;
  if (n <= 12) return g12;
  return g16;
}

// ---------------------------------------------------------------------------------------------
// Core geometry (body frame).

double CoreBound(const Core& c) {
  switch (c.kind) {
    case Core::Kind::kBall: return c.radius;
    case Core::Kind::kCapsule: return c.half_length + c.radius;
    case Core::Kind::kBox: return c.half_size.norm();
    case Core::Kind::kCylinder: return std::hypot(c.radius, c.half_length);
  }
  return 0;
}

// The core point minimising d . x; ties resolved to the centre of the tied set.
Vec3 CoreSupportMin(const Core& c, const Vec3& d) {
  const double dn = d.norm();
  if (!(dn > 0)) return Vec3::Zero();
  const Vec3 u = d / dn;
  constexpr double kTie = 1e-12;
  auto side = [&](double x) { return std::abs(x) <= kTie ? 0.0 : (x > 0 ? -1.0 : 1.0); };
  switch (c.kind) {
    case Core::Kind::kBall: return -c.radius * u;
    case Core::Kind::kCapsule: return Vec3(0, side(u.y()) * c.half_length, 0) - c.radius * u;
    case Core::Kind::kBox:
      return Vec3(side(u.x()) * c.half_size.x(), side(u.y()) * c.half_size.y(),
                  side(u.z()) * c.half_size.z());
    case Core::Kind::kCylinder: {
      const double r = std::hypot(u.x(), u.z());
      Vec3 out(0, side(u.y()) * c.half_length, 0);
      if (r > kTie) out += Vec3(-u.x() / r, 0, -u.z() / r) * c.radius;
      return out;
    }
  }
  return Vec3::Zero();
}

// A deformable body's field in the world.
struct Body {
  const Flesh* f;
  const Motion* m;
  // delta at world P; *grad (world) = grad delta, zero inside the core. One square root per
  // call (this is the quadrature's inner loop).
  // `extend`: inside the core too, delta = T + the depth inside the core (a crushed flesh's
  // pressure goes on rising at the same rate until the cores touch), so that the pair's
  // equal-pressure surface exists while one flesh is fully compressed and the other is not.
  double Depth(const Vec3& P, Vec3* grad = nullptr, bool extend = false) const {
    const Vec3 pb = m->ToBody(P);
    const Core& c = f->core;
    if (extend) {
      double inside = 0;  // the distance to the core's surface from inside it (> 0), else 0
      Vec3 out_dir = Vec3::Zero();  // body frame: the core's outward normal there
      switch (c.kind) {
        case Core::Kind::kBall:
        case Core::Kind::kCapsule:
          break;  // len - round below is already signed
        case Core::Kind::kBox: {
          const Vec3 gap = c.half_size - pb.cwiseAbs();
          if (gap.minCoeff() > 0) {
            int k = 0;
            inside = gap.minCoeff(&k);
            out_dir[k] = pb[k] >= 0 ? 1 : -1;
          }
          break;
        }
        case Core::Kind::kCylinder: {
          const double rad = std::hypot(pb.x(), pb.z());
          const double gr = c.radius - rad, gy = c.half_length - std::abs(pb.y());
          if (gr > 0 && gy > 0) {
            if (gr < gy) {
              inside = gr;
              out_dir = rad > 0 ? Vec3(pb.x() / rad, 0, pb.z() / rad) : Vec3::UnitX();
            } else {
              inside = gy;
              out_dir = Vec3(0, pb.y() >= 0 ? 1 : -1, 0);
            }
          }
          break;
        }
      }
      if (inside > 0) {
        if (grad) *grad = -(m->rotation * out_dir);
        return f->thickness + inside;
      }
      if (c.kind == Core::Kind::kBall || c.kind == Core::Kind::kCapsule) {
        const Vec3 d = c.kind == Core::Kind::kBall
                           ? pb
                           : Vec3(pb.x(), pb.y() - std::clamp(pb.y(), -c.half_length, c.half_length),
                                  pb.z());
        const double len = d.norm();
        if (len < c.radius) {
          if (grad) *grad = len > 0 ? Vec3(-(m->rotation * d) / len) : Vec3::Zero();
          return f->thickness + c.radius - len;
        }
      }
    }
    Vec3 d;  // from the nearest core point (or the skeleton, for the rounded cores) to pb
    double round = 0;
    switch (c.kind) {
      case Core::Kind::kBall:
        d = pb;
        round = c.radius;
        break;
      case Core::Kind::kCapsule:
        d = Vec3(pb.x(), pb.y() - std::clamp(pb.y(), -c.half_length, c.half_length), pb.z());
        round = c.radius;
        break;
      case Core::Kind::kBox:
        d = pb - pb.cwiseMax(-c.half_size).cwiseMin(c.half_size);
        break;
      default: {
        const double rad = std::hypot(pb.x(), pb.z());
        const double s = rad <= c.radius ? 0.0 : 1 - c.radius / rad;
        d = Vec3(pb.x() * s, pb.y() - std::clamp(pb.y(), -c.half_length, c.half_length),
                 pb.z() * s);
        break;
      }
    }
    const double len = d.norm();
    const double dist = std::max(0.0, len - round);
    if (grad) *grad = (dist > 0) ? Vec3(-(m->rotation * d) / len) : Vec3::Zero();
    return f->thickness - dist;
  }
  // The world core point minimising dir . x.
  Vec3 SupportMin(const Vec3& dir) const {
    return m->ToWorld(CoreSupportMin(f->core, m->rotation.transpose() * dir));
  }
  double Bound() const { return CoreBound(f->core) + f->thickness; }
};

// ---------------------------------------------------------------------------------------------
// Root finding: f(x, &df) on [lo, hi] with f(lo) <= 0 <= f(hi) (or the reverse), Newton
// safeguarded by bisection.
template <class F>
double SafeRoot(F&& f, double lo, double hi, double x, double tol) {
  double flo_sign;
  {
    double d;
    flo_sign = f(lo, &d) < 0 ? -1 : 1;
  }
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int it = 0; it < kRootIterations; ++it) {
    double df = 0;
    const double fx = f(x, &df);
    if (fx == 0) return x;
    if ((fx < 0) == (flo_sign < 0)) lo = x; else hi = x;
    double nx = (df != 0 && std::isfinite(df)) ? x - fx / df : 0.5 * (lo + hi);
    if (!(nx > lo && nx < hi)) nx = 0.5 * (lo + hi);
    if (std::abs(nx - x) <= tol || hi - lo <= tol) return nx;
    x = nx;
  }
  return x;
}

// ---------------------------------------------------------------------------------------------
// The accumulated integrals of one pair.
struct Acc {
  Vec3 force{0, 0, 0}, torque_a{0, 0, 0}, torque_b{0, 0, 0}, cop_sum{0, 0, 0};
  Vec3 elastic{0, 0, 0}, elastic_torque_a{0, 0, 0}, elastic_torque_b{0, 0, 0};
  double p_sum = 0, area = 0, stiffness = 0, depth_a = 0, depth_b = 0;
  double deepest = -kInf;
  Vec3 deepest_point{0, 0, 0};
  Vec3 com_a{0, 0, 0}, com_b{0, 0, 0};

  // A sample of S at P: pressure p (p_el = k delta of it without its damping), vector area
  // element dA (into a), scalar area.
  void Add(const Vec3& P, double p, double p_el, const Vec3& vector_area, double area_element) {
    const Vec3 f = p * vector_area;
    force += f;
    torque_a += (P - com_a).cross(f);
    torque_b -= (P - com_b).cross(f);
    const Vec3 fe = p_el * vector_area;
    elastic += fe;
    elastic_torque_a += (P - com_a).cross(fe);
    elastic_torque_b -= (P - com_b).cross(fe);
    const double pw = p * area_element;
    p_sum += pw;
    cop_sum += pw * P;
    area += area_element;
  }
  void Record(const Vec3& P, double p, double da, double db) const {
    if (g_recorder) g_recorder->push_back(PatchSample{P, p, da, db});
  }
  void Depth(const Vec3& P, double da, double db = 0) {
    if (da > deepest) {
      deepest = da;
      deepest_point = P;
    }
    depth_a = std::max(depth_a, da);
    depth_b = std::max(depth_b, db);
  }
};

// Hunt-Crossley factor at P for the normal n into a.
double Damping(const Motion& ma, const Motion& mb, double beta, const Vec3& P, const Vec3& n) {
  if (beta == 0) return 1;
  const double vn = (mb.VelocityAt(P) - ma.VelocityAt(P)).dot(n);
  return std::max(0.0, 1 + beta * vn);
}

void Tangents(const Vec3& n, Vec3* t1, Vec3* t2) {
  const Vec3 other = std::abs(n.x()) < 0.57735 ? Vec3::UnitX() : Vec3::UnitY();
  *t1 = n.cross(other).normalized();
  *t2 = n.cross(*t1);
}

// ---------------------------------------------------------------------------------------------
// Planar pieces.

// Scratch space reused across calls (no allocation per call once warm).
struct Scratch {
  std::vector<Vec3> base, cell_a, cell_b, cell;  // the piece's polygon, its cells
  std::vector<Vec3> edge_out;    // in-plane outward edge normals (not unit)
  std::vector<double> corner_g;  // core distance at each corner
  std::vector<Vec3> breaks;      // K's corners
  std::vector<double> angles, radii;
};
Scratch& GetScratch() {
  thread_local Scratch s;
  return s;
}

// The squared distance to the core's nearest feature along a body-frame ray P0 + rho U, on the
// piece of the ray around rho_mid: Q = A rho^2 + 2 B rho + C, delta = T + r - sqrt(Q).
enum class RadialForm { kQuadratic, kGeneral };
RadialForm QuadraticOf(const Core& c, const Vec3& P0, const Vec3& U, double rho_mid, double* A,
                       double* B, double* C, double* r) {
  const Vec3 mid = P0 + rho_mid * U;
  Vec3 D = Vec3::Zero(), V = Vec3::Zero();
  *r = 0;
  switch (c.kind) {
    case Core::Kind::kBall:
      D = P0;
      V = U;
      *r = c.radius;
      break;
    case Core::Kind::kCapsule:
      *r = c.radius;
      if (std::abs(mid.y()) <= c.half_length) {
        D = Vec3(P0.x(), 0, P0.z());
        V = Vec3(U.x(), 0, U.z());
      } else {
        D = P0 - Vec3(0, mid.y() > 0 ? c.half_length : -c.half_length, 0);
        V = U;
      }
      break;
    case Core::Kind::kBox:
      for (int i = 0; i < 3; ++i) {
        if (mid[i] > c.half_size[i]) {
          D[i] = P0[i] - c.half_size[i];
          V[i] = U[i];
        } else if (mid[i] < -c.half_size[i]) {
          D[i] = P0[i] + c.half_size[i];
          V[i] = U[i];
        }
      }
      break;
    case Core::Kind::kCylinder: {
      const bool axial = std::abs(mid.y()) > c.half_length;
      const bool radial = std::hypot(mid.x(), mid.z()) > c.radius;
      if (axial && radial) return RadialForm::kGeneral;
      if (axial) {
        D = Vec3(0, P0.y() - (mid.y() > 0 ? c.half_length : -c.half_length), 0);
        V = Vec3(0, U.y(), 0);
      } else if (radial) {
        D = Vec3(P0.x(), 0, P0.z());
        V = Vec3(U.x(), 0, U.z());
        *r = c.radius;
      }
      break;
    }
  }
  *A = V.squaredNorm();
  *B = D.dot(V);
  *C = D.squaredNorm();
  return RadialForm::kQuadratic;
}

// Where the core's nearest feature changes along the body-frame ray P0 + rho U, rho in (0, end).
int RadialKinks(const Core& c, const Vec3& P0, const Vec3& U, double end, double* out) {
  int n = 0;
  auto add = [&](double rho) {
    if (rho > 1e-12 * end && rho < end * (1 - 1e-12) && std::isfinite(rho)) out[n++] = rho;
  };
  auto planes = [&](int axis, double half) {
    if (U[axis] != 0) {
      add((half - P0[axis]) / U[axis]);
      add((-half - P0[axis]) / U[axis]);
    }
  };
  switch (c.kind) {
    case Core::Kind::kBall: break;
    case Core::Kind::kCapsule: planes(1, c.half_length); break;
    case Core::Kind::kBox:
      for (int i = 0; i < 3; ++i) planes(i, c.half_size[i]);
      break;
    case Core::Kind::kCylinder: {
      planes(1, c.half_length);
      // |P0_xz + rho U_xz| = radius.
      const double a = U.x() * U.x() + U.z() * U.z();
      const double b = P0.x() * U.x() + P0.z() * U.z();
      const double cc = P0.x() * P0.x() + P0.z() * P0.z() - c.radius * c.radius;
      const double disc = b * b - a * cc;
      if (a > 0 && disc > 0) {
        const double s = std::sqrt(disc);
        add((-b - s) / a);
        add((-b + s) / a);
      }
      break;
    }
  }
  std::sort(out, out + n);
  return n;
}

// A ray may pass through a rounded core (ball, capsule) where the core reaches past the
// piece's plane: delta is T inside it and T + r - sqrt(Q) outside, so the core's surface
// sqrt(Q) = r is a kink of the radial integrand too. Splits the pieces cuts[0..nk+1] there
// (at most two roots a piece); returns the new count of inner cuts.
int CoreEntryKinks(const Core& c, const Vec3& P0, const Vec3& U, double* cuts, int nk) {
  if (c.kind != Core::Kind::kBall && c.kind != Core::Kind::kCapsule) return nk;
  std::array<double, 16> out;
  int n = 0;
  out[n++] = cuts[0];
  for (int piece = 0; piece <= nk; ++piece) {
    const double r0 = cuts[piece], r1 = cuts[piece + 1];
    if (r1 > r0) {
      double A, B, C, r;
      QuadraticOf(c, P0, U, 0.5 * (r0 + r1), &A, &B, &C, &r);
      const double disc = B * B - A * (C - r * r);
      if (A > 0 && disc > 0) {
        const double sq = std::sqrt(disc);
        for (const double root : {(-B - sq) / A, (-B + sq) / A}) {
          if (root > r0 + 1e-12 * r1 && root < r1 * (1 - 1e-12) && n < 14) out[n++] = root;
        }
      }
    }
    if (n < 15) out[n++] = r1;
  }
  for (int i = 0; i < n; ++i) cuts[i] = out[i];
  return n - 2;
}

struct PlanarJob {
  Body a;
  const Motion* mb;
  double beta;
  Vec3 n;          // the piece's outward normal: into a
  Acc* acc;
};

// One sample of S at P (world) with area dA.
void PlanarSample(const PlanarJob& job, const Vec3& P, double dA) {
  Vec3 grad;
  const double delta = job.a.Depth(P, &grad);
  if (!(delta > 0)) return;
  const double k = job.a.f->stiffness;
  const double p = k * delta * Damping(*job.a.m, *job.mb, job.beta, P, job.n);
  job.acc->Add(P, p, k * delta, dA * job.n, dA);
  job.acc->stiffness += k * job.n.dot(grad) * dA;
  job.acc->Depth(P, delta);
  job.acc->Record(P, p, delta, 0);
}

// One ray from c along u (world), over [0, end), angle weight wtheta.
void PlanarRay(const PlanarJob& job, const Vec3& c, const Vec3& u, double end, double wtheta) {
  if (!(end > 0)) return;
  const Flesh& f = *job.a.f;
  const Mat3 Rt = job.a.m->rotation.transpose();
  const Vec3 P0 = job.a.m->ToBody(c);
  const Vec3 U = Rt * u;
  std::array<double, 16> cuts;
  cuts[0] = 0;
  int nk = RadialKinks(f.core, P0, U, end, cuts.data() + 1);
  cuts[nk + 1] = end;
  nk = CoreEntryKinks(f.core, P0, U, cuts.data(), nk);
  const GaussRule& g = Gauss(kRadialPoints);
  const GaussRule& g3 = Gauss(3);
  const GaussRule& g_foot = Gauss(kFootRadialPoints);
  const GaussRule& g_general = Gauss(2 * kRadialPoints);
  for (int piece = 0; piece <= nk; ++piece) {
    const double r0 = cuts[piece], r1 = cuts[piece + 1];
    const double L = r1 - r0;
    if (!(L > 0)) continue;
    double A = 0, B = 0, C = 0, rr = 0;
    const RadialForm form = QuadraticOf(f.core, P0, U, 0.5 * (r0 + r1), &A, &B, &C, &rr);
    // 0: plain rho; 1: u = sqrt(Q) (rho* = 0); 2: sinh.
    int mode = 0;
    double rho_star = 0, m = 0, cs = 0, t0 = 0, t1 = 0, u0 = 0, u1 = 0;
    if (form == RadialForm::kQuadratic && A > 1e-24) {
      rho_star = -B / A;
      m = std::max(0.0, C - B * B / A);
      if (std::abs(rho_star) <= 1e-10 * r1) {
        mode = 1;
        u0 = std::sqrt(A * r0 * r0 + m);
        u1 = std::sqrt(A * r1 * r1 + m);
      } else if (m > 1e-16 * L * L * A) {
        mode = 2;
        cs = std::sqrt(m / A);
        t0 = std::asinh((r0 - rho_star) / cs);
        t1 = std::asinh((r1 - rho_star) / cs);
      }
    }
    // Points: 4 in u = sqrt(Q) (the static pressure is then a polynomial of degree 5 at most,
    // integrated exactly) or sinh (entire); constant depth, 3; the cylinder rim's general
    // form, 8.
    const bool constant = form == RadialForm::kQuadratic && !(A > 1e-24);
    const GaussRule& rule = form == RadialForm::kGeneral  ? g_general
                            : constant                     ? g3
                            : (mode == 1 && r0 == 0)       ? g_foot
                                                           : g;
    for (int i = 0; i < rule.n; ++i) {
      double rho, w;  // w: rho d rho
      if (mode == 1 && r0 == 0) {
        // From the feature's foot: u = u0 + (u1 - u0) s^2, which also removes rho(u)'s square
        // root at u0 (the moments' integrand), and keeps the static force a polynomial.
        const double sx = rule.x[i];
        const double uu = u0 + (u1 - u0) * sx * sx;
        rho = std::sqrt(std::max(0.0, (uu * uu - m) / A));
        w = rule.w[i] * 2 * (u1 - u0) * sx * uu / A;
      } else if (mode == 1) {
        const double uu = u0 + (u1 - u0) * rule.x[i];
        rho = std::sqrt(std::max(0.0, (uu * uu - m) / A));
        w = rule.w[i] * (u1 - u0) * uu / A;
      } else if (mode == 2) {
        const double t = t0 + (t1 - t0) * rule.x[i];
        rho = rho_star + cs * std::sinh(t);
        w = rule.w[i] * (t1 - t0) * rho * cs * std::cosh(t);
      } else {
        rho = r0 + L * rule.x[i];
        w = rule.w[i] * L * rho;
      }
      PlanarSample(job, c + rho * u, w * wtheta);
    }
  }
}

// The exit of the ray c + rho u from K = {dist < T}: c inside K, hi past the exit. Walks the
// ray's pieces (where the core's nearest feature changes) and solves the piece's quadratic
// Q(rho) = (T + r)^2 in closed form; Newton from the right on the convex distance (monotone
// convergence) where the distance is not of that form.
double ExitK(const Body& a, const Vec3& c, const Vec3& u, double hi) {
  const double T = a.f->thickness;
  const Core& core = a.f->core;
  const Vec3 P0 = a.m->ToBody(c);
  const Vec3 U = a.m->rotation.transpose() * u;
  std::array<double, 10> cuts;
  cuts[0] = 0;
  const int nk = RadialKinks(core, P0, U, hi, cuts.data() + 1);
  cuts[nk + 1] = hi;
  bool general = false;
  for (int piece = 0; piece <= nk && !general; ++piece) {
    const double r0 = cuts[piece], r1 = cuts[piece + 1];
    if (!(r1 > r0)) continue;
    double A, B, C, r;
    if (QuadraticOf(core, P0, U, 0.5 * (r0 + r1), &A, &B, &C, &r) == RadialForm::kGeneral) {
      general = true;
      break;
    }
    const double target = (T + r) * (T + r);
    const double q1 = (A * r1 + 2 * B) * r1 + C;
    if (q1 < target && piece < nk) continue;  // still inside K at the piece's end
    if (!(A > 0)) {
      if (piece < nk) continue;
      break;
    }
    const double disc = B * B - A * (C - target);
    if (!(disc >= 0)) continue;
    // The larger root, without cancellation.
    const double sq = std::sqrt(disc);
    const double root = B <= 0 ? (-B + sq) / A : (C - target) / (-B - sq);
    if (root >= r0 - 1e-12 * hi && root <= r1 + 1e-12 * hi) return std::clamp(root, 0.0, hi);
    general = true;  // round-off disagreement: fall back to Newton
  }
  double rho = hi;
  for (int it = 0; it < kRootIterations; ++it) {
    Vec3 grad;
    const double g = T - a.Depth(c + rho * u, &grad);  // distance
    const double dg = -grad.dot(u);
    if (!(dg > 0)) break;
    const double step = (g - T) / dg;
    rho -= step;
    if (!(rho > 0)) return 0;
    if (std::abs(step) <= 1e-14 * hi) break;
  }
  return std::max(0.0, rho);
}

// One convex cell of the piece (its corners projected on the plane, counter-clockwise about n):
// the region K = {dist < T} inside it, in polar coordinates about a centre c in it.
// A disk in a piece's plane (a rigid cylinder's cap): the region is also clipped to it.
struct Disk {
  Vec3 centre{0, 0, 0};
  double radius = 0;             // (unit: m)
};

// The minimum of g on [lo, hi] by golden section (a fixed count: deterministic); *g_min its
// value. Exact for a unimodal g, a local minimum otherwise.
template <class G>
double GoldenMin(G&& g, double lo, double hi, int iterations, double* g_min) {
  constexpr double kG = 0.6180339887498949;
  double x1 = hi - kG * (hi - lo), x2 = lo + kG * (hi - lo);
  double f1 = g(x1), f2 = g(x2);
  for (int it = 0; it < iterations; ++it) {
    if (f1 < f2) {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - kG * (hi - lo); f1 = g(x1);
    } else {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + kG * (hi - lo); f2 = g(x2);
    }
  }
  const double m = 0.5 * (lo + hi);
  *g_min = g(m);
  return m;
}

// The angle minimising g (a core's distance along a circle, periodic in 2 pi) from `start`:
// the least of kCircleAngles equal angles, then golden section between its neighbours.
template <class G>
double DeepestOnCircle(G&& g, double start) {
  constexpr int kCircleAngles = 32;
  constexpr double step = 2 * kPi / kCircleAngles;
  double best = start, g_best = g(start);
  for (int k = 1; k < kCircleAngles; ++k) {
    const double phi = start + k * step;
    const double gk = g(phi);
    if (gk < g_best) {
      g_best = gk;
      best = phi;
    }
  }
  double g_m;
  const double m = GoldenMin(g, best - step, best + step, 48, &g_m);
  return g_m <= g_best ? m : best;
}

void PlanarCell(const Body& a, const Motion& mb, double beta, const Vec3& n, double offset,
                const Vec3& foot, const std::vector<Vec3>& cell, const Disk* disk, Acc* acc) {
  const double T = a.f->thickness;
  auto project = [&](const Vec3& p) { return Vec3(p - (n.dot(p) - offset) * n); };
  auto dist = [&](const Vec3& p) { return T - a.Depth(p); };
  Scratch& sc = GetScratch();
  sc.breaks.clear();
  const int nv = static_cast<int>(cell.size());
  if (nv < 3) return;
  const std::vector<Vec3>& corners = cell;
  sc.edge_out.resize(nv);
  sc.corner_g.resize(nv);
  for (int i = 0; i < nv; ++i) {
    sc.edge_out[i] = (corners[(i + 1) % nv] - corners[i]).cross(n);
    sc.corner_g[i] = dist(corners[i]);
  }
  const double scale = a.Bound() + (a.m->origin - foot).norm();
  {
    // A cell wholly in the flesh at one depth (a box's face region; a convex depth equal at
    // the corners and at an inner point is constant): the pressure is affine there (the
    // damping), so fan triangles about the centroid with the edge-midpoint rule are exact.
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& v : corners) centroid += v;
    centroid /= nv;
    const double g0 = sc.corner_g[0];
    bool flat = !disk && g0 < T && std::abs(dist(centroid) - g0) <= 1e-12 * scale;
    for (int i = 1; i < nv && flat; ++i) flat = std::abs(sc.corner_g[i] - g0) <= 1e-12 * scale;
    if (flat) {
      const PlanarJob job{a, &mb, beta, n, acc};
      for (int i = 0; i < nv; ++i) {
        const Vec3& v0 = corners[i];
        const Vec3& v1 = corners[(i + 1) % nv];
        const double area = 0.5 * (v0 - centroid).cross(v1 - centroid).dot(n);
        if (!(area > 0)) continue;
        PlanarSample(job, 0.5 * (v0 + v1), area / 3);
        PlanarSample(job, 0.5 * (v0 + centroid), area / 3);
        PlanarSample(job, 0.5 * (v1 + centroid), area / 3);
      }
      return;
    }
  }
  auto in_disk = [&](const Vec3& p) {
    return !disk || (p - disk->centre).squaredNorm() <= disk->radius * disk->radius * (1 + 1e-12);
  };
  auto inside_polygon = [&](const Vec3& p) {
    if (!in_disk(p)) return false;
    for (int i = 0; i < nv; ++i)
      if (sc.edge_out[i].dot(p - corners[i]) > 1e-12 * scale * sc.edge_out[i].norm())
        return false;
    return true;
  };
  // The crossings of the segment v0 -> v1 (core distances g0, g1) with K's rim.
  const Vec3 oa = a.m->origin;
  const double reach = a.Bound();
  auto crossings = [&](const Vec3& v0, const Vec3& v1, double g0, double g1,
                       std::vector<Vec3>* out) {
    const Vec3 e = v1 - v0;
    auto fe = [&](double t, double* d) {
      Vec3 grad;
      const double g = T - a.Depth(v0 + t * e, &grad);
      *d = -grad.dot(e);
      return g - T;
    };
    const double tol = 1e-14;
    const double elen = e.norm();
    if (!(elen > 0)) return;
    const Vec3 eu = e / elen;
    auto exit_from = [&](const Vec3& q, const Vec3& dir) {
      return ExitK(a, q, dir, (q - oa).norm() + reach + T);
    };
    if ((g0 < T) != (g1 < T)) {
      // From the inside end (the exit along the segment is the crossing).
      if (g0 < T) {
        out->push_back(v0 + std::min(elen, exit_from(v0, eu)) * eu);
      } else {
        out->push_back(v1 - std::min(elen, exit_from(v1, -eu)) * eu);
      }
    } else if (g0 >= T && g1 >= T) {
      // Both outside: the segment may still cross K. Quick reject by the bounding sphere.
      const double ee = e.squaredNorm();
      const double tc = std::clamp((oa - v0).dot(e) / ee, 0.0, 1.0);
      if ((v0 + tc * e - oa).norm() >= reach) return;
      // The segment's point nearest the foot (K's deepest point): usually inside K, and then
      // the two crossings are K's exits from it.
      const double tf = std::clamp((foot - v0).dot(e) / ee, 0.0, 1.0);
      const Vec3 qf = v0 + tf * e;
      if (dist(qf) < T) {
        out->push_back(qf - std::min(tf * elen, exit_from(qf, -eu)) * eu);
        out->push_back(qf + std::min((1 - tf) * elen, exit_from(qf, eu)) * eu);
        return;
      }
      // Golden-section for the convex distance's minimum along the segment.
      constexpr double kG = 0.6180339887498949;
      double lo = 0, hi = 1;
      double x1 = hi - kG * (hi - lo), x2 = lo + kG * (hi - lo);
      double f1 = dist(v0 + x1 * e), f2 = dist(v0 + x2 * e);
      for (int it = 0; it < 80 && hi - lo > 1e-13; ++it) {
        if (f1 < f2) {
          hi = x2; x2 = x1; f2 = f1; x1 = hi - kG * (hi - lo); f1 = dist(v0 + x1 * e);
        } else {
          lo = x1; x1 = x2; f1 = f2; x2 = lo + kG * (hi - lo); f2 = dist(v0 + x2 * e);
        }
      }
      const double tm = 0.5 * (lo + hi);
      if (dist(v0 + tm * e) < T) {
        out->push_back(v0 + SafeRoot(fe, 0, tm, 0.5 * tm, tol) * e);
        out->push_back(v0 + SafeRoot(fe, tm, 1, 0.5 * (1 + tm), tol) * e);
      }
    }
  };
  // K's corners: the cell's corners inside K, and the crossings of its edges with K's rim.
  for (int i = 0; i < nv; ++i) {
    const int j = (i + 1) % nv;
    if (sc.corner_g[i] < T && in_disk(corners[i])) sc.breaks.push_back(corners[i]);
    const size_t first = sc.breaks.size();
    crossings(corners[i], corners[j], sc.corner_g[i], sc.corner_g[j], &sc.breaks);
    if (disk) {
      // Only the rim crossings inside the disk, and the edge's crossings with the disk's
      // circle inside K.
      size_t kept = first;
      for (size_t q = first; q < sc.breaks.size(); ++q)
        if (in_disk(sc.breaks[q])) sc.breaks[kept++] = sc.breaks[q];
      sc.breaks.resize(kept);
      const Vec3 e = corners[j] - corners[i];
      const Vec3 w = corners[i] - disk->centre;
      const double qa = e.squaredNorm(), qb = w.dot(e), qc = w.squaredNorm() - disk->radius * disk->radius;
      const double disc = qb * qb - qa * qc;
      if (qa > 0 && disc > 0) {
        const double sq = std::sqrt(disc);
        for (const double t : {(-qb - sq) / qa, (-qb + sq) / qa}) {
          if (t > 0 && t < 1 && dist(corners[i] + t * e) < T) sc.breaks.push_back(corners[i] + t * e);
        }
      }
    }
  }
  if (a.f->core.kind == Core::Kind::kCylinder) {
    // A cylinder core's rim of K changes form where it meets the core's side extended (rad = r,
    // at |y| = h + T: from the cap's flat offset to the rim's torus), a kink of the angular
    // integrand that is no cell corner (the cells are cut by the cap planes alone): on the
    // line {|y| = h + T} of the piece's plane, rad = r is a quadratic.
    const Core& core = a.f->core;
    const Vec3 axis = a.m->rotation.col(1);
    const Vec3 d = n.cross(axis);
    const double dd = d.squaredNorm();
    if (dd > 1e-18) {
      for (const double side : {1.0, -1.0}) {
        // The line's point nearest a's origin: n . p = offset, axis . (p - o) = side (h + T).
        const double c1 = offset, c2 = side * (core.half_length + T) + axis.dot(a.m->origin);
        const double na = n.dot(axis);
        const double det = 1 - na * na;
        const Vec3 p0 = ((c1 - c2 * na) * n + (c2 - c1 * na) * axis) / det;
        const Vec3 du = d / std::sqrt(dd);
        // rad^2 = |w - (w . axis) axis|^2, w = p0 + t du - o; du is perpendicular to axis.
        Vec3 w0 = p0 - a.m->origin;
        w0 -= axis.dot(w0) * axis;
        const double qb = w0.dot(du), qc = w0.squaredNorm() - core.radius * core.radius;
        const double disc = qb * qb - qc;
        if (!(disc > 0)) continue;
        for (const double t : {-qb - std::sqrt(disc), -qb + std::sqrt(disc)}) {
          const Vec3 x = p0 + t * du;
          bool in_cell = in_disk(x);
          for (int i = 0; i < nv && in_cell; ++i)
            in_cell = sc.edge_out[i].dot(x - corners[i]) <= 1e-12 * scale * sc.edge_out[i].norm();
          if (in_cell) sc.breaks.push_back(x);
        }
      }
    }
  }
  bool circle_cut = false;  // the disk's circle crosses K's rim
  Vec3 circle_deepest = Vec3::Constant(kInf);  // the circle's deepest point (cores but a ball)
  if (disk) {
    // The circle's crossings with K's rim inside the cell: from the circle's point nearest the
    // foot (its deepest, for a ball core; the core distance grows from it both ways round),
    // bisection each way for the exit from K (a fixed count).
    Vec3 d1, d2;
    Tangents(n, &d1, &d2);
    auto on_circle = [&](double phi) {
      return Vec3(disk->centre + disk->radius * (std::cos(phi) * d1 + std::sin(phi) * d2));
    };
    const Vec3 to = foot - disk->centre;
    double phi0 = std::atan2(to.dot(d2), to.dot(d1));
    if (a.f->core.kind != Core::Kind::kBall) {
      // Another core's deepest point on the circle need not be the one nearest the foot (a
      // tilted cylinder's rim over a cap's edge: K, long and thin, crosses the circle away
      // from it, and the cap got no pressure): the deepest of kCircleAngles equal angles,
      // refined by golden section between its neighbours.
      phi0 = DeepestOnCircle([&](double phi) { return dist(on_circle(phi)); }, phi0);
      circle_deepest = on_circle(phi0);
      if (dist(circle_deepest) < T) acc->Depth(circle_deepest, a.Depth(circle_deepest));
    }
    if (dist(on_circle(phi0)) < T && !(dist(on_circle(phi0 + kPi)) < T)) {
      for (const double way : {1.0, -1.0}) {
        double in = 0, out = kPi;
        for (int it = 0; it < 60; ++it) {
          const double m = 0.5 * (in + out);
          if (dist(on_circle(phi0 + way * m)) < T) in = m; else out = m;
        }
        const Vec3 x = on_circle(phi0 + way * 0.5 * (in + out));
        bool in_cell = true;
        for (int i = 0; i < nv && in_cell; ++i)
          in_cell = sc.edge_out[i].dot(x - corners[i]) <= 1e-12 * scale * sc.edge_out[i].norm();
        if (in_cell) sc.breaks.push_back(x);
        circle_cut = true;
      }
    }
  }
  // The centre: the cell's point nearest the foot (K's deepest point), when in K: the foot of
  // the cell's core feature, so the radial integrals take their exact form. Else the mean of
  // K's corners (inside the convex region's closure).
  Vec3 c = foot;
  if (disk && (circle_cut || !in_disk(foot))) {
    // Inside the region, so that every ray sees one arc (the circle's or K's rim): halfway
    // between the region's point nearest the foot and the mean of the region's corners (the
    // disk's centre when the circle does not cross K's rim).
    const Vec3 rim_near = disk->centre + disk->radius * (foot - disk->centre).normalized();
    const Vec3 near = in_disk(foot) ? foot : circle_deepest.allFinite() ? circle_deepest : rim_near;
    if (sc.breaks.empty()) {
      c = disk->centre;
    } else {
      Vec3 mean = Vec3::Zero();
      for (const Vec3& b : sc.breaks) mean += b;
      c = 0.5 * (near + mean / static_cast<double>(sc.breaks.size()));
    }
    if (!inside_polygon(c)) c = Vec3::Constant(kInf);
  } else if (!inside_polygon(foot)) {
    double best = kInf;
    for (int i = 0; i < nv; ++i) {
      const Vec3& v0 = corners[i];
      const Vec3 e = corners[(i + 1) % nv] - v0;
      const double ee = e.squaredNorm();
      const double t = ee > 0 ? std::clamp((foot - v0).dot(e) / ee, 0.0, 1.0) : 0.0;
      const Vec3 q = v0 + t * e;
      const double d2 = (q - foot).squaredNorm();
      if (d2 < best) {
        best = d2;
        c = q;
      }
    }
  }
  if (!in_disk(c) || !(dist(c) < T)) {
    if (sc.breaks.empty()) return;
    c = Vec3::Zero();
    for (const Vec3& b : sc.breaks) c += b;
    c /= static_cast<double>(sc.breaks.size());
    c = project(c);
  }
  for (const Vec3& b : sc.breaks) acc->Depth(b, a.Depth(b));
  acc->Depth(c, a.Depth(c));

  Vec3 t1, t2;
  Tangents(n, &t1, &t2);
  const double hi = (c - a.m->origin).norm() + a.Bound() + T;
  PlanarJob job{a, &mb, beta, n, acc};
  // Where the ray c + rho u leaves K inside the cell.
  auto ray_end = [&](const Vec3& u) {
    double end = kInf;
    for (int i = 0; i < nv; ++i) {
      const double mu = sc.edge_out[i].dot(u);
      if (mu > 0) end = std::min(end, std::max(0.0, sc.edge_out[i].dot(corners[i] - c)) / mu);
    }
    if (disk) {  // the circle's exit (c is in the disk)
      const Vec3 w = c - disk->centre;
      const double b = u.dot(w), disc = b * b - (w.squaredNorm() - disk->radius * disk->radius);
      end = std::min(end, disc > 0 ? std::max(0.0, -b + std::sqrt(disc)) : 0.0);
    }
    if (!(end > 0)) return 0.0;
    if (end < hi && dist(c + end * u) < T) return end;  // the cell's edge comes first
    return ExitK(a, c, u, std::min(end, hi));
  };
  auto ray = [&](const Vec3& u, double wtheta) { PlanarRay(job, c, u, ray_end(u), wtheta); };
  auto uniform = [&] {
    for (int j = 0; j < kDiscAngles; ++j) {
      const double th = 2 * kPi * (j + 0.5) / kDiscAngles;
      ray(std::cos(th) * t1 + std::sin(th) * t2, 2 * kPi / kDiscAngles);
    }
  };
  if (sc.breaks.empty()) {
    uniform();
    return;
  }
  // Sectors between K's corners (by angle about c). Each sector is swept along the chord
  // between its two corners, x(tau) = B0 + tau (B1 - B0): dtheta = ((x - c) x (B1 - B0)).n /
  // |x - c|^2 dtau. Along a straight edge of K this makes the area integrand a polynomial (the
  // gnomonic substitution), and it keeps the rays dense where a thin region is long.
  sc.angles.clear();
  sc.radii.clear();
  const double tiny = 1e-12 * scale;
  for (const Vec3& b : sc.breaks) {
    const Vec3 d = b - c;
    const double r = d.norm();
    if (r <= tiny) continue;
    sc.angles.push_back(std::atan2(d.dot(t2), d.dot(t1)));
    sc.radii.push_back(r);
  }
  if (sc.angles.empty()) {
    uniform();
    return;
  }
  // Sort the (angle, radius) pairs by angle (insertion sort: few, and deterministic).
  const int na = static_cast<int>(sc.angles.size());
  for (int i = 1; i < na; ++i) {
    for (int j = i; j > 0 && sc.angles[j] < sc.angles[j - 1]; --j) {
      std::swap(sc.angles[j], sc.angles[j - 1]);
      std::swap(sc.radii[j], sc.radii[j - 1]);
    }
  }
  auto point = [&](double th, double r) {
    return Vec3(c + r * (std::cos(th) * t1 + std::sin(th) * t2));
  };
  for (int i = 0; i < na; ++i) {
    const double th0 = sc.angles[i];
    const double th1 = (i + 1 < na) ? sc.angles[i + 1] : sc.angles[0] + 2 * kPi;
    const double r0 = sc.radii[i], r1 = sc.radii[(i + 1) % na];
    const double span = th1 - th0;
    if (!(span > 1e-13)) continue;
    // A chord must see c under less than 180 degrees: split wider sectors (at radii
    // interpolated between the corners').
    const int parts = span < 0.9 * kPi ? 1 : static_cast<int>(std::ceil(span / (2 * kPi / 3)));
    for (int q = 0; q < parts; ++q) {
      const double fa = static_cast<double>(q) / parts, fb = static_cast<double>(q + 1) / parts;
      // Split points on the region's boundary (so that chords follow straight edges).
      auto split_point = [&](double f, double r_corner) {
        if (f == 0 || f == 1) return point(th0 + f * span, r_corner);
        const double th = th0 + f * span;
        const double re = ray_end(std::cos(th) * t1 + std::sin(th) * t2);
        return point(th, re > 0 ? re : r0 + f * (r1 - r0));
      };
      const Vec3 B0 = split_point(fa, fa == 0 ? r0 : r1);
      const Vec3 B1 = split_point(fb, fb == 1 ? r1 : r0);
      const Vec3 chord = B1 - B0;
      const double tha = th0 + fa * span, thb = th0 + fb * span;
      const int want = static_cast<int>(std::ceil(kSectorAngles * span / parts / (2 * kPi)));
      const GaussRule& rule = Gauss(std::max(4, want));
      // Straight edge or arc? Compare the region's extent along the middle direction with the
      // chord's and with the arc's (radius interpolated): sweep along the chord for an edge,
      // by angle for an arc (both make the sector's integrand smooth, the matching one exact
      // for a straight edge or a circle about c). An empty sector (outside the cell) is skipped.
      const double thm = 0.5 * (tha + thb);
      const Vec3 um = std::cos(thm) * t1 + std::sin(thm) * t2;
      const double rm = ray_end(um);
      if (!(rm > 0)) continue;
      const double ra = 0.5 * (B0 - c).norm() + 0.5 * (B1 - c).norm();
      const double den = um.cross(chord).dot(n);
      const double rc = den != 0 ? (B0 - c).cross(chord).dot(n) / den : kInf;
      if (std::abs(rm - ra) < std::abs(rm - rc)) {
        for (int j = 0; j < rule.n; ++j) {
          const double th = tha + (thb - tha) * rule.x[j];
          ray(std::cos(th) * t1 + std::sin(th) * t2, (thb - tha) * rule.w[j]);
        }
        continue;
      }
      for (int j = 0; j < rule.n; ++j) {
        const Vec3 x = B0 + rule.x[j] * chord;
        const Vec3 d = x - c;
        const double dd = d.squaredNorm();
        if (!(dd > 0)) continue;
        const double dtheta = d.cross(chord).dot(n) / dd;
        if (!(dtheta > 0)) continue;
        ray(d / std::sqrt(dd), rule.w[j] * dtheta);
      }
    }
  }
}

// The part of the convex polygon `in` where sign (m . x - c) <= 0 (Sutherland-Hodgman).
void ClipHalfPlane(const std::vector<Vec3>& in, const Vec3& m, double c, double sign,
                   std::vector<Vec3>* out) {
  out->clear();
  const int n = static_cast<int>(in.size());
  for (int i = 0; i < n; ++i) {
    const Vec3& p = in[i];
    const Vec3& q = in[(i + 1) % n];
    const double sp = sign * (m.dot(p) - c), sq = sign * (m.dot(q) - c);
    if (sp <= 0) out->push_back(p);
    if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) out->push_back(p + (sp / (sp - sq)) * (q - p));
  }
}

// A planar piece (a plane: polygon == nullptr; or a convex polygon). Its region in the flesh is
// cut along the core's kink planes (body x_i = +-c, where the core's nearest feature changes)
// into cells: in each the rim is smooth and the depth has one closed form, integrated about the
// foot of that cell's feature.
// The piece's deepest point in the flesh when the foot is off the piece (S's deepest there,
// depth_a, which no cell's centre need be: a cylinder's core near a box's corner reported
// 16.7 mm of 17.4). The distance to the core is convex over the plane, least at the foot: with
// the foot outside the piece, the piece's least is on its boundary, on an edge (golden
// section along each, within the disk) or on the disk's circle (PlanarCell finds that one).
void PieceDeepest(const Body& a, const std::vector<Vec3>& polygon, const Disk* disk, Acc* acc) {
  const double T = a.f->thickness;
  const Vec3 oa = a.m->origin;
  const int nv = static_cast<int>(polygon.size());
  for (int i = 0; i < nv; ++i) {
    const Vec3& v0 = polygon[i];
    const Vec3 e = polygon[(i + 1) % nv] - v0;
    const double ee = e.squaredNorm();
    if (!(ee > 0)) continue;
    double t0 = 0, t1 = 1;
    if (disk) {
      const Vec3 w = v0 - disk->centre;
      const double qb = w.dot(e), qc = w.squaredNorm() - disk->radius * disk->radius;
      const double disc = qb * qb - ee * qc;
      if (!(disc > 0)) continue;
      t0 = std::max(0.0, (-qb - std::sqrt(disc)) / ee);
      t1 = std::min(1.0, (-qb + std::sqrt(disc)) / ee);
      if (!(t0 < t1)) continue;
    }
    // Quick reject by the bounding sphere (as the crossings do).
    const double tc = std::clamp((oa - v0).dot(e) / ee, t0, t1);
    if ((v0 + tc * e - oa).norm() >= a.Bound()) continue;
    double g_min;  // 16 steps: to 5e-4 of the edge, and the depth to its square
    const double t =
        GoldenMin([&](double tt) { return T - a.Depth(v0 + tt * e); }, t0, t1, 16, &g_min);
    if (g_min < T) acc->Depth(v0 + t * e, T - g_min);
  }
}

void PlanarPiece(const Body& a, const Motion& mb, double beta, const Vec3& n, double offset,
                 const std::vector<Vec3>* polygon, Acc* acc, const Disk* disk = nullptr) {
  // S is the piece's part inside the flesh, whatever the core does with the piece's plane: a
  // core reaching past it (a ball pressed on a box edge: below the top face's plane and beyond
  // the side face's) leaves both faces' parts near the edge in the flesh. Where the plane
  // passes through the core, delta = T (the core's rigid contact carries the rest).
  const double T = a.f->thickness;
  const Vec3 s = a.SupportMin(n);
  const double h = n.dot(s) - offset;          // the core's lowest level over the plane
  if (!(h < T)) return;                        // the plane is beyond the flesh
  Vec3 foot = s - h * n;                       // the plane's point nearest the core
  double foot_depth = std::min(T, T - h);
  if (!(h > 0)) {
    const Vec3 s_far = a.SupportMin(-n);
    const double h_far = n.dot(s_far) - offset;  // the core's highest level over the plane
    if (!(h_far > -T)) return;                   // the core is deeper behind it than T
    if (h_far < 0) {                             // wholly behind: the nearest point is s_far's
      foot = s_far - h_far * n;
      foot_depth = T + h_far;
    }
  }
  auto project = [&](const Vec3& p) { return Vec3(p - (n.dot(p) - offset) * n); };
  Scratch& sc = GetScratch();
  std::vector<Vec3>& base = sc.base;
  base.clear();
  const double reach = a.Bound() + (a.m->origin - foot).norm();
  if (disk) {
    // Every point of the flesh is within a.Bound() of a's origin (not of the foot: a core
    // reaching past the cap's plane beside the rim has its foot a core's length away).
    if (!((disk->centre - project(a.m->origin)).norm() < disk->radius + a.Bound())) return;
    Vec3 t1, t2;
    Tangents(n, &t1, &t2);
    const double r = disk->radius;
    base = {disk->centre + r * (-t1 - t2), disk->centre + r * (t1 - t2),
            disk->centre + r * (t1 + t2), disk->centre + r * (-t1 + t2)};
  } else if (polygon) {
    if (polygon->size() < 3) return;
    for (const Vec3& v : *polygon) base.push_back(project(v));
  } else {
    Vec3 t1, t2;
    Tangents(n, &t1, &t2);
    base = {foot + reach * (-t1 - t2), foot + reach * (t1 - t2), foot + reach * (t1 + t2),
            foot + reach * (-t1 + t2)};
  }
  {
    const int nb = static_cast<int>(base.size());
    bool inside = true;
    for (int i = 0; i < nb && inside; ++i) {
      const Vec3 eo = (base[(i + 1) % nb] - base[i]).cross(n);
      inside = eo.dot(foot - base[i]) <= 1e-12 * reach * eo.norm();
    }
    if (disk) inside = inside && (foot - disk->centre).norm() <= disk->radius;
    if (inside) {
      acc->Depth(foot, foot_depth);
    } else {
      PieceDeepest(a, base, disk, acc);
    }
  }
  // The kink planes that cut the piece's plane.
  const Core& core = a.f->core;
  std::array<Vec3, 3> axis_m;
  std::array<double, 3> axis_h;
  int na = 0;
  auto add_axis = [&](int axis, double half) {
    const Vec3 m = a.m->rotation.col(axis);
    if (n.cross(m).norm() > 1e-9) {
      axis_m[na] = m;
      axis_h[na] = half;
      ++na;
    }
  };
  switch (core.kind) {
    case Core::Kind::kBall: break;
    case Core::Kind::kCapsule:
    case Core::Kind::kCylinder: add_axis(1, core.half_length); break;
    case Core::Kind::kBox:
      for (int i = 0; i < 3; ++i) add_axis(i, core.half_size[i]);
      break;
  }
  int combos = 1;
  for (int i = 0; i < na; ++i) combos *= 3;
  const Vec3 o = a.m->origin;
  for (int combo = 0; combo < combos; ++combo) {
    sc.cell_a = base;
    int code = combo;
    bool empty = false;
    for (int i = 0; i < na && !empty; ++i) {
      const int slab = code % 3;
      code /= 3;
      const Vec3& m = axis_m[i];
      const double mid = m.dot(o), half = axis_h[i];
      if (slab == 0 || slab == 1) {  // slab 0: x_i <= -half; slab 1: x_i >= -half
        ClipHalfPlane(sc.cell_a, m, mid - half, slab == 0 ? 1.0 : -1.0, &sc.cell_b);
        std::swap(sc.cell_a, sc.cell_b);
      }
      if (slab == 1 || slab == 2) {  // slab 1: x_i <= half; slab 2: x_i >= half
        ClipHalfPlane(sc.cell_a, m, mid + half, slab == 1 ? 1.0 : -1.0, &sc.cell_b);
        std::swap(sc.cell_a, sc.cell_b);
      }
      empty = sc.cell_a.size() < 3;
    }
    if (empty) continue;
    // Skip cells of no area (a core of zero width along an axis).
    Vec3 area2 = Vec3::Zero();
    for (std::size_t i = 0; i < sc.cell_a.size(); ++i)
      area2 += sc.cell_a[i].cross(sc.cell_a[(i + 1) % sc.cell_a.size()]);
    if (!(std::abs(area2.dot(n)) > 1e-20 * reach * reach)) continue;
    sc.cell = sc.cell_a;
    PlanarCell(a, mb, beta, n, offset, foot, sc.cell, disk, acc);
  }
}

// ---------------------------------------------------------------------------------------------
// A rigid cylinder's side, in its own coordinates. S's part on it is
//   {(phi, y) : |y| <= L, delta_a(P(phi, y)) > 0},  P = c + R_s (R cos phi, y, R sin phi),
// with the area element R dphi dy and the normal (cos phi, 0, sin phi) out of the cylinder
// (into a). Along a generator line (phi fixed) the distance to a's convex core is convex in y,
// so the line's part in the flesh is one interval about its nearest point. Over phi, S is one
// or more arcs: a box resting on a round post makes a whole ring, a box smaller than the post
// one arc at each overhanging corner, a corner on the rim one short arc. (A graph over one
// plane, as the side was integrated before, sees at most the half facing its direction: a box
// resting on a post was pushed sideways by 1.7 % of its weight at 5 mm, and a box's corner on
// a rim beside that direction got no side force at all.) The arcs: kSideLines lines over the
// azimuths the flesh can reach, each local minimum of their distance refined by golden
// section (an arc narrower than the lines' spacing is found from its deepest line), each arc's
// ends by bisection. Gauss in phi over each arc (after x = (1 - cos pi s) / 2, which smooths
// the ends, where the lines' intervals shrink to nothing), Gauss in y over each line's.
constexpr int kSideLines = 24;         // sample lines over the reachable azimuths
constexpr int kSideLineSteps = 36;     // golden-section steps of a line's nearest point
constexpr int kSideEndSteps = 30;      // bisection steps of an arc's end
constexpr int kSideArcAngles = 24;     // Gauss angles a full turn (at least 8 an arc)
constexpr int kSidePoints = 6;         // Gauss points along a line's interval

struct SideLine {
  double g, y;  // the generator line's least distance to the core, and where
};

struct SideJob {
  const Body& a;
  const SurfacePiece& s;
  double T, R, B;   // the flesh, the side's radius, the flesh's reach from a's origin
  double ylo, yhi;  // the side's axial span within reach

  Vec3 Point(double phi, double y) const {
    return s.centre + s.rotation * Vec3(R * std::cos(phi), y, R * std::sin(phi));
  }
  double Dist(double phi, double y) const { return T - a.Depth(Point(phi, y)); }
  SideLine Line(double phi) const {
    SideLine l;
    l.y = GoldenMin([&](double y) { return Dist(phi, y); }, ylo, yhi, kSideLineSteps, &l.g);
    for (const double end : {ylo, yhi}) {  // the minimum may sit on an end (a rim)
      const double ge = Dist(phi, end);
      if (ge < l.g) {
        l.g = ge;
        l.y = end;
      }
    }
    return l;
  }
  // An arc's end between phi_in (its line in the flesh) and phi_out.
  double EndBetween(double phi_in, double phi_out) const {
    for (int it = 0; it < kSideEndSteps; ++it) {
      const double m = 0.5 * (phi_in + phi_out);
      if (Line(m).g < T) phi_in = m; else phi_out = m;
    }
    return 0.5 * (phi_in + phi_out);
  }
};

// The side's arcs in the flesh, as [start, end] in phi (start < end; a whole ring is
// [phi0, phi0 + 2 pi]), from the sample lines over [phi0, phi0 + span] (periodic for a ring);
// S's deepest points go to acc. Returns their count (at most 2 kSideLines).
int SideArcs(const SideJob& j, double phi0, double span, bool ring, Acc* acc, double (*arcs)[2]) {
  const int n = ring ? kSideLines : kSideLines + 1;  // a ring's lines are periodic: no end line
  SideLine lines[kSideLines + 1];
  for (int i = 0; i < n; ++i) lines[i] = j.Line(phi0 + span * i / kSideLines);
  auto at = [&](int i) -> const SideLine& { return lines[ring ? (i % n + n) % n : i]; };
  auto phi_of = [&](int i) { return phi0 + span * i / kSideLines; };  // i past n: a ring's turn on
  int n_arcs = 0, inside = 0;
  for (int i = 0; i < n; ++i) inside += lines[i].g < j.T;
  if (ring && inside == n) {
    arcs[0][0] = phi0;
    arcs[0][1] = phi0 + 2 * kPi;
    n_arcs = 1;
  } else {
    // Runs of lines in the flesh; a ring's, from a line outside it.
    int first = 0;
    if (ring) while (lines[first].g < j.T) ++first;
    const int last = ring ? first + n : n;
    for (int i = first; i < last; ++i) {
      if (!(at(i).g < j.T)) continue;
      int k = i;
      while (k + 1 < last && at(k + 1).g < j.T) ++k;
      arcs[n_arcs][0] = i > 0 || ring ? j.EndBetween(phi_of(i), phi_of(i - 1)) : phi0;
      arcs[n_arcs][1] = k + 1 < last || ring ? j.EndBetween(phi_of(k), phi_of(k + 1)) : phi0 + span;
      ++n_arcs;
      i = k;
    }
  }
  // Each local minimum of the lines, refined: S's deepest points (depth_a), and the arcs
  // between two lines (a minimum of lines outside the flesh that dips into it). Strictly below
  // the line before: a level ring (a box resting on a post) has none.
  for (int i = 0; i < n; ++i) {
    const bool has_prev = ring || i > 0, has_next = ring || i + 1 < n;
    if ((has_prev && !(lines[i].g < at(i - 1).g)) || (has_next && at(i + 1).g < lines[i].g))
      continue;
    const double lo = phi_of(has_prev ? i - 1 : i), hi = phi_of(has_next ? i + 1 : i);
    double g_m;
    const double m =
        GoldenMin([&](double phi) { return j.Line(phi).g; }, lo, hi, kSideLineSteps, &g_m);
    if (!(g_m < j.T)) continue;
    const SideLine deepest = j.Line(m);
    acc->Depth(j.Point(m, deepest.y), j.T - deepest.g);
    if (lines[i].g < j.T) continue;  // in an arc found already
    arcs[n_arcs][0] = j.EndBetween(m, lo);
    arcs[n_arcs][1] = j.EndBetween(m, hi);
    ++n_arcs;
  }
  return n_arcs;
}

// One arc [start, start + arc] of the side: Gauss in phi (a whole ring: equal angles,
// periodic; an arc: after x = (1 - cos pi s) / 2), and along each line's interval in the flesh.
void SideArc(const SideJob& j, const Motion& mb, double beta, double start, double arc, Acc* acc) {
  const bool whole = arc >= 2 * kPi * (1 - 1e-12);
  const int want = static_cast<int>(std::ceil(kSideArcAngles * arc / (2 * kPi)));
  const GaussRule& gphi = Gauss(std::max(8, want));
  const GaussRule& gy = Gauss(kSidePoints);
  const int m = whole ? kSideArcAngles : gphi.n;
  const Vec3 axis = j.s.rotation.col(1);
  for (int i = 0; i < m; ++i) {
    double phi, wphi;
    if (whole) {
      phi = start + arc * (i + 0.5) / m;
      wphi = arc / m;
    } else {
      const double sx = gphi.x[i];
      phi = start + arc * 0.5 * (1 - std::cos(kPi * sx));
      wphi = arc * 0.5 * kPi * std::sin(kPi * sx) * gphi.w[i];
    }
    const SideLine l = j.Line(phi);
    if (!(l.g < j.T)) continue;
    acc->Depth(j.Point(phi, l.y), j.T - l.g);
    // The interval's ends: a safeguarded root of delta = 0 on each side of the nearest point.
    auto minus_depth = [&](double y, double* df) {
      Vec3 grad;
      const double d = j.a.Depth(j.Point(phi, y), &grad);
      *df = -grad.dot(axis);
      return -d;
    };
    const double tol = 1e-14 * j.B;
    const double y0 = j.Dist(phi, j.ylo) < j.T
                          ? j.ylo
                          : SafeRoot(minus_depth, j.ylo, l.y, 0.5 * (j.ylo + l.y), tol);
    const double y1 = j.Dist(phi, j.yhi) < j.T
                          ? j.yhi
                          : SafeRoot(minus_depth, l.y, j.yhi, 0.5 * (l.y + j.yhi), tol);
    const PlanarJob job{j.a, &mb, beta, j.s.rotation * Vec3(std::cos(phi), 0, std::sin(phi)), acc};
    for (int k = 0; k < gy.n; ++k) {
      const double y = y0 + (y1 - y0) * gy.x[k];
      PlanarSample(job, j.Point(phi, y), j.R * wphi * (y1 - y0) * gy.w[k]);
    }
  }
}

void SidePatch(const Body& a, const Motion& mb, double beta, const SurfacePiece& s, Acc* acc) {
  const double R = s.radius, L = s.half_length;
  const Vec3 oa = s.rotation.transpose() * (a.m->origin - s.centre);  // a's origin, local
  const double B = a.Bound();  // the flesh lies within B of a's origin
  const SideJob j{a, s, a.f->thickness, R, B, std::max(-L, oa.y() - B), std::min(L, oa.y() + B)};
  if (!(j.ylo < j.yhi) || !(R > 0)) return;
  // The azimuths whose lines come within B of a's origin (sideways).
  const double rho_a = std::hypot(oa.x(), oa.z());
  const double phi_a = rho_a > 0 ? std::atan2(oa.z(), oa.x()) : 0.0;
  double half = kPi;
  if (rho_a > 0) {
    const double cmin = (R * R + rho_a * rho_a - B * B) / (2 * R * rho_a);
    if (cmin >= 1) return;
    if (cmin > -1) half = std::acos(cmin);
  }
  double arcs[2 * kSideLines][2];
  const int n_arcs = SideArcs(j, phi_a - half, 2 * half, half >= kPi, acc, arcs);
  for (int q = 0; q < n_arcs; ++q) {
    if (arcs[q][1] > arcs[q][0]) SideArc(j, mb, beta, arcs[q][0], arcs[q][1] - arcs[q][0], acc);
  }
}

// ---------------------------------------------------------------------------------------------
// The graph method.

// The partner's side of h: a deformable body, or a rigid sphere or capsule piece.
struct GraphPartner {
  const Body* b = nullptr;            // deformable partner
  const SurfacePiece* piece = nullptr;  // rigid curved piece
  double ka = 0, kb = 0;

  // h at P and its gradient; delta_a (and its gradient), delta_b.
  double Eval(const Body& a, const Vec3& P, Vec3* gh, double* da, Vec3* gda, double* db,
              Vec3* gdb) const {
    if (b) {
      *da = a.Depth(P, gda, /*extend=*/true);
      *db = b->Depth(P, gdb, /*extend=*/true);
      *gh = ka * *gda - kb * *gdb;
      return ka * *da - kb * *db;
    }
    *da = a.Depth(P, gda);
    *db = 0;
    *gdb = Vec3::Zero();
    return PieceDistance(P, gh);
  }

  // The rigid piece's signed distance (negative inside) and its gradient.
  double PieceDistance(const Vec3& P, Vec3* grad) const {
    const SurfacePiece& s = *piece;
    const Vec3 q = s.rotation.transpose() * (P - s.centre);
    Vec3 gl;
    double phi;
    switch (s.kind) {
      case SurfacePiece::Kind::kSphere: {
        const double r = q.norm();
        gl = r > 0 ? Vec3(q / r) : Vec3::UnitY();
        phi = r - s.radius;
        break;
      }
      default: {  // capsule
        const Vec3 d = q - Vec3(0, std::clamp(q.y(), -s.half_length, s.half_length), 0);
        const double r = d.norm();
        gl = r > 0 ? Vec3(d / r) : Vec3(q.x() > 0 ? 1 : -1, 0, 0);
        phi = r - s.radius;
        break;
      }
    }
    *grad = s.rotation * gl;
    return phi;
  }

  // The point of the piece's surface nearest to P (world).
  Vec3 PieceProject(const Vec3& P) const {
    const SurfacePiece& s = *piece;
    const Vec3 q = s.rotation.transpose() * (P - s.centre);
    const double L = s.kind == SurfacePiece::Kind::kSphere ? 0.0 : s.half_length;
    const Vec3 axial(0, std::clamp(q.y(), -L, L), 0);
    const Vec3 d = q - axial;
    const double r = d.norm();
    return s.centre + s.rotation * (axial + s.radius * (r > 0 ? Vec3(d / r) : Vec3::UnitX()));
  }

  // The piece's point maximising e . x (ties: centre of the tied set).
  Vec3 PieceSupportMax(const Vec3& e) const {
    const SurfacePiece& s = *piece;
    const Vec3 el = s.rotation.transpose() * e;
    constexpr double kTie = 1e-12;
    const double side = std::abs(el.y()) <= kTie ? 0.0 : (el.y() > 0 ? 1.0 : -1.0);
    Vec3 q = Vec3::Zero();
    if (s.kind == SurfacePiece::Kind::kSphere) {
      q = s.radius * el;
    } else {
      q = Vec3(0, side * s.half_length, 0) + s.radius * el;
    }
    return s.centre + s.rotation * q;
  }

  // Lowest s of the line x + s e to search (a point inside the rigid piece when the line
  // passes through it): the line's closest approach to the piece's centre or axis segment.
  double PieceLow(const Vec3& x, const Vec3& e) const {
    const SurfacePiece& s = *piece;
    if (s.kind == SurfacePiece::Kind::kSphere) return e.dot(s.centre - x);
    const Vec3 axis = s.rotation.col(1);
    const Vec3 A = s.centre - s.half_length * axis;
    const double L = 2 * s.half_length;
    // Closest points of the line x + s e and the segment A + t axis, t in [0, L].
    const Vec3 w0 = x - A;
    const double cb = e.dot(axis), d = e.dot(w0), ee = axis.dot(w0);
    const double den = 1 - cb * cb;
    double t = den > 1e-12 ? (ee - cb * d) / den : 0.5 * L;
    t = std::clamp(t, 0.0, L);
    return (A + t * axis - x).dot(e);
  }

  double Bound(const Vec3& x, const Vec3& e) const {
    if (b) {
      const Vec3 d = b->m->origin - x;
      return (d - e.dot(d) * e).norm() + b->Bound();
    }
    const SurfacePiece& s = *piece;
    const Vec3 d = s.centre - x;
    double r = s.radius;
    if (s.kind != SurfacePiece::Kind::kSphere) r = s.half_length + s.radius;
    return (d - e.dot(d) * e).norm() + r;
  }
};

struct SPoint {
  bool ok = false;
  double s = 0;
  Vec3 P{0, 0, 0}, gh{0, 0, 0}, gda{0, 0, 0}, gdb{0, 0, 0};
  double da = 0, db = 0;
};

struct GraphJob {
  Body a;
  GraphPartner partner;
  const Motion* mb;
  double beta;
  Vec3 e, x0, t1, t2;
  double s_hi;     // the top of the search: a's core support level
  double s_lo;     // pair: b's core support level (rigid: per line)
  double scale;
  double H = 0;    // the centre's distance to a's skeleton (the radial substitution's length)
};

// S's point on the line x + s e.
SPoint LinePointBracketed(const GraphJob& j, const Vec3& x, double s_guess) {
  SPoint out;
  double lo = j.partner.b ? j.s_lo : j.partner.PieceLow(x, j.e);
  double hi = j.s_hi;
  if (!(hi > lo)) return out;
  Vec3 gh, gda, gdb;
  double da, db;
  const double hlo = j.partner.Eval(j.a, x + lo * j.e, &gh, &da, &gda, &db, &gdb);
  const double hhi = j.partner.Eval(j.a, x + hi * j.e, &gh, &da, &gda, &db, &gdb);
  if (!(hlo <= 0) || !(hhi >= 0)) return out;
  auto f = [&](double s, double* d) {
    Vec3 g, ga, gb;
    double a1, b1;
    const double v = j.partner.Eval(j.a, x + s * j.e, &g, &a1, &ga, &b1, &gb);
    *d = g.dot(j.e);
    return v;
  };
  const double s = SafeRoot(f, lo, hi, s_guess, 1e-15 * j.scale);
  out.ok = true;
  out.s = s;
  out.P = x + s * j.e;
  j.partner.Eval(j.a, out.P, &out.gh, &out.da, &out.gda, &out.db, &out.gdb);
  return out;
}

// S's point on the line x + s e: Newton from the warm start (neighbouring points of S are a
// good guess: 1-3 steps), the bracketed search when Newton does not settle at once.
SPoint LinePoint(const GraphJob& j, const Vec3& x, double s_guess) {
  SPoint sp;
  double s = s_guess;
  const double tol = 1e-13 * j.scale;
  for (int it = 0; it < 6; ++it) {
    sp.P = x + s * j.e;
    const double h = j.partner.Eval(j.a, sp.P, &sp.gh, &sp.da, &sp.gda, &sp.db, &sp.gdb);
    const double dh = sp.gh.dot(j.e);
    if (!(dh > 0) || !std::isfinite(h)) break;
    const double step = h / dh;
    if (std::abs(step) <= tol) {
      if (!(s >= (j.partner.b ? j.s_lo : -kInf) - tol && s <= j.s_hi + tol)) break;
      sp.ok = true;
      sp.s = s;
      return sp;
    }
    s -= step;
  }
  return LinePointBracketed(j, x, s_guess);
}

// The rim of S over the ray x0 + rho u: delta_a = 0 and delta_b = 0 (pair) or the piece's
// distance = 0 (rigid) at x0 + rho u + s e; 2-D Newton from the neighbouring ray's rim point.
bool RimNewton(const GraphJob& j, const Vec3& u, double bound, double* rho, double* s) {
  double r = *rho, t = *s;
  for (int it = 0; it < 12; ++it) {
    Vec3 gh, gda, gdb;
    double da, db;
    const Vec3 P = j.x0 + r * u + t * j.e;
    const double h = j.partner.Eval(j.a, P, &gh, &da, &gda, &db, &gdb);
    const double f2 = j.partner.b ? db : h;
    const Vec3 g2 = j.partner.b ? gdb : gh;
    const double a11 = gda.dot(u), a12 = gda.dot(j.e), a21 = g2.dot(u), a22 = g2.dot(j.e);
    const double det = a11 * a22 - a12 * a21;
    if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
    const double dr = (da * a22 - a12 * f2) / det, ds = (a11 * f2 - a21 * da) / det;
    r -= dr;
    t -= ds;
    if (!(r > 0 && r <= bound) || !std::isfinite(t)) return false;
    if (std::abs(dr) + std::abs(ds) <= 1e-13 * j.scale) {
      *rho = r;
      *s = t;
      return true;
    }
  }
  return false;
}

struct RayWarm {
  bool have = false;
  double rho = 0, s = 0;                        // the previous ray's rim
  std::array<double, 16> node_s{};              // the previous ray's S points
};

void GraphRay(const GraphJob& j, const Vec3& u, double bound, RayWarm* warm, double wtheta,
              Acc* acc, double s0) {
  double rmax = -1, s_rim = 0;
  if (!(rmax > 0) && warm->have) {
    double r = warm->rho, t = warm->s;
    if (RimNewton(j, u, bound, &r, &t)) {
      // Accept only a rim the line search agrees with (delta_a changes sign there).
      rmax = r;
      s_rim = t;
    }
  }
  if (!(rmax > 0)) {
    // psi(rho) = delta_a at S's point over x0 + rho u: positive inside.
    double s_warm = s0;
    auto psi = [&](double rho, double* d) {
      const SPoint sp = LinePointBracketed(j, j.x0 + rho * u, s_warm);
      if (!sp.ok) {
        *d = 0;
        return -kInf;
      }
      s_warm = sp.s;
      const double he = sp.gh.dot(j.e);
      const double sprime = he != 0 ? -sp.gh.dot(u) / he : 0;
      *d = sp.gda.dot(u + sprime * j.e);
      return sp.da;
    };
    double lo = 0, hi = bound;
    double rho = warm->have ? std::clamp(warm->rho, 0.0, bound) : 0.5 * bound;
    if (!(rho > 0 && rho < bound)) rho = 0.5 * bound;
    double d;
    if (psi(bound, &d) > 0) {
      rmax = bound;
    } else {
      for (int it = 0; it < kRootIterations; ++it) {
        const double v = psi(rho, &d);
        if (v > 0) lo = rho; else hi = rho;
        double nr = (std::isfinite(v) && d < 0) ? rho - v / d : 0.5 * (lo + hi);
        if (!(nr > lo && nr < hi)) nr = 0.5 * (lo + hi);
        if (std::abs(nr - rho) <= 1e-13 * j.scale || hi - lo <= 1e-13 * j.scale) {
          rho = nr;
          break;
        }
        rho = nr;
      }
      rmax = rho;
    }
    s_rim = s_warm;
  }
  if (!(rmax > 0)) return;
  // Radially: rho = sqrt(u^2 - H^2), u = H + (u1 - H) s^2 (s in [0, 1]), H the centre's
  // distance to a's skeleton: for a ball's S on a plane delta_a = T + r - u, so the static
  // force is a polynomial in s (exact), and the moments (P is linear in rho) are smooth in s.
  const double H = j.H;
  const GaussRule& g = Gauss(H > 0 ? kPairRadialPoints : kPairRadialPointsFlat);
  const double u1 = std::sqrt(H * H + rmax * rmax);
  const double kb = j.partner.kb;
  const double ka = j.partner.ka;
  for (int i = 0; i < g.n; ++i) {
    const double sx = g.x[i];
    double rh, w;  // w: rho d rho d theta
    if (H > 0) {
      const double uu = H + (u1 - H) * sx * sx;
      rh = std::sqrt(std::max(0.0, (uu - H) * (uu + H)));
      w = g.w[i] * 2 * (u1 - H) * sx * uu * wtheta;
    } else {
      rh = rmax * sx;
      w = g.w[i] * rmax * rh * wtheta;
    }
    const double guess = warm->have ? warm->node_s[i] : (i == 0 ? s0 : warm->node_s[i - 1]);
    const SPoint sp = LinePoint(j, j.x0 + rh * u, guess);
    if (!sp.ok) continue;
    warm->node_s[i] = sp.s;
    if (!(sp.da > 0)) continue;
    const double he = sp.gh.dot(j.e);
    const double ghn = sp.gh.norm();
    if (!(he > 0) || !(ghn > 0)) continue;
    const Vec3 n = sp.gh / ghn;
    const Vec3 vector_area = sp.gh * (w / he);
    const double area = ghn * w / he;
    const double p = ka * sp.da * Damping(*j.a.m, *j.mb, j.beta, sp.P, n);
    acc->Add(sp.P, p, ka * sp.da, vector_area, area);
    if (j.partner.b) {
      const double ga = sp.gda.dot(j.e), gb = -sp.gdb.dot(j.e);
      const double den = ka * ga + kb * gb;
      if (den > 0 && ga > 0 && gb > 0) acc->stiffness += ka * kb * ga * gb / den * w;
    } else {
      acc->stiffness += ka * n.dot(sp.gda) * area;
    }
    acc->Depth(sp.P, sp.da, std::max(0.0, sp.db));
    acc->Record(sp.P, p, sp.da, sp.db);
  }
  warm->have = true;
  warm->rho = rmax;
  warm->s = s_rim;
}

// The rigid piece's surface point deepest in a's flesh, from `start` (world): alternating
// projections between a's core and the piece's surface (a fixed count; each step moves to the
// piece's point nearest the core's point nearest the last), which converge to the nearest pair
// of a convex core and a convex surface. The graph's other centre candidates (the support
// points along e) can all miss S where the core meets the piece off their lines: a box's
// corner 7.7 mm into a capsule beside them got no force at all (pair_kinds_test).
Vec3 DeepestOnPiece(const Body& a, const GraphPartner& partner, const Vec3& start) {
  constexpr int kSteps = 24;
  Vec3 X = partner.PieceProject(start);
  for (int k = 0; k < kSteps; ++k) {
    Vec3 grad;
    const double d = a.Depth(X, &grad);
    if (!(d < a.f->thickness)) break;  // on the core: as deep as it gets
    const Vec3 next = partner.PieceProject(X + (a.f->thickness - d) * grad);
    if ((next - X).squaredNorm() == 0) break;
    X = next;
  }
  return X;
}

// A deformable pair's point of S nearest both cores, from `start` (world): the midpoint of the
// cores' nearest points, by alternating projections (a fixed count), where S (delta_a = delta_b
// for equal stiffness) is deepest. The supports' lines can all miss S: a box's flesh 2 mm into a
// cylinder's, beside them, got no force at all (pair_kinds_test).
Vec3 DeepestBetweenCores(const Body& a, const Body& b, const Vec3& start) {
  constexpr int kSteps = 24;
  auto onto_core = [](const Body& body, const Vec3& p) {
    Vec3 grad;
    const double d = body.Depth(p, &grad);
    return d < body.f->thickness ? Vec3(p + (body.f->thickness - d) * grad) : p;
  };
  Vec3 xb = onto_core(b, start), xa = onto_core(a, xb);
  for (int k = 0; k < kSteps; ++k) {
    xb = onto_core(b, xa);
    xa = onto_core(a, xb);
  }
  return 0.5 * (xa + xb);
}

void GraphPatch(const Body& a, const GraphPartner& partner, const Motion& mb, double beta,
                const Vec3& e, Acc* acc) {
  GraphJob j{a, partner, &mb, beta, e, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0, 0, 0, 0};
  const Vec3 pa = a.SupportMin(e);
  const Vec3 pb = partner.b ? partner.b->SupportMin(-e) : partner.PieceSupportMax(e);
  j.scale = a.Bound() + (partner.b ? partner.b->Bound() : partner.piece->radius +
                                                              partner.piece->half_length);
  // The line search's range along e (s measured from x0, which is chosen on the plane through
  // the midpoint of the support points).
  const Vec3 mid = 0.5 * (pa + pb);
  auto on_plane = [&](const Vec3& p) { return Vec3(p - e.dot(p - mid) * e); };
  j.s_hi = e.dot(pa - mid);
  j.s_lo = e.dot(pb - mid);
  if (partner.b && !(j.s_hi > j.s_lo)) return;  // the cores overlap along e
  // A rigid piece: S may lie beyond a's core support plane (the core reaching past the piece's
  // own support plane, beside a cylinder's rim): search each line up to the piece's support
  // level too, where every point is outside the piece.
  if (!partner.b) j.s_hi = std::max(j.s_hi, j.s_lo);
  if (partner.b) {
    // S may lie inside a core once that flesh is crushed (Body::Depth's `extend`): up to the
    // other flesh's thickness into it, and no deeper than half the core (past which the
    // extended depth would fall again).
    const double far_a = e.dot(a.SupportMin(-e) - mid);               // a's core spans [s_hi, far_a]
    const double far_b = e.dot(partner.b->SupportMin(e) - mid);       // b's spans [far_b, s_lo]
    const double lo = std::max(std::min(j.s_lo, j.s_hi - a.f->thickness), 0.5 * (j.s_lo + far_b));
    const double hi = std::min(std::max(j.s_hi, j.s_lo + partner.b->f->thickness),
                               0.5 * (j.s_hi + far_a));
    j.s_lo = lo;
    j.s_hi = hi;
  }
  // The centre line: the candidate whose S point is deepest (the supports', and the point of
  // the piece deepest in the flesh, or of S nearest both cores).
  const Vec3 deepest = partner.b ? DeepestBetweenCores(a, *partner.b, mid)
                                 : DeepestOnPiece(a, partner, pb);
  Vec3 cand[4] = {mid, on_plane(pa), on_plane(pb), on_plane(deepest)};
  const int n_cand = 4;
  SPoint sps[4];
  double best = 0;
  int best_k = -1;
  for (int k = 0; k < n_cand; ++k) {
    j.x0 = cand[k];
    sps[k] = LinePoint(j, cand[k], 0.5 * (j.s_lo + j.s_hi));
    if (sps[k].ok && sps[k].da > best) {
      best = sps[k].da;
      best_k = k;
    }
  }
  if (!(best > 0)) return;
  // Flat faces pressed together are deepest all over their overlap: centre the grid on the
  // smaller body's face there (a brick on a cushion: the brick's face), not on the midpoint
  // of the two supports, so the polar grid sees S about its middle.
  {
    const double tie = 1e-9 * a.f->thickness;
    const bool b_smaller = partner.b ? partner.b->Bound() < a.Bound() : false;
    const int prefer = b_smaller ? 2 : 1;
    if (sps[prefer].ok && sps[prefer].da >= best - tie) best_k = prefer;
  }
  SPoint best_sp = sps[best_k];
  j.x0 = on_plane(best_sp.P);
  acc->Depth(best_sp.P, best_sp.da, std::max(0.0, best_sp.db));
  {
    // Rounded cores (ball, capsule) on both sides: the substitution's length, the same for
    // either order of the pair. Else 0: plain rho.
    auto skeleton = [](const Body& body, double depth) {
      const Core& c = body.f->core;
      if (c.kind != Core::Kind::kBall && c.kind != Core::Kind::kCapsule) return -1.0;
      return body.f->thickness + c.radius - depth;
    };
    double H = skeleton(a, best_sp.da);
    if (partner.b) H = std::min(H, skeleton(*partner.b, best_sp.db));
    j.H = H > 1e-6 * j.scale ? H : 0.0;
  }
  Tangents(e, &j.t1, &j.t2);
  const double bound = std::min(a.Bound() + (a.m->origin - j.x0 - e.dot(a.m->origin - j.x0) * e).norm(),
                                partner.Bound(j.x0, e));
  RayWarm warm;
  for (int k = 0; k < kUniformAngles; ++k) {
    const double th = 2 * kPi * (k + 0.5) / kUniformAngles;
    const Vec3 u = std::cos(th) * j.t1 + std::sin(th) * j.t2;
    GraphRay(j, u, bound, &warm, 2 * kPi / kUniformAngles, acc, best_sp.s);
  }
}

bool Finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

void RecordPatchSamples(std::vector<PatchSample>* out) { g_recorder = out; }

Patch PairPatch(const Flesh& a, const Motion& ma, const Partner& b, const Vec3& normal_hint) {
  Patch out;
  Vec3 e = normal_hint;
  const double en = e.norm();
  e = (en > 0 && std::isfinite(en)) ? Vec3(e / en) : Vec3(0, 1, 0);
  out.normal = e;
  const bool a_ok = a.thickness > 0 && a.stiffness > 0 && std::isfinite(a.thickness) &&
                    std::isfinite(a.stiffness) && a.damping >= 0;
  if (!a_ok) return out;
  Acc acc;
  acc.com_a = ma.com;
  acc.com_b = b.motion.com;
  const Body body_a{&a, &ma};
  if (b.flesh) {
    const Flesh& fb = *b.flesh;
    if (!(fb.thickness > 0 && fb.stiffness > 0 && std::isfinite(fb.stiffness))) return out;
    const Body body_b{&fb, &b.motion};
    const double beta = (fb.stiffness * a.damping + a.stiffness * fb.damping) /
                        (a.stiffness + fb.stiffness);
    GraphPartner gp;
    gp.b = &body_b;
    gp.ka = a.stiffness;
    gp.kb = fb.stiffness;
    GraphPatch(body_a, gp, b.motion, beta, e, &acc);
  } else if (b.pieces) {
    for (const SurfacePiece& s : *b.pieces) {
      switch (s.kind) {
        case SurfacePiece::Kind::kPlane:
          PlanarPiece(body_a, b.motion, a.damping, s.normal, s.offset, nullptr, &acc);
          break;
        case SurfacePiece::Kind::kPolygon:
          PlanarPiece(body_a, b.motion, a.damping, s.normal, s.offset, &s.polygon, &acc);
          break;
        case SurfacePiece::Kind::kCylinder: {
          // A rim is two surfaces meeting at a right angle: each cap is a planar piece (a disk),
          // the side is integrated in its own coordinates (SidePatch).
          const Vec3 axis = s.rotation.col(1);
          for (const double side : {1.0, -1.0}) {
            const Disk cap{s.centre + side * s.half_length * axis, s.radius};
            PlanarPiece(body_a, b.motion, a.damping, side * axis, side * axis.dot(cap.centre),
                        nullptr, &acc, &cap);
          }
          SidePatch(body_a, b.motion, a.damping, s, &acc);
          break;
        }
        default: {
          GraphPartner gp;
          gp.piece = &s;
          gp.ka = a.stiffness;
          GraphPatch(body_a, gp, b.motion, a.damping, e, &acc);
          break;
        }
      }
    }
  }
  if (!(acc.area > 0) || !Finite(acc.force) || !Finite(acc.torque_a) || !Finite(acc.torque_b)) {
    if (acc.deepest > -kInf && Finite(acc.deepest_point)) out.centre_of_pressure = acc.deepest_point;
    return out;
  }
  out.touching = true;
  out.force = acc.force;
  out.torque_a = acc.torque_a;
  out.torque_b = acc.torque_b;
  out.elastic_force = acc.elastic;
  out.elastic_torque_a = acc.elastic_torque_a;
  out.elastic_torque_b = acc.elastic_torque_b;
  out.damping = b.flesh ? (b.flesh->stiffness * a.damping + a.stiffness * b.flesh->damping) /
                              (a.stiffness + b.flesh->stiffness)
                        : a.damping;
  const double fn = acc.force.norm();
  if (fn > 0) out.normal = acc.force / fn;
  out.normal_force = out.force.dot(out.normal);
  out.area = acc.area;
  out.centre_of_pressure = acc.p_sum > 0 ? Vec3(acc.cop_sum / acc.p_sum) : acc.deepest_point;
  out.depth_a = acc.depth_a;
  out.depth_b = acc.depth_b;
  out.stiffness = acc.stiffness;
  return out;
}

}  // namespace guidesim::deform
