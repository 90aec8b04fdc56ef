#include "sim/mesh_mass.h"

#include <array>

namespace guidesim {
namespace {

// Eberly's per-axis subexpressions of the triangle integrals.
struct Sub {
  double f1, f2, f3, g0, g1, g2;
};
Sub Subexpressions(double w0, double w1, double w2) {
  Sub s;
  const double t0 = w0 + w1;
  s.f1 = t0 + w2;
  const double t1 = w0 * w0;
  const double t2 = t1 + w1 * t0;
  s.f2 = t2 + w2 * s.f1;
  s.f3 = w0 * t1 + w1 * t2 + w2 * s.f2;
  s.g0 = s.f2 + w0 * (s.f1 + w0);
  s.g1 = s.f2 + w1 * (s.f1 + w1);
  s.g2 = s.f2 + w2 * (s.f1 + w2);
  return s;
}

}  // namespace

MassProperties MeshMassProperties(const TriMesh& mesh, double density) {
  MassProperties p;
  if (mesh.vertices.empty() || mesh.triangles.empty()) return p;
  // Integrate about the centre of the bounding box: small coordinates, little cancellation
  // for a mesh far from its origin.
  Vec3 lo = mesh.vertices.front(), hi = mesh.vertices.front();
  for (const Vec3& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 origin = 0.5 * (lo + hi);
  // 1, x, y, z, x^2, y^2, z^2, xy, yz, zx
  std::array<double, 10> integral{};
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - origin, b = mesh.vertices[t[1]] - origin,
               c = mesh.vertices[t[2]] - origin;
    const Vec3 d = (b - a).cross(c - a);
    const Sub x = Subexpressions(a.x(), b.x(), c.x());
    const Sub y = Subexpressions(a.y(), b.y(), c.y());
    const Sub z = Subexpressions(a.z(), b.z(), c.z());
    integral[0] += d.x() * x.f1;
    integral[1] += d.x() * x.f2;
    integral[2] += d.y() * y.f2;
    integral[3] += d.z() * z.f2;
    integral[4] += d.x() * x.f3;
    integral[5] += d.y() * y.f3;
    integral[6] += d.z() * z.f3;
    integral[7] += d.x() * (a.y() * x.g0 + b.y() * x.g1 + c.y() * x.g2);
    integral[8] += d.y() * (a.z() * y.g0 + b.z() * y.g1 + c.z() * y.g2);
    integral[9] += d.z() * (a.x() * z.g0 + b.x() * z.g1 + c.x() * z.g2);
  }
  constexpr std::array<double, 10> kScale = {1.0 / 6,   1.0 / 24,  1.0 / 24,  1.0 / 24,
                                             1.0 / 60,  1.0 / 60,  1.0 / 60,  1.0 / 120,
                                             1.0 / 120, 1.0 / 120};
  for (size_t i = 0; i < integral.size(); ++i) integral[i] *= kScale[i] * density;

  const double mass = integral[0];
  if (!(mass > 0)) return p;
  const Vec3 com = Vec3(integral[1], integral[2], integral[3]) / mass;  // about `origin`
  // Second moments about the centre of mass (the parallel-axis theorem, backwards).
  const double xx = integral[4] - mass * com.x() * com.x();
  const double yy = integral[5] - mass * com.y() * com.y();
  const double zz = integral[6] - mass * com.z() * com.z();
  const double xy = integral[7] - mass * com.x() * com.y();
  const double yz = integral[8] - mass * com.y() * com.z();
  const double zx = integral[9] - mass * com.z() * com.x();
  p.mass = mass;
  p.com = com + origin;
  p.inertia << yy + zz, -xy, -zx,  //
      -xy, zz + xx, -yz,           //
      -zx, -yz, xx + yy;
  return p;
}

}  // namespace guidesim
