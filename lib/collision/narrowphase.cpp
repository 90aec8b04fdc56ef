// Own narrowphase: analytic sphere/capsule routines, SAT for boxes, hulls and triangles, the
// analytic half-space, and the manifold builder (support features clipped against each
// other, Sutherland-Hodgman, as in Box2D / ODE / Jolt). FCL (fcl_bridge.cpp) only supplies
// the closest points (or deepest penetration) for pairs that have no routine here (capsule or
// cylinder vs boxes and hulls, cylinder vs cylinder or triangle), for polytopes too big for
// SAT (kMaxSatWork), and when clipping leaves no point; a table by shape kind (kPairTable)
// picks the routine.
#include "collision/narrowphase.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace guidesim::collision {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// |axis . d| above this: a cylinder's cap (or a face) faces d; below kSideSin: the side of a
// capsule or cylinder lies along d.
constexpr double kCapCos = 0.9998;  // about 1.1 degrees
constexpr double kSideSin = 0.02;   // about 1.1 degrees
// FCL normals within this of a polytope face normal are snapped to it.
constexpr double kSnapCos = 0.9995;  // about 1.8 degrees
constexpr int kCylinderRim = 8;      // rim points per cap

int Rank(GeomKind k) {
  switch (k) {
    case GeomKind::kSphere: return 0;
    case GeomKind::kCapsule: return 1;
    case GeomKind::kBox: return 2;
    case GeomKind::kHull: return 3;
    case GeomKind::kCylinder: return 4;
    case GeomKind::kTriangle: return 5;
  }
  return 6;
}

ContactPoint Flipped(const ContactPoint& c) { return {-c.normal, c.pb, c.pa, c.sep}; }

// A unit vector perpendicular to unit v.
Vec3 AnyPerpendicular(const Vec3& v) {
  const Vec3 t = std::abs(v.x()) < 0.57 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return v.cross(t).normalized();
}

Vec3 ClosestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 <= 0) return a;
  const double t = std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
  return a + t * ab;
}

// Closest points of segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection 5.1.9).
void ClosestSegmentSegment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2,
                           Vec3* c1, Vec3* c2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  constexpr double kEps = 1e-18;
  if (a <= kEps && e <= kEps) {
    s = t = 0;
  } else if (a <= kEps) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *c1 = p1 + s * d1;
  *c2 = p2 + t * d2;
}

// Closest point of triangle abc to p (Ericson 5.1.5).
Vec3 ClosestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

bool InsideTriangle(const Vec3& p, const Placed& t) {
  const Vec3& n = t.tri_normal;
  for (int i = 0; i < 3; ++i) {
    const Vec3& u = t.tri[i];
    const Vec3& v = t.tri[(i + 1) % 3];
    if ((v - u).cross(p - u).dot(n) < -1e-12) return false;
  }
  return true;
}

// ---- support features ----------------------------------------------------------------

// The feature of s farthest along unit d: 1 point, 2 (a segment) or a polygon (>= 3, a
// convex loop, *face_normal its outward normal). Returns the radius of the rounding shell
// (sphere, capsule) around these core points.
double SupportFeature(const Placed& s, const Vec3& d, std::vector<Vec3>* f, Vec3* face_normal) {
  f->clear();
  switch (s.kind) {
    case GeomKind::kSphere:
      f->push_back(s.p);
      return s.g->radius;
    case GeomKind::kCapsule: {
      const Vec3 ax = s.R.col(1);
      const double ad = ax.dot(d);
      const double h = s.g->half_length;
      if (std::abs(ad) < kSideSin) {
        f->push_back(s.p - h * ax);
        f->push_back(s.p + h * ax);
      } else {
        f->push_back(s.p + (ad > 0 ? h : -h) * ax);
      }
      return s.g->radius;
    }
    case GeomKind::kCylinder: {
      const Vec3 ax = s.R.col(1);
      const double ad = ax.dot(d);
      const double h = s.g->half_length, r = s.g->radius;
      Vec3 radial = d - ad * ax;
      const double rl = radial.norm();
      if (std::abs(ad) > kCapCos) {
        const Vec3 c = s.p + (ad > 0 ? h : -h) * ax;
        const Vec3 u = rl > 1e-9 ? Vec3(radial / rl) : Vec3(s.R.col(0));
        const Vec3 w = ax.cross(u);
        for (int i = 0; i < kCylinderRim; ++i) {
          const double ang = 2 * kPi * i / kCylinderRim;
          f->push_back(c + r * (std::cos(ang) * u + std::sin(ang) * w));
        }
        *face_normal = ad > 0 ? ax : Vec3(-ax);
      } else if (std::abs(ad) < kSideSin) {
        const Vec3 u = radial / rl;
        f->push_back(s.p + r * u - h * ax);
        f->push_back(s.p + r * u + h * ax);
      } else {
        f->push_back(s.p + (ad > 0 ? h : -h) * ax + r * (radial / rl));
      }
      return 0;
    }
    case GeomKind::kBox: {
      int best = 0;
      double bd = -1, sign = 1;
      for (int i = 0; i < 3; ++i) {
        const double v = s.R.col(i).dot(d);
        if (std::abs(v) > bd) {
          bd = std::abs(v);
          best = i;
          sign = v >= 0 ? 1 : -1;
        }
      }
      const int j = (best + 1) % 3, k = (best + 2) % 3;
      const Vec3 c = s.p + sign * s.g->half[best] * s.R.col(best);
      const Vec3 u = s.g->half[j] * s.R.col(j), w = s.g->half[k] * s.R.col(k);
      f->push_back(c + u + w);
      f->push_back(c - u + w);
      f->push_back(c - u - w);
      f->push_back(c + u - w);
      *face_normal = sign * s.R.col(best);
      return 0;
    }
    case GeomKind::kHull: {
      const HullData& h = *s.g->hull;
      const Vec3 dl = s.R.transpose() * d;
      int best = 0;
      double bd = -kInf;
      for (size_t i = 0; i < h.faces.size(); ++i) {
        const double v = h.faces[i].normal.dot(dl);
        if (v > bd) {
          bd = v;
          best = static_cast<int>(i);
        }
      }
      const HullData::Face& face = h.faces[best];
      for (int i = 0; i < face.count; ++i) {
        f->push_back(s.p + s.R * h.vertices[h.face_verts[face.first + i]]);
      }
      *face_normal = s.R * face.normal;
      return 0;
    }
    case GeomKind::kTriangle:
      f->assign(s.tri.begin(), s.tri.end());
      *face_normal = s.tri_normal.dot(d) >= 0 ? s.tri_normal : Vec3(-s.tri_normal);
      return 0;
  }
  return 0;
}

