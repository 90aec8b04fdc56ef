#pragma once
// Triangle meshes for the primitive shapes, in the body frame. Private to lib/render.
#include <cstdint>
#include <string>
#include <vector>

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
};

// Appends the triangles of `shape`, placed by bodyFromShape (rotation, translation), to *mesh.
// `plane_centre` is the point (body frame) a plane quad is centred on after projection onto
// the plane. Returns an empty string or an error message (mesh shapes are not supported).
// *has_plane is set when the shape or one of its children is a plane.
std::string AppendShape(const Shape& shape, const Quat& body_from_shape_rotation,
                        const Vec3& body_from_shape_translation, const Vec3& plane_centre,
                        const TessellationParams& params, TriangleMesh* mesh, bool* has_plane);

}  // namespace guidesim::render
