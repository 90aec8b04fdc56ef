#include "deform/display.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "deform/display_bulge.h"

namespace guidesim::deform {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// The core's nearest point (body frame of the core).

Vec3 CoreNearest(const Core& c, const Vec3& p) {
  switch (c.kind) {
    case Core::Kind::kBall: {
      const double n = p.norm();
      return n <= c.radius ? p : Vec3((c.radius / n) * p);
    }
    case Core::Kind::kCapsule: {
      const Vec3 s(0, std::clamp(p.y(), -c.half_length, c.half_length), 0);
      const Vec3 q = p - s;
      const double n = q.norm();
      return n <= c.radius ? p : Vec3(s + (c.radius / n) * q);
    }
    case Core::Kind::kBox:
      return p.cwiseMax(-c.half_size).cwiseMin(c.half_size);
    case Core::Kind::kCylinder: {
      const double rho = std::hypot(p.x(), p.z());
      const double f = rho > c.radius ? c.radius / rho : 1.0;
      return Vec3(f * p.x(), std::clamp(p.y(), -c.half_length, c.half_length), f * p.z());
    }
  }
  return p;
}

// min over the core of n . x (body frame, n unit).
double CoreSupportMin(const Core& c, const Vec3& n) {
  switch (c.kind) {
    case Core::Kind::kBall: return -c.radius;
    case Core::Kind::kCapsule: return -std::abs(n.y()) * c.half_length - c.radius;
    case Core::Kind::kBox: return -n.cwiseAbs().dot(c.half_size);
    case Core::Kind::kCylinder:
      return -std::abs(n.y()) * c.half_length - c.radius * std::hypot(n.x(), n.z());
  }
  return 0;
}

// ---------------------------------------------------------------------------------------
// The rest mesh.

struct MeshBuilder {
  DisplayMesh* mesh;
  int Add(const Vec3& origin, const Vec3& dir, double thickness) {
    mesh->ray_origin.push_back(origin);
    mesh->ray_dir.push_back(dir);
    mesh->rest.vertices.push_back(origin + thickness * dir);
    return static_cast<int>(mesh->rest.vertices.size()) - 1;
  }
  // The quad q0 q1 q2 q3 (counter-clockwise seen from outside) as two triangles split along
  // its shorter diagonal (the first one on a tie).
  void Quad(int q0, int q1, int q2, int q3) {
    const auto& v = mesh->rest.vertices;
    const double d02 = (v[q2] - v[q0]).squaredNorm();
    const double d13 = (v[q3] - v[q1]).squaredNorm();
    if (d13 < d02 * (1 - 1e-9)) {
      mesh->rest.triangles.push_back({q0, q1, q3});
      mesh->rest.triangles.push_back({q1, q2, q3});
    } else {
      mesh->rest.triangles.push_back({q0, q1, q2});
      mesh->rest.triangles.push_back({q0, q2, q3});
    }
  }
};

// The coordinates of one axis of the lattice whose cube maps onto a core box of half size H
// grown by rho: an arc of 45 degrees in equal angles (-H - rho tan(phi)), the flat part
// [-H, H] in equal steps of about e_flat, the other arc.
std::vector<double> AxisSamples(double H, double rho, int n_arc, double e_flat) {
  std::vector<double> s;
  for (int j = 0; j <= n_arc; ++j) s.push_back(-H - rho * std::tan(kPi / 4 * (n_arc - j) / n_arc));
  if (H > 0) {
    const int nf = std::max(1, static_cast<int>(std::ceil(2 * H / e_flat - 1e-9)));
    for (int j = 1; j < nf; ++j) s.push_back(-H + 2 * H * j / nf);
    s.push_back(H);
  }
  for (int j = 1; j <= n_arc; ++j) s.push_back(H + rho * std::tan(kPi / 4 * j / n_arc));
  return s;
}

// The surface of the box of half size H (some may be 0) grown by rho: every point of a cube
// lattice p maps to c + rho n, c = clamp(p, -H, H), n = unit(p - c). The ray of that vertex
// starts at c + r0 n (r0: the core's own rounding, for ball and capsule cores).
void RoundedBoxMesh(const Vec3& H, double r0, double T, int n_arc, double e_flat,
                    DisplayMesh* mesh) {
  const double rho = r0 + T;
  const std::vector<double> s[3] = {AxisSamples(H.x(), rho, n_arc, e_flat),
                                    AxisSamples(H.y(), rho, n_arc, e_flat),
                                    AxisSamples(H.z(), rho, n_arc, e_flat)};
  const int64_t n[3] = {static_cast<int64_t>(s[0].size()), static_cast<int64_t>(s[1].size()),
                        static_cast<int64_t>(s[2].size())};
  std::unordered_map<int64_t, int> index;
  MeshBuilder b{mesh};
  auto vertex = [&](int64_t i, int64_t j, int64_t k) {
    const int64_t key = (i * n[1] + j) * n[2] + k;
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    const Vec3 p(s[0][i], s[1][j], s[2][k]);
    const Vec3 c = p.cwiseMax(-H).cwiseMin(H);
    const Vec3 dir = (p - c).normalized();
    const int id = b.Add(c + r0 * dir, dir, T);
    index.emplace(key, id);
    return id;
  };
  for (int a = 0; a < 3; ++a) {
    const int ab = (a + 1) % 3, ac = (a + 2) % 3;  // e_ab x e_ac = e_a
    for (int side = 0; side < 2; ++side) {
      const int64_t fixed = side == 0 ? 0 : n[a] - 1;
      auto at = [&](int64_t u, int64_t v) {
        int64_t ijk[3];
        ijk[a] = fixed;
        ijk[ab] = u;
        ijk[ac] = v;
        return vertex(ijk[0], ijk[1], ijk[2]);
      };
      for (int64_t u = 0; u + 1 < n[ab]; ++u) {
        for (int64_t v = 0; v + 1 < n[ac]; ++v) {
          const int q0 = at(u, v), q1 = at(u + 1, v), q2 = at(u + 1, v + 1), q3 = at(u, v + 1);
          if (side == 1) {
            b.Quad(q0, q1, q2, q3);
          } else {
            b.Quad(q0, q3, q2, q1);
          }
        }
      }
    }
  }
}

// The cylinder of radius r0 and half height L (Y axis) rounded by T, as a surface of
// revolution: its profile from the bottom pole to the top pole, `around` segments a turn.
void RoundedCylinderMesh(double r0, double L, double T, int n_arc, int around, double e_flat,
                         DisplayMesh* mesh) {
  struct ProfilePoint {
    double origin_rho, origin_y, dir_rho, dir_y;
  };
  std::vector<ProfilePoint> prof;  // without the poles
  const int n_cap = r0 > 0 ? std::max(1, static_cast<int>(std::ceil(r0 / e_flat - 1e-9))) : 0;
  const int n_side = L > 0 ? std::max(1, static_cast<int>(std::ceil(2 * L / e_flat - 1e-9))) : 0;
  for (int j = 1; j < n_cap; ++j) prof.push_back({r0 * j / n_cap, -L, 0, -1});
  for (int j = r0 > 0 ? 0 : 1; j <= n_arc; ++j) {
    const double phi = -kPi / 2 + kPi / 2 * j / n_arc;
    const bool flat = j == 0, side = j == n_arc;  // exact ends
    prof.push_back({r0, -L, flat ? 0.0 : side ? 1.0 : std::cos(phi),
                    flat ? -1.0 : side ? 0.0 : std::sin(phi)});
  }
  for (int j = 1; j < n_side; ++j) prof.push_back({r0, -L + 2 * L * j / n_side, 1, 0});
  for (int j = L > 0 ? 0 : 1; j <= (r0 > 0 ? n_arc : n_arc - 1); ++j) {
    const double phi = kPi / 2 * j / n_arc;
    const bool side = j == 0, flat = j == n_arc;  // exact ends
    prof.push_back({r0, L, flat ? 0.0 : side ? 1.0 : std::cos(phi),
                    flat ? 1.0 : side ? 0.0 : std::sin(phi)});
  }
  for (int j = n_cap - 1; j >= 1; --j) prof.push_back({r0 * j / n_cap, L, 0, 1});

  MeshBuilder b{mesh};
  const int bottom = b.Add(Vec3(0, -L, 0), Vec3(0, -1, 0), T);
  const int rings = static_cast<int>(prof.size());
  std::vector<double> cs(around), sn(around);
  for (int m = 0; m < around; ++m) {
    const double th = 2 * kPi * m / around;
    cs[m] = std::cos(th);
    sn[m] = std::sin(th);
  }
  for (const ProfilePoint& q : prof) {
    for (int m = 0; m < around; ++m) {
      // theta runs from +X towards -Z, so that with the profile going up the quads are CCW
      // seen from outside.
      const Vec3 radial(cs[m], 0, -sn[m]);
      const Vec3 origin = q.origin_rho * radial + Vec3(0, q.origin_y, 0);
      Vec3 dir = q.dir_rho * radial + Vec3(0, q.dir_y, 0);
      dir.normalize();
      b.Add(origin, dir, T);
    }
  }
  const int top = b.Add(Vec3(0, L, 0), Vec3(0, 1, 0), T);
  auto ring = [&](int k, int m) { return 1 + k * around + (m % around); };
  for (int m = 0; m < around; ++m) mesh->rest.triangles.push_back({bottom, ring(0, m + 1), ring(0, m)});
  for (int k = 0; k + 1 < rings; ++k) {
    for (int m = 0; m < around; ++m) {
      // At theta = 0, (k, m) -> (k, m+1) runs along -Z and (k, m) -> (k+1, m) up the
      // profile: (k, m), (k, m+1), (k+1, m+1), (k+1, m) is CCW seen from outside (+X).
      b.Quad(ring(k, m), ring(k, m + 1), ring(k + 1, m + 1), ring(k + 1, m));
    }
  }
  for (int m = 0; m < around; ++m)
    mesh->rest.triangles.push_back({top, ring(rings - 1, m), ring(rings - 1, m + 1)});
}

// ---------------------------------------------------------------------------------------
// Rigid pieces, seen from a's body frame: planes and faces as a body-frame plane; spheres,
// capsules and cylinders through bodyToPiece.

struct LocalPiece {
  const SurfacePiece* src = nullptr;
  Vec3 n{0, 1, 0};               // plane, polygon: body-frame normal
  double offset = 0;             //   and offset
  Mat3 rot = Mat3::Identity();   // curved: pieceFromBody rotation
  Vec3 shift{0, 0, 0};           //   and translation
  Vec3 centre{0, 0, 0};          // polygon: a world ball that holds it (the corners' mean)
  double radius = 0;             //   and its radius
};

LocalPiece MakeLocal(const SurfacePiece& p, const Motion& ma) {
  LocalPiece l;
  l.src = &p;
  if (p.kind == SurfacePiece::Kind::kPlane || p.kind == SurfacePiece::Kind::kPolygon) {
    l.n = ma.rotation.transpose() * p.normal;
    l.offset = p.offset - p.normal.dot(ma.origin);
    if (!p.polygon.empty()) {
      for (const Vec3& c : p.polygon) l.centre += c;
      l.centre /= static_cast<double>(p.polygon.size());
      for (const Vec3& c : p.polygon) l.radius = std::max(l.radius, (c - l.centre).norm());
    }
  } else {
    l.rot = p.rotation.transpose() * ma.rotation;
    l.shift = p.rotation.transpose() * (ma.origin - p.centre);
  }
  return l;
}

// Whether the world point x on the polygon's plane lies inside it (edges included).
bool InsidePolygon(const SurfacePiece& p, const Vec3& x) {
  const size_t m = p.polygon.size();
  if (m < 3) return false;
  for (size_t j = 0; j < m; ++j) {
    const Vec3& a = p.polygon[j];
    const Vec3& b = p.polygon[(j + 1) % m];
    const Vec3 e = b - a;
    if (e.cross(x - a).dot(p.normal) < -1e-12 * e.squaredNorm()) return false;
  }
  return true;
}

// Unsigned distance from the world point x to the convex polygon.
double PolygonDistance(const SurfacePiece& p, const Vec3& x) {
  const double h = p.normal.dot(x) - p.offset;
  const Vec3 foot = x - h * p.normal;
  if (InsidePolygon(p, foot)) return std::abs(h);
  double best = kInf;
  const size_t m = p.polygon.size();
  for (size_t j = 0; j < m; ++j) {
    const Vec3& a = p.polygon[j];
    const Vec3& b = p.polygon[(j + 1) % m];
    const Vec3 e = b - a;
    const double ee = e.squaredNorm();
    const double s = ee > 0 ? std::clamp((x - a).dot(e) / ee, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + s * e - x).squaredNorm());
  }
  return std::sqrt(best);
}

