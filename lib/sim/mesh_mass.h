#pragma once
// Mass properties of closed triangle meshes by the divergence theorem.
#include "math/trimesh.h"
#include "sim/mass.h"

namespace guidesim {

// Mass, centre of mass and inertia tensor (about the centre of mass, in the mesh's axes) of
// the solid bounded by `mesh` at `density` (kg/m^3): the volume integrals of 1, x, y, z, x^2,
// y^2, z^2, xy, yz, zx turned into sums over the triangles (D. Eberly, "Polyhedral Mass
// Properties (Revisited)", 2002, after B. Mirtich, "Fast and Accurate Computation of
// Polyhedral Mass Properties", 1996). Exact for the polyhedron. The mesh must be closed with
// outward (counter-clockwise) triangles; an inside-out or degenerate mesh (volume <= 0)
// gives zero mass properties.
MassProperties MeshMassProperties(const TriMesh& mesh, double density);

}  // namespace guidesim