// Clips polygon `in` (closed loop) to the prism over convex loop `ref` along direction n.
void ClipPolygon(const std::vector<Vec3>& ref, const Vec3& n, const std::vector<Vec3>& in,
                 std::vector<Vec3>* out, std::vector<Vec3>* tmp) {
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : ref) centroid += q;
  centroid /= static_cast<double>(ref.size());
  *out = in;
  const size_t m = ref.size();
  for (size_t i = 0; i < m && !out->empty(); ++i) {
    const Vec3& q0 = ref[i];
    const Vec3& q1 = ref[(i + 1) % m];
    Vec3 sn = n.cross(q1 - q0);
    if (sn.dot(centroid - q0) < 0) sn = -sn;
    const double tol = 1e-9 * sn.norm();
    tmp->clear();
    const size_t k = out->size();
    for (size_t j = 0; j < k; ++j) {
      const Vec3& a = (*out)[j];
      const Vec3& b = (*out)[(j + 1) % k];
      const double da = sn.dot(a - q0), db = sn.dot(b - q0);
      const bool ina = da >= -tol, inb = db >= -tol;
      if (ina) tmp->push_back(a);
      if (ina != inb && k > 1) {
        const double t = da / (da - db);
        tmp->push_back(a + t * (b - a));
      }
    }
    std::swap(*out, *tmp);
  }
}

// Clips segment [a, b] to the prism over convex loop `ref` along n; false when nothing is left.
bool ClipSegment(const std::vector<Vec3>& ref, const Vec3& n, Vec3* a, Vec3* b) {
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& q : ref) centroid += q;
  centroid /= static_cast<double>(ref.size());
  double t0 = 0, t1 = 1;
  const Vec3 pa = *a, d = *b - *a;
  const size_t m = ref.size();
  for (size_t i = 0; i < m; ++i) {
    const Vec3& q0 = ref[i];
    const Vec3& q1 = ref[(i + 1) % m];
    Vec3 sn = n.cross(q1 - q0);
    if (sn.dot(centroid - q0) < 0) sn = -sn;
    const double da = sn.dot(pa - q0), dd = sn.dot(d);
    const double tol = 1e-9 * sn.norm();
    if (std::abs(dd) < 1e-300) {
      if (da < -tol) return false;
      continue;
    }
    const double t = -da / dd;  // where the segment crosses the plane
    if (dd > 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1 + 1e-12) return false;
  }
  *a = pa + t0 * d;
  *b = pa + t1 * d;
  return true;
}

// Manifold of a pair with contact normal primary.normal (a to b). ref: which face is the
// reference when both features are faces: 0 a's, 1 b's, -1 the one better aligned with the
// normal. snap: move the normal onto a face normal within kSnapCos (normals from GJK/EPA).
// have_primary: `primary` is a valid fallback contact.
void BuildManifold(const Placed& a, const Placed& b, const ContactPoint& primary,
                   bool have_primary, double margin, int ref, bool snap, Scratch* s,
                   std::vector<ContactPoint>* out) {
  Vec3 n = primary.normal;
  Vec3 na{0, 0, 0}, nb{0, 0, 0};
  const double ra = SupportFeature(a, n, &s->fa, &na);
  const double rb = SupportFeature(b, -n, &s->fb, &nb);
  const size_t ka = s->fa.size(), kb = s->fb.size();
  const size_t start = out->size();
  auto emit_primary = [&] {
    if (have_primary && primary.sep <= margin) out->push_back(primary);
  };
  if ((ka == 1 && kb == 1) || (!snap && (ka == 1 || kb == 1))) {
    emit_primary();
    return;
  }
  if (snap) {
    double best = kSnapCos;
    int which = -1;
    if (ka >= 3 && na.dot(n) > best) {
      best = na.dot(n);
      which = 0;
    }
    if (kb >= 3 && -nb.dot(n) > best) {
      which = 1;
    }
    if (which == 0) n = na;
    if (which == 1) n = -nb;
    // A point against a face only when the normal is the face's (else: the primary).
    if ((ka == 1 || kb == 1) && (which < 0 || (which == 0) != (ka >= 3))) {
      emit_primary();
      return;
    }
  }
  auto add = [&](const Vec3& ca, const Vec3& cb) {
    // ca, cb: core points of a and b paired along n.
    const Vec3 pa = ca + ra * n, pb = cb - rb * n;
    const double sep = (pb - pa).dot(n);
    if (sep <= margin) out->push_back({n, pa, pb, sep});
  };
  if (ka >= 3 && kb >= 3) {
    if (ref < 0) ref = na.dot(n) >= -nb.dot(n) - 1e-9 ? 0 : 1;
    const std::vector<Vec3>& rf = ref == 0 ? s->fa : s->fb;
    const std::vector<Vec3>& inc = ref == 0 ? s->fb : s->fa;
    const Vec3 nr = ref == 0 ? na : nb;
    ClipPolygon(rf, n, inc, &s->clip0, &s->clip1);
    const double den = n.dot(nr);
    if (std::abs(den) > 1e-9) {
      for (const Vec3& p : s->clip0) {
        const double t = (p - rf[0]).dot(nr) / den;  // along n from the reference plane
        if (ref == 0) {
          add(p - t * n, p);
        } else {
          add(p, p - t * n);
        }
      }
    }
  } else if (ka >= 3 || kb >= 3) {
    // A face and a segment (or a point): clip it to the face.
    const bool face_a = ka >= 3;
    const std::vector<Vec3>& rf = face_a ? s->fa : s->fb;
    const std::vector<Vec3>& sg = face_a ? s->fb : s->fa;
    const Vec3 nr = face_a ? na : nb;
    Vec3 p0 = sg[0], p1 = sg.size() > 1 ? sg[1] : sg[0];
    const double den = n.dot(nr);
    if (std::abs(den) > 1e-9 && ClipSegment(rf, n, &p0, &p1)) {
      const Vec3 ends[2] = {p0, p1};
      const int count = (p1 - p0).squaredNorm() > 1e-18 ? 2 : 1;
      for (int i = 0; i < count; ++i) {
        const Vec3& p = ends[i];
        const double t = (p - rf[0]).dot(nr) / den;
        if (face_a) {
          add(p - t * n, p);
        } else {
          add(p, p - t * n);
        }
      }
    }
  } else {
    // Two segments: two points when parallel, else the primary (closest points).
    const Vec3 a0 = s->fa[0], a1 = s->fa[1];
    Vec3 b0 = s->fb[0], b1 = s->fb[1];
    const Vec3 ua = (a1 - a0).normalized(), ub = (b1 - b0).normalized();
    if (std::abs(ua.dot(ub)) > kCapCos) {
      // Clip b's segment to the slab of a's.
      const double la = (a1 - a0).norm();
      double t0 = 0, t1 = 1;
      const double s0 = (b0 - a0).dot(ua), s1 = (b1 - a0).dot(ua);
      const double ds = s1 - s0;
      if (std::abs(ds) > 1e-15) {
        const double ta = (0 - s0) / ds, tb = (la - s0) / ds;
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
      }
      if (t0 <= t1) {
        const Vec3 e0 = b0 + t0 * (b1 - b0), e1 = b0 + t1 * (b1 - b0);
        add(ClosestOnSegment(e0, a0, a1), e0);
        if ((e1 - e0).squaredNorm() > 1e-18) add(ClosestOnSegment(e1, a0, a1), e1);
      }
    }
  }
  if (out->size() == start) emit_primary();
}