// The line o + t v (piece frame, v unit) against a ball of radius r at c: [t0, t1], or false.
bool BallInterval(const Vec3& o, const Vec3& v, const Vec3& c, double r, double* t0, double* t1) {
  const Vec3 q = o - c;
  const double b = v.dot(q);
  const double disc = b * b - (q.squaredNorm() - r * r);
  if (disc < 0) return false;
  const double sq = std::sqrt(disc);
  *t0 = -b - sq;
  *t1 = -b + sq;
  return true;
}

// The line against the cylinder of radius r and half height h about the piece's Y axis.
bool CylinderInterval(const Vec3& o, const Vec3& v, double r, double h, double* t0, double* t1) {
  double lo = -kInf, hi = kInf;
  const double a = v.x() * v.x() + v.z() * v.z();
  const double c = o.x() * o.x() + o.z() * o.z() - r * r;
  if (a < 1e-300) {
    if (c > 0) return false;
  } else {
    const double b = o.x() * v.x() + o.z() * v.z();
    const double disc = b * b - a * c;
    if (disc < 0) return false;
    const double sq = std::sqrt(disc);
    lo = (-b - sq) / a;
    hi = (-b + sq) / a;
  }
  if (std::abs(v.y()) < 1e-300) {
    if (std::abs(o.y()) > h) return false;
  } else {
    double s0 = (-h - o.y()) / v.y(), s1 = (h - o.y()) / v.y();
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
  }
  if (lo > hi) return false;
  *t0 = lo;
  *t1 = hi;
  return true;
}

