#pragma once
// Triangle meshes for the primitive shapes, in the body frame: what lib/render draws and
// lib/gltf exports (the two must agree).
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "math/trimesh.h"
#include "math/types.h"
#include "scene/model.h"

namespace guidesim::render {

struct Vertex {
  float position[3];   // body frame (unit: m)
  float normal[3];     // body frame, unit length
};

// Counter-clockwise triangles seen from outside; closed for every finite shape.
struct TriangleMesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
};

struct TessellationParams {
  int sphere_slices = 48;      // around the axis
  int sphere_stacks = 24;      // pole to pole (even)
  int cylinder_slices = 48;
  double plane_half_size = 100;  // half the edge of the quad drawn for a plane (unit: m)
  // Meshes: an edge between triangles whose normals differ by more than this is drawn sharp
  // (its vertices are split); below it the surface is shaded smooth (unit: degrees).
  double crease_angle_deg = 40;
};

// Appends the triangles of `shape`, placed by bodyFromShape (rotation, translation), to *mesh.
// `plane_centre` is the point (body frame) a plane quad is centred on after projection onto
// the plane. Mesh shapes are drawn from MeshRef::triangles (AppendTriMesh). Fails on a mesh
// shape whose geometry was not loaded ("mesh 'x.obj' has no triangles (...)").
// *has_plane is set when the shape or one of its children is a plane.
Status AppendShape(const Shape& shape, const Quat& body_from_shape_rotation,
                   const Vec3& body_from_shape_translation, const Vec3& plane_centre,
                   const TessellationParams& params, TriangleMesh* mesh, bool* has_plane);

// Largest coordinate (absolute value) of a per-frame mesh vertex, in its body frame (unit: m).
inline constexpr double kMaxFrameMeshCoordinate = 1e6;

// Checks a mesh that does not come from the scene reader (a per-frame surface of a
// FrameSnapshot) before AppendTriMesh may use it: every vertex finite and within
// kMaxFrameMeshCoordinate, every triangle index within the vertices. The error names the
// first bad vertex or triangle: "vertex 3 is not finite (nan, 0, 1)", "vertex 3 has a
// coordinate past the limit of 1000000 m (2e+06, 0, 1)" or "triangle 5 refers to vertex 120,
// but the mesh has 100 vertices".
Status CheckTriMesh(const TriMesh& triangles);

// Appends `triangles` (shape frame), placed by bodyFromShape, to *mesh with normals split at
// creases: each triangle corner gets the area-weighted normal of the triangles around its
// vertex that lie within params.crease_angle_deg of the triangle itself, and corners with the
// same vertex and normal share one vertex. A cube stays faceted, a sphere smooth.
// `triangles` must be valid (the scene reader's meshes are; others pass CheckTriMesh first).
void AppendTriMesh(const TriMesh& triangles, const Quat& body_from_shape_rotation,
                   const Vec3& body_from_shape_translation, const TessellationParams& params,
                   TriangleMesh* mesh);

}  // namespace guidesim::render
