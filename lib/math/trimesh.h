#pragma once
// A triangle mesh: shared vertices and counter-clockwise (outward-facing) triangles.
#include <array>
#include <vector>

#include "math/types.h"

namespace guidesim {

struct TriMesh {
  std::vector<Vec3> vertices;                 // (unit: m) in the frame the owner says
  std::vector<std::array<int, 3>> triangles;  // indices into vertices, CCW seen from outside
};

}  // namespace guidesim