// The first t in [0, t_max) where the body-frame ray o + t u enters the piece's solid (a
// polygon: crosses the face from its front), or t_max.
double Entry(const LocalPiece& l, const Motion& ma, const Vec3& o, const Vec3& u, double t_max) {
  const SurfacePiece& p = *l.src;
  switch (p.kind) {
    case SurfacePiece::Kind::kPlane: {
      const double s0 = l.n.dot(o) - l.offset;
      if (s0 <= 0) return 0;
      const double un = l.n.dot(u);
      if (un >= 0) return t_max;
      const double t = -s0 / un;
      return t < t_max ? t : t_max;
    }
    case SurfacePiece::Kind::kPolygon: {
      const double s0 = l.n.dot(o) - l.offset;
      if (s0 < 0) return t_max;
      const double un = l.n.dot(u);
      if (un >= 0) return t_max;
      const double t = -s0 / un;
      if (!(t < t_max)) return t_max;
      const Vec3 x = ma.ToWorld(o + t * u);
      if ((x - l.centre).squaredNorm() > l.radius * l.radius * (1 + 1e-9)) return t_max;
      return InsidePolygon(p, x) ? t : t_max;
    }
    default: break;
  }
  const Vec3 op = l.rot * o + l.shift;
  const Vec3 up = l.rot * u;
  double t0 = 0, t1 = 0;
  bool hit = false;
  if (p.kind == SurfacePiece::Kind::kSphere) {
    hit = BallInterval(op, up, Vec3::Zero(), p.radius, &t0, &t1);
  } else if (p.kind == SurfacePiece::Kind::kCylinder) {
    hit = CylinderInterval(op, up, p.radius, p.half_length, &t0, &t1);
  } else {  // capsule: the union of its two end balls and its cylinder
    t0 = kInf;
    t1 = -kInf;
    double a0, a1;
    if (BallInterval(op, up, Vec3(0, p.half_length, 0), p.radius, &a0, &a1)) {
      t0 = std::min(t0, a0), t1 = std::max(t1, a1);
    }
    if (BallInterval(op, up, Vec3(0, -p.half_length, 0), p.radius, &a0, &a1)) {
      t0 = std::min(t0, a0), t1 = std::max(t1, a1);
    }
    if (CylinderInterval(op, up, p.radius, p.half_length, &a0, &a1)) {
      t0 = std::min(t0, a0), t1 = std::max(t1, a1);
    }
    hit = t0 <= t1;
  }
  if (!hit || t1 < 0) return t_max;
  const double t = std::max(t0, 0.0);
  return t < t_max ? t : t_max;
}