// ---- sphere pairs (a is the sphere) ---------------------------------------------------

bool SpherePoint(const Vec3& c, double r, const Vec3& q, const Vec3& fallback_n, double rq,
                 double margin, ContactPoint* out) {
  // Sphere (c, r) against a point q rounded by rq; normal from the sphere to q.
  Vec3 d = q - c;
  const double len = d.norm();
  const Vec3 n = len > 1e-12 ? Vec3(d / len) : fallback_n;
  const double sep = len - r - rq;
  if (sep > margin) return false;
  *out = {n, c + r * n, q - rq * n, sep};
  return true;
}

void SphereBox(const Placed& a, const Placed& b, double margin, std::vector<ContactPoint>* out) {
  const double r = a.g->radius;
  const Vec3 q = b.R.transpose() * (a.p - b.p);
  const Vec3& h = b.g->half;
  const Vec3 cl = q.cwiseMax(-h).cwiseMin(h);
  if (cl != q) {
    ContactPoint c;
    const Vec3 qw = b.p + b.R * cl;
    if (SpherePoint(a.p, r, qw, Vec3(0, -1, 0), 0, margin, &c)) out->push_back(c);
    return;
  }
  // Centre inside: leave through the nearest face.
  int axis = 0;
  double best = kInf, sign = 1;
  for (int i = 0; i < 3; ++i) {
    const double dp = h[i] - q[i], dm = h[i] + q[i];
    if (dp < best) { best = dp; axis = i; sign = 1; }
    if (dm < best) { best = dm; axis = i; sign = -1; }
  }
  const Vec3 o = sign * b.R.col(axis);  // out of the box
  const Vec3 n = -o;
  const Vec3 pb = a.p + best * o;
  const Vec3 pa = a.p + r * n;
  out->push_back({n, pa, pb, (pb - pa).dot(n)});
}

void SphereCylinder(const Placed& a, const Placed& b, double margin,
                    std::vector<ContactPoint>* out) {
  const double rs = a.g->radius, r = b.g->radius, h = b.g->half_length;
  const Vec3 q = b.R.transpose() * (a.p - b.p);
  const double rad = std::hypot(q.x(), q.z());
  if (std::abs(q.y()) <= h && rad <= r) {
    Vec3 o;
    double depth;
    const double dt = h - q.y(), db = h + q.y(), ds = r - rad;
    if (ds < dt && ds < db) {
      o = rad > 1e-12 ? Vec3(q.x() / rad, 0, q.z() / rad) : Vec3(1, 0, 0);
      depth = ds;
    } else if (dt <= db) {
      o = Vec3(0, 1, 0);
      depth = dt;
    } else {
      o = Vec3(0, -1, 0);
      depth = db;
    }
    const Vec3 ow = b.R * o, n = -ow;
    const Vec3 pb = a.p + depth * ow, pa = a.p + rs * n;
    out->push_back({n, pa, pb, (pb - pa).dot(n)});
    return;
  }
  Vec3 cl = q;
  cl.y() = std::clamp(q.y(), -h, h);
  if (rad > r) {
    cl.x() = q.x() * r / rad;
    cl.z() = q.z() * r / rad;
  }
  ContactPoint c;
  if (SpherePoint(a.p, rs, b.p + b.R * cl, Vec3(0, -1, 0), 0, margin, &c)) out->push_back(c);
}

void SphereHull(const Placed& a, const Placed& b, double margin, std::vector<ContactPoint>* out) {
  const HullData& hull = *b.g->hull;
  const double rs = a.g->radius;
  const Vec3 q = b.R.transpose() * (a.p - b.p);
  int best_face = 0;
  double hmax = -kInf;
  for (size_t i = 0; i < hull.faces.size(); ++i) {
    const double hd = hull.faces[i].normal.dot(q) - hull.faces[i].offset;
    if (hd > hmax) {
      hmax = hd;
      best_face = static_cast<int>(i);
    }
  }
  if (hmax > rs + margin) return;
  if (hmax <= 0) {
    const Vec3 ow = b.R * hull.faces[best_face].normal, n = -ow;
    const Vec3 pb = a.p - hmax * ow, pa = a.p + rs * n;
    out->push_back({n, pa, pb, (pb - pa).dot(n)});
    return;
  }
  double best = kInf;
  Vec3 cp = q;
  for (const HullData::Face& f : hull.faces) {
    if (f.normal.dot(q) - f.offset <= 0) continue;
    const Vec3& v0 = hull.vertices[hull.face_verts[f.first]];
    for (int i = 1; i + 1 < f.count; ++i) {
      const Vec3 c = ClosestOnTriangle(q, v0, hull.vertices[hull.face_verts[f.first + i]],
                                       hull.vertices[hull.face_verts[f.first + i + 1]]);
      const double d2 = (c - q).squaredNorm();
      if (d2 < best) {
        best = d2;
        cp = c;
      }
    }
  }
  ContactPoint c;
  if (SpherePoint(a.p, rs, b.p + b.R * cp, Vec3(0, -1, 0), 0, margin, &c)) out->push_back(c);
}

