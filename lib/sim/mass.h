#pragma once
// Mass properties of bodies from their shape and density or mass.
#include "math/types.h"
#include "scene/model.h"

namespace guidesim {

struct MassProperties {
  double mass = 0;               // (unit: kg)
  Vec3 com{0, 0, 0};             // centre of mass in the shape's (body) frame (unit: m)
  Mat3 inertia = Mat3::Zero();   // inertia tensor about the centre of mass, body axes (kg m^2)
};

// Mass properties of `shape` at `density` (kg/m^3). Planes have none (they are static).
// A mesh with collision: hull weighs as its convex hull (MeshRef::hull: the body behaves as
// its hull); with collision: mesh as its triangles (sim/mesh_mass.h). A mesh whose geometry
// was not loaded has none.
MassProperties ShapeMassProperties(const Shape& shape, double density);

// The body's mass properties: from its shape and density, or scaled to its `mass`.
MassProperties BodyMassProperties(const Body& body);

// Moves an inertia tensor about the centre of mass to a point at offset d from it
// (parallel-axis theorem): I + m (|d|^2 E - d d^T).
Mat3 ParallelAxis(const Mat3& inertia_com, double mass, const Vec3& d);

}  // namespace guidesim