// The distance from the body-frame point x outside the piece's solid (signed for planes and
// curved pieces: negative inside; unsigned to a polygon face). Values >= cutoff may be
// returned as cutoff.
double Distance(const LocalPiece& l, const Motion& ma, const Vec3& x, double cutoff) {
  const SurfacePiece& p = *l.src;
  switch (p.kind) {
    case SurfacePiece::Kind::kPlane:
      return l.n.dot(x) - l.offset;
    case SurfacePiece::Kind::kPolygon: {
      if (std::abs(l.n.dot(x) - l.offset) >= cutoff) return cutoff;
      const Vec3 w = ma.ToWorld(x);
      if ((w - l.centre).norm() - l.radius >= cutoff) return cutoff;
      return PolygonDistance(p, w);
    }
    default: break;
  }
  const Vec3 q = l.rot * x + l.shift;
  switch (p.kind) {
    case SurfacePiece::Kind::kSphere:
      return q.norm() - p.radius;
    case SurfacePiece::Kind::kCapsule:
      return (q - Vec3(0, std::clamp(q.y(), -p.half_length, p.half_length), 0)).norm() - p.radius;
    case SurfacePiece::Kind::kCylinder: {
      const double dr = std::hypot(q.x(), q.z()) - p.radius;
      const double dy = std::abs(q.y()) - p.half_length;
      return std::min(std::max(dr, dy), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dy, 0.0));
    }
    default: break;
  }
  return cutoff;
}