void SphereTriangle(const Placed& a, const Placed& t, double margin,
                    std::vector<ContactPoint>* out) {
  const double r = a.g->radius;
  const Vec3& nt = t.tri_normal;
  const double h = nt.dot(a.p - t.tri[0]);
  if (h < -r || h > r + margin) return;
  const Vec3 q = ClosestOnTriangle(a.p, t.tri[0], t.tri[1], t.tri[2]);
  if (h >= 0) {
    ContactPoint c;
    if (SpherePoint(a.p, r, q, -nt, 0, margin, &c)) out->push_back(c);
    return;
  }
  // Centre behind the plane: only over the triangle itself, pushed out of the front.
  const Vec3 proj = a.p - h * nt;
  if (!InsideTriangle(proj, t)) return;
  const Vec3 n = -nt;
  out->push_back({n, a.p + r * n, proj, h - r});
}

// ---- capsules ----------------------------------------------------------------------

void CapsuleCapsule(const Placed& a, const Placed& b, double margin, Scratch* s,
                    std::vector<ContactPoint>* out) {
  const Vec3 aa = a.R.col(1) * a.g->half_length, ab = b.R.col(1) * b.g->half_length;
  Vec3 ca, cb;
  ClosestSegmentSegment(a.p - aa, a.p + aa, b.p - ab, b.p + ab, &ca, &cb);
  ContactPoint c;
  Vec3 fallback = AnyPerpendicular(a.R.col(1));
  if (!SpherePoint(ca, a.g->radius, cb, fallback, b.g->radius, margin, &c)) return;
  BuildManifold(a, b, c, true, margin, -1, false, s, out);
}

void CapsuleTriangle(const Placed& a, const Placed& t, double margin, Scratch* s,
                     std::vector<ContactPoint>* out) {
  const double r = a.g->radius;
  const Vec3 ax = a.R.col(1) * a.g->half_length;
  const Vec3 e0 = a.p - ax, e1 = a.p + ax;
  const Vec3& nt = t.tri_normal;
  const double h0 = nt.dot(e0 - t.tri[0]), h1 = nt.dot(e1 - t.tri[0]);
  if (std::max(h0, h1) < -r || std::min(h0, h1) > r + margin) return;
  // Closest points of the core segment and the triangle.
  Vec3 bs = e0, bt = ClosestOnTriangle(e0, t.tri[0], t.tri[1], t.tri[2]);
  double best = (bs - bt).squaredNorm();
  auto consider = [&](const Vec3& ps, const Vec3& pt) {
    const double d2 = (ps - pt).squaredNorm();
    if (d2 < best) {
      best = d2;
      bs = ps;
      bt = pt;
    }
  };
  consider(e1, ClosestOnTriangle(e1, t.tri[0], t.tri[1], t.tri[2]));
  for (int i = 0; i < 3; ++i) {
    Vec3 c1, c2;
    ClosestSegmentSegment(e0, e1, t.tri[i], t.tri[(i + 1) % 3], &c1, &c2);
    consider(c1, c2);
  }
  bool crossing = false;
  if ((h0 < 0) != (h1 < 0)) {
    const Vec3 x = e0 + (h0 / (h0 - h1)) * (e1 - e0);
    if (InsideTriangle(x, t)) crossing = true;
  }
  const double hs = nt.dot(bs - t.tri[0]);
  ContactPoint c;
  const double dist = std::sqrt(best);
  if (!crossing && hs >= 0 && dist > 1e-9) {
    if (dist - r > margin) return;
    const Vec3 n = (bt - bs) / dist;
    c = {n, bs + r * n, bt, dist - r};
  } else {
    // The core reaches the plane: push out of the front face from the deepest end.
    const Vec3 n = -nt;
    const Vec3 e = h0 <= h1 ? e0 : e1;
    const double he = std::min(h0, h1);
    c = {n, e + r * n, e - he * nt, he - r};
    if (!InsideTriangle(e - he * nt, t)) {
      // The deepest end is not over the triangle: use the crossing / closest point.
      const Vec3 pb = crossing ? Vec3(bs - hs * nt) : bt;
      c = {n, bs + r * n, pb, (pb - bs - r * n).dot(n)};
    }
  }
  BuildManifold(a, t, c, true, margin, 1, false, s, out);
}

// ---- SAT ---------------------------------------------------------------------------

