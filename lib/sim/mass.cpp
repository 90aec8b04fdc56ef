#include "sim/mass.h"

#include "sim/mesh_mass.h"

namespace guidesim {

Mat3 ParallelAxis(const Mat3& inertia_com, double mass, const Vec3& d) {
  return inertia_com + mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

MassProperties ShapeMassProperties(const Shape& shape, double density) {
  MassProperties p;
  const double r = shape.radius;
  switch (shape.kind) {
    case ShapeKind::kSphere: {
      p.mass = density * 4.0 / 3.0 * kPi * r * r * r;
      p.inertia = Mat3::Identity() * (0.4 * p.mass * r * r);
      break;
    }
    case ShapeKind::kBox: {
      const Vec3& s = shape.size;
      p.mass = density * s.x() * s.y() * s.z();
      p.inertia = (p.mass / 12.0 *
                   Vec3(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                        s.x() * s.x() + s.y() * s.y()))
                      .asDiagonal();
      break;
    }
    case ShapeKind::kCylinder: {
      const double h = shape.length;
      p.mass = density * kPi * r * r * h;
      const double transverse = p.mass * (3 * r * r + h * h) / 12.0;
      p.inertia = Vec3(transverse, 0.5 * p.mass * r * r, transverse).asDiagonal();
      break;
    }
    case ShapeKind::kCapsule: {
      // A cylinder of length L plus two hemispheres. Each hemisphere's centre of mass is
      // 3r/8 from its flat face; about its own centre its transverse inertia is (83/320) m r^2,
      // which the parallel-axis theorem moves by L/2 + 3r/8 to give m (2/5 r^2 + L^2/4 + 3Lr/8).
      const double L = shape.length;
      const double m_cyl = density * kPi * r * r * L;
      const double m_hemi = density * 2.0 / 3.0 * kPi * r * r * r;
      p.mass = m_cyl + 2 * m_hemi;
      const double axial = 0.5 * m_cyl * r * r + 2 * (0.4 * m_hemi * r * r);
      const double transverse = m_cyl * (3 * r * r + L * L) / 12.0 +
                                2 * m_hemi * (0.4 * r * r + L * L / 4.0 + 3.0 * L * r / 8.0);
      p.inertia = Vec3(transverse, axial, transverse).asDiagonal();
      break;
    }
    case ShapeKind::kCompound: {
      // Sum of the children about the compound's centre of mass (parallel-axis theorem).
      Vec3 weighted{0, 0, 0};
      std::vector<MassProperties> parts;
      for (const ShapeChild& c : shape.children) {
        MassProperties cp = ShapeMassProperties(c.shape, density);
        const Mat3 R = c.rotation.toRotationMatrix();
        cp.com = c.position + R * cp.com;
        cp.inertia = R * cp.inertia * R.transpose();
        p.mass += cp.mass;
        weighted += cp.mass * cp.com;
        parts.push_back(cp);
      }
      if (p.mass > 0) p.com = weighted / p.mass;
      for (const MassProperties& cp : parts) {
        p.inertia += ParallelAxis(cp.inertia, cp.mass, cp.com - p.com);
      }
      break;
    }
    case ShapeKind::kMesh: {
      // collision: hull (the only form a dynamic body may have): the body behaves as its
      // convex hull, so it weighs as its hull too. collision: mesh (static bodies, whose mass
      // is never used): the triangles themselves when they enclose a volume.
      const MeshRef& m = shape.mesh;
      const TriMesh* solid = m.collision == MeshRef::Collision::kHull && m.hull
                                 ? m.hull.get()
                                 : m.triangles.get();
      if (solid) p = MeshMassProperties(*solid, density);
      break;
    }
    case ShapeKind::kPlane:
      break;
  }
  return p;
}

MassProperties BodyMassProperties(const Body& body) {
  MassProperties p = ShapeMassProperties(body.shape, body.density);
  if (body.mass && p.mass > 0) {
    const double k = *body.mass / p.mass;
    p.mass = *body.mass;
    p.inertia *= k;
  }
  return p;
}

}  // namespace guidesim