// ---------------------------------------------------------------------------------------
// The scratch each vertex carries through DeformMesh in out->vertices[i]:
//   x: the smallest t of its projections (inf: none), y: the sum of its bulges,
//   z: the current rigid partner's distance (bulge pass).

void RigidPartner(const DisplayMesh& mesh, const Flesh& flesh, const Motion& ma,
                  const std::vector<SurfacePiece>& pieces, const BulgeOptions& options,
                  double rest_radius, std::vector<Vec3>* scratch) {
  const double T = flesh.thickness;
  const size_t n = mesh.rest.vertices.size();
  const double bound = BoundingRadius(flesh);
  std::vector<Vec3>& s = *scratch;
  // Projections, and the indentation: from the core's nearest distance where it is cheap
  // (planes; ball cores), else from the deepest projected vertex.
  double t_min = T;
  double exact = 0;
  for (const SurfacePiece& piece : pieces) {
    const LocalPiece l = MakeLocal(piece, ma);
    const double from_origin = Distance(l, ma, Vec3::Zero(), kInf);
    if (piece.kind == SurfacePiece::Kind::kPlane) {
      exact = std::max(exact, T - (CoreSupportMin(flesh.core, l.n) - l.offset));
    } else if (flesh.core.kind == Core::Kind::kBall) {
      exact = std::max(exact, T - (from_origin - flesh.core.radius));
    }
    if (from_origin > bound) continue;  // no ray reaches it
    for (size_t i = 0; i < n; ++i) {
      const double t = Entry(l, ma, mesh.ray_origin[i], mesh.ray_dir[i], T);
      if (t < T) {
        s[i].x() = std::min(s[i].x(), t);
        t_min = std::min(t_min, t);
      }
    }
  }
  const double d = std::min(T, std::max(T - t_min, exact));
  const BulgeShape b = ResolveBulge(options, d, rest_radius);
  if (!(b.amplitude > 0 && b.width > 0)) return;
  for (size_t i = 0; i < n; ++i) s[i].z() = kInf;
  for (const SurfacePiece& piece : pieces) {
    const LocalPiece l = MakeLocal(piece, ma);
    if (Distance(l, ma, Vec3::Zero(), kInf) > bound + b.width) continue;
    for (size_t i = 0; i < n; ++i) {
      if (s[i].x() < kInf) continue;  // on S: no bulge
      s[i].z() = std::min(s[i].z(), Distance(l, ma, mesh.rest.vertices[i], b.width));
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (s[i].x() < kInf || !(s[i].z() < b.width)) continue;
    s[i].y() += Bulge(std::max(0.0, s[i].z()), b.width, b.amplitude, 1);
  }
}

void DeformablePartner(const DisplayMesh& mesh, const Flesh& fa, const Motion& ma,
                       const Flesh& fb, const Motion& mb, const BulgeOptions& options,
                       double rest_radius, std::vector<Vec3>* scratch) {
  const double Ta = fa.thickness, Tb = fb.thickness;
  if ((ma.origin - mb.origin).norm() >= BoundingRadius(fa) + BoundingRadius(fb)) return;
  const bool stiff = fa.stiffness > 0 && fb.stiffness > 0;
  const double ka = stiff ? fa.stiffness : 1, kb = stiff ? fb.stiffness : 1;
  const Mat3 rot = mb.rotation.transpose() * ma.rotation;  // bFromA
  const Vec3 shift = mb.rotation.transpose() * (ma.origin - mb.origin);
  const size_t n = mesh.rest.vertices.size();
  std::vector<Vec3>& s = *scratch;
  double t_min = Ta;
  // g(t) = k_a delta_a - k_b delta_b along the ray: k_a (T_a - t) - k_b delta_b(P(t)).
  for (size_t i = 0; i < n; ++i) {
    const Vec3 vb = rot * mesh.rest.vertices[i] + shift;
    const double db_rest = Tb - CoreDistance(fb.core, vb);
    if (!(db_rest > 0)) continue;  // the rest vertex is outside b
    const Vec3 ob = rot * mesh.ray_origin[i] + shift;
    const Vec3 ub = rot * mesh.ray_dir[i];
    auto eval = [&](double t, double* g, double* dg) {
      const Vec3 p = ob + t * ub;
      const Vec3 q = p - CoreNearest(fb.core, p);
      const double dist = q.norm();
      *g = ka * (Ta - t) - kb * (Tb - dist);
      *dg = -ka + (dist > 0 ? kb * q.dot(ub) / dist : 0.0);
    };
    double lo = 0, hi = Ta, glo, ghi = -kb * db_rest, dg;
    eval(0, &glo, &dg);
    double t = 0;
    if (glo > 0) {
      t = lo + glo / (glo - ghi) * (hi - lo);
      for (int it = 0; it < 100; ++it) {
        double g;
        eval(t, &g, &dg);
        if (std::abs(g) <= 1e-14 * ka) break;
        if (g > 0) {
          lo = t;
        } else {
          hi = t;
        }
        if (hi - lo <= 1e-15 * Ta) break;
        const double tn = dg < 0 ? t - g / dg : -1;
        t = (tn > lo && tn < hi) ? tn : 0.5 * (lo + hi);
      }
    }
    s[i].x() = std::min(s[i].x(), t);
    t_min = std::min(t_min, t);
  }
  double d = Ta - t_min;
  if (fa.core.kind == Core::Kind::kBall && fb.core.kind == Core::Kind::kBall) {
    // The deepest point of S is on the line of centres: k_a (R_a - u) = k_b (R_b - (D - u)).
    const double Ra = fa.core.radius + Ta, Rb = fb.core.radius + Tb;
    const double D = (ma.origin - mb.origin).norm();
    if (D < Ra + Rb) d = std::max(d, Ra - (ka * Ra - kb * Rb + kb * D) / (ka + kb));
  }
  d = std::min(d, Ta);
  const BulgeShape b = ResolveBulge(options, d, rest_radius);
  if (!(b.amplitude > 0 && b.width > 0)) return;
  for (size_t i = 0; i < n; ++i) {
    if (s[i].x() < kInf) continue;
    const double r = CoreDistance(fb.core, rot * mesh.rest.vertices[i] + shift) - Tb;
    if (r < b.width) s[i].y() += Bulge(std::max(0.0, r), b.width, b.amplitude, 1);
  }
}

}  // namespace