// Box-box separating axis test (Gottschalk's OBB test with signed separations): the axis of
// largest separation, face axes preferred within a tolerance. Returns false when farther
// apart than margin.
bool BoxBox(const Placed& a, const Placed& b, double margin, Scratch* s,
            std::vector<ContactPoint>* out) {
  const Vec3& ha = a.g->half;
  const Vec3& hb = b.g->half;
  const Mat3 C = a.R.transpose() * b.R;  // b's axes in a's frame
  Mat3 AC;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) AC(i, j) = std::abs(C(i, j)) + 1e-12;
  }
  const Vec3 dw = b.p - a.p;
  const Vec3 T = a.R.transpose() * dw;  // in a's frame

  double best_face = -kInf;
  int face_axis = -1;  // 0..2 a's faces, 3..5 b's faces
  for (int i = 0; i < 3; ++i) {
    const double rb = hb.dot(AC.row(i));
    const double sep = std::abs(T[i]) - ha[i] - rb;
    if (sep > margin) return false;
    if (sep > best_face + 1e-9) {
      best_face = sep;
      face_axis = i;
    }
  }
  const Vec3 Tb = C.transpose() * T;  // in b's frame
  for (int j = 0; j < 3; ++j) {
    const double ra = ha.dot(AC.col(j));
    const double sep = std::abs(Tb[j]) - ra - hb[j];
    if (sep > margin) return false;
    if (sep > best_face + 1e-6) {
      best_face = sep;
      face_axis = 3 + j;
    }
  }
  double best_edge = -kInf;
  Vec3 edge_axis{0, 0, 0};  // in a's frame, unnormalised
  int ei = -1, ej = -1;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      // L = a_i x b_j in a's frame.
      const Vec3 L(i == 0 ? 0 : (i == 1 ? C(2, j) : -C(1, j)),
                   i == 1 ? 0 : (i == 0 ? -C(2, j) : C(0, j)),
                   i == 2 ? 0 : (i == 0 ? C(1, j) : -C(0, j)));
      const double len = L.norm();
      if (len < 1e-6) continue;  // parallel edges: covered by the face axes
      const double ra = ha[i1] * AC(i2, j) + ha[i2] * AC(i1, j);
      const double rb = hb[j1] * AC(i, j2) + hb[j2] * AC(i, j1);
      const double sep = (std::abs(T.dot(L)) - ra - rb) / len;
      if (sep > margin) return false;
      if (sep > best_edge) {
        best_edge = sep;
        edge_axis = L / len;
        ei = i;
        ej = j;
      }
    }
  }
  constexpr double kEdgeTol = 1e-5;
  if (ei >= 0 && best_edge > best_face + kEdgeTol) {
    // Edge-edge: closest points of the two supporting edges.
    Vec3 n = a.R * edge_axis;
    if (n.dot(dw) < 0) n = -n;
    Vec3 ca = a.p, cb = b.p;
    for (int k = 0; k < 3; ++k) {
      if (k != ei) ca += (a.R.col(k).dot(n) > 0 ? ha[k] : -ha[k]) * a.R.col(k);
      if (k != ej) cb += (b.R.col(k).dot(n) > 0 ? -hb[k] : hb[k]) * b.R.col(k);
    }
    const Vec3 ua = ha[ei] * a.R.col(ei), ub = hb[ej] * b.R.col(ej);
    Vec3 pa, pb;
    ClosestSegmentSegment(ca - ua, ca + ua, cb - ub, cb + ub, &pa, &pb);
    const double sep = (pb - pa).dot(n);
    if (sep <= margin) out->push_back({n, pa, pb, sep});
    return true;
  }
  Vec3 n;
  int ref;
  if (face_axis < 3) {
    n = a.R.col(face_axis);
    ref = 0;
  } else {
    n = b.R.col(face_axis - 3);
    ref = 1;
  }
  if (n.dot(dw) < 0) n = -n;
  ContactPoint primary{n, a.p, b.p, best_face};
  const size_t before = out->size();
  BuildManifold(a, b, primary, false, margin, ref, false, s, out);
  if (out->size() == before) {
    // Nothing survived the clipping (corners passing by within the margin): closest points.
    ContactPoint c;
    if (FclQuery(a, b, margin, &c)) out->push_back(c);
  }
  return out->size() > before;
}