double RestRadius(const Flesh& f) {
  const Core& c = f.core;
  switch (c.kind) {
    case Core::Kind::kBall:
    case Core::Kind::kCapsule:
      return c.radius + f.thickness;
    case Core::Kind::kBox:
      return c.half_size.minCoeff() + f.thickness;
    case Core::Kind::kCylinder:
      return std::min(c.radius, c.half_length) + f.thickness;
  }
  return f.thickness;
}

BulgeShape ResolveBulge(const BulgeOptions& o, double d, double R) {
  BulgeShape b;
  if (!(d > 0) || (o.ratio && *o.ratio == 0)) return b;
  const double w = o.width ? *o.width : 2 * d;
  if (!(w > 0)) return b;
  double M;
  if (o.ratio) {
    M = *o.ratio * d;
  } else {
    M = 2 * (d * d * (3 * R - d) / (6 * R) - w * w / 48) / w;
  }
  const double lo = w / 6, hi = w / 3 * (1 - kBulgeFoldMargin);
  if (!(M >= lo)) {
    M = lo;
    b.clamped = true;
  } else if (!(M <= hi)) {
    M = hi;
    b.clamped = true;
  }
  b.width = w;
  b.amplitude = M;
  return b;
}

DisplayMesh MakeDisplayMesh(const Flesh& flesh, int detail) {
  detail = std::clamp(detail, kMinDisplayDetail, kMaxDisplayDetail);
  const int around = 2 * detail;          // segments a full turn
  const int n_arc45 = around / 8;         // segments per 45 degrees of rounding
  const Core& c = flesh.core;
  const double T = flesh.thickness;
  // The flat parts' edges: about 2 pi max(rounding, largest half size) / around. The rounded
  // edges keep n_arc45 segments per 45 degrees, but none shorter than a third of a flat edge
  // (a thin rounding on a big box needs no more), and at least kMinArcSegments.
  constexpr int kMinArcSegments = 4;
  auto arcs = [&](double rho, double e_flat) {
    const int fine = static_cast<int>(std::ceil(kPi / 4 * rho / (e_flat / 3) - 1e-9));
    return std::max(kMinArcSegments, std::min(n_arc45, fine));
  };
  DisplayMesh mesh;
  switch (c.kind) {
    case Core::Kind::kBall:
      RoundedBoxMesh(Vec3::Zero(), c.radius, T, n_arc45, kInf, &mesh);
      break;
    case Core::Kind::kCapsule: {
      const double rho = c.radius + T;
      const double e = 2 * kPi * std::max(rho, c.half_length) / around;
      RoundedBoxMesh(Vec3(0, c.half_length, 0), c.radius, T, arcs(rho, e), e, &mesh);
      break;
    }
    case Core::Kind::kBox: {
      const double e = 2 * kPi * std::max(T, c.half_size.maxCoeff()) / around;
      RoundedBoxMesh(c.half_size, 0, T, arcs(T, e), e, &mesh);
      break;
    }
    case Core::Kind::kCylinder: {
      const double e = 2 * kPi * std::max({T, c.radius, c.half_length}) / around;
      RoundedCylinderMesh(c.radius, c.half_length, T, 2 * arcs(T, e), around, e, &mesh);
      break;
    }
  }
  return mesh;
}

void DeformMesh(const DisplayMesh& mesh, const Flesh& flesh, const Motion& ma,
                const std::vector<Partner>& partners, const BulgeOptions& bulge, TriMesh* out) {
  const size_t n = mesh.rest.vertices.size();
  out->triangles = mesh.rest.triangles;
  out->vertices.resize(n);
  std::vector<Vec3>& s = out->vertices;
  for (size_t i = 0; i < n; ++i) s[i] = Vec3(kInf, 0, 0);
  const double R = RestRadius(flesh);
  for (const Partner& p : partners) {
    if (p.flesh) {
      DeformablePartner(mesh, flesh, ma, *p.flesh, p.motion, bulge, R, &s);
    } else if (p.pieces) {
      RigidPartner(mesh, flesh, ma, *p.pieces, bulge, R, &s);
    }
  }
  const double T = flesh.thickness;
  for (size_t i = 0; i < n; ++i) {
    const double t = s[i].x(), h = s[i].y();
    if (t < T) {
      s[i] = mesh.ray_origin[i] + t * mesh.ray_dir[i];
    } else if (h != 0) {
      s[i] = mesh.ray_origin[i] + (T + h) * mesh.ray_dir[i];
    } else {
      s[i] = mesh.rest.vertices[i];
    }
  }
}

}  // namespace guidesim::deform