// A polytope (box, hull, triangle) in world coordinates for the generic SAT.
void PolytopeWorld(const Placed& s, std::vector<Vec3>* v, std::vector<Vec3>* nrm,
                   std::vector<Vec3>* edges) {
  v->clear();
  nrm->clear();
  edges->clear();
  if (s.kind == GeomKind::kBox) {
    const Vec3& h = s.g->half;
    for (int i = 0; i < 8; ++i) {
      const Vec3 l((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
      v->push_back(s.p + s.R * l);
    }
    for (int i = 0; i < 3; ++i) {
      nrm->push_back(s.R.col(i));
      edges->push_back(s.R.col(i));
    }
  } else if (s.kind == GeomKind::kHull) {
    const HullData& h = *s.g->hull;
    for (const Vec3& x : h.vertices) v->push_back(s.p + s.R * x);
    for (const HullData::Face& f : h.faces) nrm->push_back(s.R * f.normal);
    for (const Vec3& e : h.edge_dirs) edges->push_back(s.R * e);
  } else {
    v->assign(s.tri.begin(), s.tri.end());
    nrm->push_back(s.tri_normal);
    for (int i = 0; i < 3; ++i) edges->push_back((s.tri[(i + 1) % 3] - s.tri[i]).normalized());
  }
}

void Project(const std::vector<Vec3>& v, const Vec3& L, double* lo, double* hi) {
  double a = kInf, b = -kInf;
  for (const Vec3& x : v) {
    const double d = x.dot(L);
    a = std::min(a, d);
    b = std::max(b, d);
  }
  *lo = a;
  *hi = b;
}

void ViaFcl(const Placed& a, const Placed& b, double margin, Scratch* s,
            std::vector<ContactPoint>* out);

// SAT costs (axes) x (vertices projected on each). Above this, FCL's GJK/EPA plus clipping is
// faster: the hull of the torus asset against one floor triangle took 0.1 ms by SAT.
constexpr size_t kMaxSatWork = 50000;

// SAT for two polytopes (boxes, hulls, triangles; a triangle is one-sided and only ever b).
bool PolytopeSat(const Placed& a, const Placed& b, double margin, Scratch* s,
                 std::vector<ContactPoint>* out) {
  PolytopeWorld(a, &s->poly_a, &s->nrm_a, &s->edg_a);
  PolytopeWorld(b, &s->poly_b, &s->nrm_b, &s->edg_b);
  const size_t axes = s->nrm_a.size() + s->nrm_b.size() + s->edg_a.size() * s->edg_b.size();
  if (axes * (s->poly_a.size() + s->poly_b.size()) > kMaxSatWork) {
    const size_t before = out->size();
    ViaFcl(a, b, margin, s, out);
    return out->size() > before;
  }
  const bool tri = b.kind == GeomKind::kTriangle;
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (const Vec3& x : s->poly_a) ca += x;
  for (const Vec3& x : s->poly_b) cb += x;
  ca /= static_cast<double>(s->poly_a.size());
  cb /= static_cast<double>(s->poly_b.size());
  const Vec3 dw = cb - ca;
  if (tri) {
    double alo, ahi;
    Project(s->poly_a, b.tri_normal, &alo, &ahi);
    if (ahi < b.tri_normal.dot(b.tri[0])) return false;  // wholly behind the triangle
  }

  // Separation along L with the normal (a to b) either way; one_sided: only -L for a
  // triangle's face normal (a is pushed out of the front).
  auto test = [&](const Vec3& L, bool tri_face, Vec3* n) {
    double alo, ahi, blo, bhi;
    Project(s->poly_a, L, &alo, &ahi);
    Project(s->poly_b, L, &blo, &bhi);
    const double pen_plus = ahi - blo;   // normal +L
    const double pen_minus = bhi - alo;  // normal -L
    if (tri_face) {
      *n = -L;
      return -pen_minus;
    }
    if (pen_plus < pen_minus || (pen_plus == pen_minus && L.dot(dw) >= 0)) {
      *n = L;
      return -pen_plus;
    }
    *n = -L;
    return -pen_minus;
  };
  double best_face = -kInf;
  Vec3 face_n{0, 1, 0};
  int ref = 0;
  for (size_t i = 0; i < s->nrm_a.size(); ++i) {
    Vec3 n;
    const double sep = test(s->nrm_a[i], false, &n);
    if (sep > margin) return false;
    if (sep > best_face + 1e-9) {
      best_face = sep;
      face_n = n;
      ref = 0;
    }
  }
  for (size_t i = 0; i < s->nrm_b.size(); ++i) {
    Vec3 n;
    const double sep = test(s->nrm_b[i], tri, &n);
    if (sep > margin) return false;
    if (sep > best_face + 1e-6) {
      best_face = sep;
      face_n = n;
      ref = 1;
    }
  }
  double best_edge = -kInf;
  Vec3 edge_n{0, 1, 0};
  for (const Vec3& ea : s->edg_a) {
    for (const Vec3& eb : s->edg_b) {
      Vec3 L = ea.cross(eb);
      const double len = L.norm();
      if (len < 1e-6) continue;
      L /= len;
      Vec3 n;
      const double sep = test(L, false, &n);
      if (sep > margin) return false;
      if (sep > best_edge) {
        best_edge = sep;
        edge_n = n;
      }
    }
  }
  const bool edge = best_edge > best_face + 1e-5;
  const Vec3 n = edge ? edge_n : face_n;
  const double sep = edge ? best_edge : best_face;
  if (tri && n.dot(b.tri_normal) > 0 && !edge) return false;
  const size_t before = out->size();
  BuildManifold(a, b, {n, ca, cb, sep}, false, margin, edge ? -1 : ref, false, s, out);
  if (out->size() == before) {
    // Nothing survived the clipping (e.g. corners passing by): exact closest points.
    ContactPoint c;
    if (FclQuery(a, b, margin, &c)) out->push_back(c);
  }
  return out->size() > before;
}

void ViaFcl(const Placed& a, const Placed& b, double margin, Scratch* s,
            std::vector<ContactPoint>* out) {
  ContactPoint c;
  if (!FclQuery(a, b, margin, &c)) return;
  if (b.kind == GeomKind::kTriangle) {
    // One-sided: a is pushed out of the triangle's front only.
    if (c.normal.dot(b.tri_normal) > 0) {
      const double h = (a.p - b.tri[0]).dot(b.tri_normal);
      if (h < 0) return;
      c.normal = -b.tri_normal;
    }
  }
  BuildManifold(a, b, c, true, margin, -1, true, s, out);
}

void SphereSphere(const Placed& a, const Placed& b, double margin, Scratch*,
                  std::vector<ContactPoint>* out) {
  ContactPoint c;
  if (SpherePoint(a.p, a.g->radius, b.p, Vec3(0, 1, 0), b.g->radius, margin, &c)) {
    out->push_back(c);
  }
}

void SphereCapsule(const Placed& a, const Placed& b, double margin, Scratch*,
                   std::vector<ContactPoint>* out) {
  ContactPoint c;
  const Vec3 ax = b.R.col(1) * b.g->half_length;
  const Vec3 q = ClosestOnSegment(a.p, b.p - ax, b.p + ax);
  if (SpherePoint(a.p, a.g->radius, q, AnyPerpendicular(b.R.col(1)), b.g->radius, margin, &c)) {
    out->push_back(c);
  }
}

// The routines of the table below, with one signature.
using ConvexFn = void (*)(const Placed& a, const Placed& b, double margin, Scratch* s,
                          std::vector<ContactPoint>* out);

constexpr ConvexFn kSphereBox = [](const Placed& a, const Placed& b, double margin, Scratch*,
                                   std::vector<ContactPoint>* out) {
  SphereBox(a, b, margin, out);
};
constexpr ConvexFn kSphereHull = [](const Placed& a, const Placed& b, double margin, Scratch*,
                                    std::vector<ContactPoint>* out) {
  SphereHull(a, b, margin, out);
};
constexpr ConvexFn kSphereCylinder = [](const Placed& a, const Placed& b, double margin, Scratch*,
                                        std::vector<ContactPoint>* out) {
  SphereCylinder(a, b, margin, out);
};
constexpr ConvexFn kSphereTriangle = [](const Placed& a, const Placed& b, double margin, Scratch*,
                                        std::vector<ContactPoint>* out) {
  SphereTriangle(a, b, margin, out);
};
constexpr ConvexFn kBoxBox = [](const Placed& a, const Placed& b, double margin, Scratch* s,
                                std::vector<ContactPoint>* out) { BoxBox(a, b, margin, s, out); };
constexpr ConvexFn kPolytopeSat = [](const Placed& a, const Placed& b, double margin, Scratch* s,
                                     std::vector<ContactPoint>* out) {
  PolytopeSat(a, b, margin, s, out);
};
// Triangle against triangle: meshes never collide with meshes.
constexpr ConvexFn kNone = [](const Placed&, const Placed&, double, Scratch*,
                              std::vector<ContactPoint>*) {};

// The routine for shapes a and b with Rank(a.kind) <= Rank(b.kind), indexed by
// [Rank(a.kind)][Rank(b.kind)]; the entries below the diagonal are never used (CollideConvex
// swaps the pair).
constexpr int kRanks = 6;
constexpr ConvexFn kPairTable[kRanks][kRanks] = {
    // b: sphere, capsule, box, hull, cylinder, triangle
    /* sphere   */ {SphereSphere, SphereCapsule, kSphereBox, kSphereHull, kSphereCylinder,
                    kSphereTriangle},
    /* capsule  */ {kNone, CapsuleCapsule, ViaFcl, ViaFcl, ViaFcl, CapsuleTriangle},
    /* box      */ {kNone, kNone, kBoxBox, kPolytopeSat, ViaFcl, kPolytopeSat},
    /* hull     */ {kNone, kNone, kNone, kPolytopeSat, ViaFcl, kPolytopeSat},
    /* cylinder */ {kNone, kNone, kNone, kNone, ViaFcl, ViaFcl},
    /* triangle */ {kNone, kNone, kNone, kNone, kNone, kNone},
};

void Ordered(const Placed& a, const Placed& b, double margin, Scratch* s,
             std::vector<ContactPoint>* out) {
  // Rank(a.kind) <= Rank(b.kind).
  kPairTable[Rank(a.kind)][Rank(b.kind)](a, b, margin, s, out);
}

}  // namespace

void CollideConvex(const Placed& a, const Placed& b, double margin, Scratch* s,
                   std::vector<ContactPoint>* out) {
  if (Rank(a.kind) <= Rank(b.kind)) {
    std::vector<ContactPoint>& tmp = s->pts;
    tmp.clear();
    Ordered(a, b, margin, s, &tmp);
    ReduceManifold(&tmp);
    out->insert(out->end(), tmp.begin(), tmp.end());
  } else {
    std::vector<ContactPoint>& tmp = s->pts;
    tmp.clear();
    Ordered(b, a, margin, s, &tmp);
    ReduceManifold(&tmp);
    for (const ContactPoint& c : tmp) out->push_back(Flipped(c));
  }
}

void CollidePlane(const Placed& a, const Vec3& n, double d, double margin,
                  std::vector<ContactPoint>* out) {
  const size_t start = out->size();
  auto add = [&](const Vec3& x, double r) {
    const double sep = n.dot(x) - d - r;
    if (sep > margin) return;
    const Vec3 pa = x - r * n;
    out->push_back({-n, pa, pa - sep * n, sep});
  };
  switch (a.kind) {
    case GeomKind::kSphere:
      add(a.p, a.g->radius);
      break;
    case GeomKind::kCapsule: {
      const Vec3 ax = a.R.col(1) * a.g->half_length;
      add(a.p - ax, a.g->radius);
      add(a.p + ax, a.g->radius);
      break;
    }
    case GeomKind::kBox: {
      const Vec3& h = a.g->half;
      for (int i = 0; i < 8; ++i) {
        const Vec3 l((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
        add(a.p + a.R * l, 0);
      }
      break;
    }
    case GeomKind::kHull:
      for (const Vec3& v : a.g->hull->vertices) add(a.p + a.R * v, 0);
      break;
    case GeomKind::kCylinder: {
      const Vec3 ax = a.R.col(1);
      Vec3 radial = -n - ax.dot(-n) * ax;
      const double rl = radial.norm();
      const Vec3 u = rl > 1e-9 ? Vec3(radial / rl) : Vec3(a.R.col(0));
      const Vec3 w = ax.cross(u);
      const double r = a.g->radius, h = a.g->half_length;
      for (int cap = 0; cap < 2; ++cap) {
        const Vec3 c = a.p + (cap == 0 ? -h : h) * ax;
        for (int i = 0; i < kCylinderRim; ++i) {
          const double ang = 2 * kPi * i / kCylinderRim;
          add(c + r * (std::cos(ang) * u + std::sin(ang) * w), 0);
        }
      }
      break;
    }
    case GeomKind::kTriangle:
      break;
  }
  if (start == 0) {
    ReduceManifold(out);
  } else if (out->size() - start > 4) {
    std::vector<ContactPoint> tmp(out->begin() + static_cast<std::ptrdiff_t>(start), out->end());
    ReduceManifold(&tmp);
    out->resize(start);
    out->insert(out->end(), tmp.begin(), tmp.end());
  }
}

namespace {

// Width of the band of separations above the deepest point in which points count as the
// support a body rests on (unit: m); see ReduceManifold.
constexpr double kSupportBand = 1e-3;

// The next point for a manifold that already holds `chosen` (1 to 3 points), among the
// points `pick` accepts: the one farthest from the first, then the one spanning the largest
// triangle, then the one adding the most area outside it. k when none adds anything.
template <typename Pick>
size_t NextManifoldPoint(const std::vector<ContactPoint>& p, const size_t* chosen, int count,
                         const Pick& pick, double* gain) {
  const size_t k = p.size();
  auto taken = [&](size_t i) {
    for (int c = 0; c < count; ++c) {
      if (chosen[c] == i) return true;
    }
    return false;
  };
  size_t best_i = k;
  double best = 0;
  if (count == 1) {
    best = 1e-18;
    for (size_t i = 0; i < k; ++i) {
      if (taken(i) || !pick(i)) continue;
      const double d = (p[i].pa - p[chosen[0]].pa).squaredNorm();
      if (d > best) best = d, best_i = i;
    }
  } else if (count == 2) {
    best = 1e-24;
    for (size_t i = 0; i < k; ++i) {
      if (taken(i) || !pick(i)) continue;
      const Vec3 c = (p[chosen[1]].pa - p[chosen[0]].pa).cross(p[i].pa - p[chosen[0]].pa);
      if (c.squaredNorm() > best) best = c.squaredNorm(), best_i = i;
    }
  } else if (count == 3) {
    const Vec3 nrm = (p[chosen[1]].pa - p[chosen[0]].pa).cross(p[chosen[2]].pa - p[chosen[0]].pa);
    best = 1e-24;
    for (size_t i = 0; i < k; ++i) {
      if (taken(i) || !pick(i)) continue;
      for (int e = 0; e < 3; ++e) {
        const Vec3& u = p[chosen[e]].pa;
        const Vec3& v = p[chosen[(e + 1) % 3]].pa;
        const Vec3& w = p[chosen[(e + 2) % 3]].pa;
        const double side_w = (v - u).cross(w - u).dot(nrm);
        const double side_q = (v - u).cross(p[i].pa - u).dot(nrm);
        if (side_w * side_q < 0 && std::abs(side_q) > best) best = std::abs(side_q), best_i = i;
      }
    }
  }
  *gain = best;
  return best_i;
}

}  // namespace

// The deepest point first, then the points spanning the largest area. A point of the support
// (within kSupportBand of the deepest) is preferred to a speculative one farther up while it
// spans at least half the distance or area: otherwise a hull resting flat on a plane (the
// torus: a ring of vertices on the plane, the next ring 11 mm up, inside the margin) is held
// by one touching point and three points in the air, and sinks and rocks. Only preferred, not
// chosen first whatever it adds: a box landing slightly tilted on another (three corners
// within the band, the fourth 1.3 mm above it, and a clipped point on an edge within it) was
// held by three corners and the edge point, a triangle, and was spun by the landing (the
// columns of the benchmark pile toppled: issue 23).
void ReduceManifold(std::vector<ContactPoint>* pts) {
  std::vector<ContactPoint>& p = *pts;
  const size_t k = p.size();
  if (k <= 4) return;
  size_t chosen[4];
  int count = 0;
  chosen[0] = 0;
  for (size_t i = 1; i < k; ++i) {
    if (p[i].sep < p[chosen[0]].sep - 1e-12) chosen[0] = i;
  }
  count = 1;
  const double band = p[chosen[0]].sep + kSupportBand;
  auto in_band = [&](size_t i) { return p[i].sep <= band; };
  auto any = [](size_t) { return true; };
  while (count < 4) {
    double gain_any = 0, gain_band = 0;
    const size_t next = NextManifoldPoint(p, chosen, count, any, &gain_any);
    if (next == k) break;
    const size_t support = NextManifoldPoint(p, chosen, count, in_band, &gain_band);
    // The support's point, unless a point outside it spans more than twice the distance or
    // area (the gains are squared for the second and third point, linear for the fourth).
    const double keep = count == 3 ? 0.5 : 0.25;
    chosen[count++] = support != k && gain_band >= keep * gain_any ? support : next;
  }
  ContactPoint out[4];
  for (int c = 0; c < count; ++c) out[c] = p[chosen[c]];
  p.assign(out, out + count);
}

void ConvexAabb(const Placed& a, Vec3* lo, Vec3* hi) {
  Vec3 e{0, 0, 0};
  Vec3 c = a.p;
  switch (a.kind) {
    case GeomKind::kSphere:
      e = Vec3::Constant(a.g->radius);
      break;
    case GeomKind::kCapsule:
      e = a.R.col(1).cwiseAbs() * a.g->half_length + Vec3::Constant(a.g->radius);
      break;
    case GeomKind::kBox:
      e = a.R.cwiseAbs() * a.g->half;
      break;
    case GeomKind::kCylinder: {
      const Vec3 ax = a.R.col(1);
      for (int k = 0; k < 3; ++k) {
        e[k] = std::abs(ax[k]) * a.g->half_length +
               a.g->radius * std::sqrt(std::max(0.0, 1 - ax[k] * ax[k]));
      }
      break;
    }
    case GeomKind::kHull: {
      const HullData& h = *a.g->hull;
      const Vec3 lc = 0.5 * (h.aabb_min + h.aabb_max), le = 0.5 * (h.aabb_max - h.aabb_min);
      c = a.p + a.R * lc;
      e = a.R.cwiseAbs() * le;
      break;
    }
    case GeomKind::kTriangle: {
      *lo = a.tri[0].cwiseMin(a.tri[1]).cwiseMin(a.tri[2]);
      *hi = a.tri[0].cwiseMax(a.tri[1]).cwiseMax(a.tri[2]);
      return;
    }
  }
  *lo = c - e;
  *hi = c + e;
}

bool BuildHull(const TriMesh& mesh, HullData* out) {
  *out = HullData{};
  out->vertices = mesh.vertices;
  if (mesh.vertices.empty()) return false;
  out->aabb_min = out->aabb_max = mesh.vertices[0];
  for (const Vec3& v : mesh.vertices) {
    out->aabb_min = out->aabb_min.cwiseMin(v);
    out->aabb_max = out->aabb_max.cwiseMax(v);
  }
  const double scale = (out->aabb_max - out->aabb_min).norm();
  if (!(scale > 0)) return false;
  struct Group {
    Vec3 n;
    double off;
    std::vector<int> verts;
  };
  std::vector<Group> groups;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3 c = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    const double len = c.norm();
    if (len <= 1e-12 * scale * scale) continue;
    const Vec3 n = c / len;
    const double off = n.dot(a);
    Group* g = nullptr;
    for (Group& x : groups) {
      if (x.n.dot(n) > 1 - 1e-6 && std::abs(x.off - off) < 1e-6 * scale) {
        g = &x;
        break;
      }
    }
    if (g == nullptr) {
      groups.push_back({n, off, {}});
      g = &groups.back();
    }
    for (int i : t) {
      if (std::find(g->verts.begin(), g->verts.end(), i) == g->verts.end()) g->verts.push_back(i);
    }
  }
  if (groups.size() < 4) return false;
  for (const Group& g : groups) {
    // Convex loop of the group's vertices: monotone chain in the face plane, CCW about n.
    const Vec3 u = AnyPerpendicular(g.n), w = g.n.cross(u);
    std::vector<std::pair<std::pair<double, double>, int>> pts;
    for (int i : g.verts) pts.push_back({{mesh.vertices[i].dot(u), mesh.vertices[i].dot(w)}, i});
    std::sort(pts.begin(), pts.end());
    auto cross = [](const auto& o, const auto& a, const auto& b) {
      return (a.first.first - o.first.first) * (b.first.second - o.first.second) -
             (a.first.second - o.first.second) * (b.first.first - o.first.first);
    };
    std::vector<std::pair<std::pair<double, double>, int>> hull(2 * pts.size());
    size_t k = 0;
    const double eps = 1e-12 * scale * scale;
    for (size_t i = 0; i < pts.size(); ++i) {
      while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= eps) --k;
      hull[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
      while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= eps) --k;
      hull[k++] = pts[i - 1];
    }
    if (k > 1) --k;
    if (k < 3) continue;
    HullData::Face f{g.n, g.off, static_cast<int>(out->face_verts.size()), static_cast<int>(k)};
    for (size_t i = 0; i < k; ++i) out->face_verts.push_back(hull[i].second);
    out->faces.push_back(f);
    for (size_t i = 0; i < k; ++i) {
      const Vec3 e = (mesh.vertices[hull[(i + 1) % k].second] - mesh.vertices[hull[i].second]);
      const double el = e.norm();
      if (el <= 1e-9 * scale) continue;
      const Vec3 ed = e / el;
      bool dup = false;
      for (const Vec3& x : out->edge_dirs) {
        if (std::abs(x.dot(ed)) > 1 - 1e-6) {
          dup = true;
          break;
        }
      }
      if (!dup) out->edge_dirs.push_back(ed);
    }
  }
  return out->faces.size() >= 4;
}

}  // namespace guidesim::collision
