#pragma once
// Triangle-mesh files (assimp: OBJ, STL, PLY, glTF/GLB, ...), topology checks and convex
// hulls (qhull). Neither assimp nor qhull types leave lib/io.
#include <string>
#include <vector>

#include "math/trimesh.h"
#include "math/types.h"

namespace guidesim {

// Reads every mesh of the file's scene graph with its node transforms applied (a mirroring
// transform keeps the triangles' winding outward), triangulated (points and lines dropped),
// then scaled component-wise by `scale`. Vertices at exactly the same position are welded
// (assimp keeps vertices apart that differ only in normal or texture coordinates) and
// triangles that collapse onto an edge are dropped. Returns an empty string or an error
// message: the file cannot be read (with assimp's reason) or holds no triangles.
std::string ReadMeshFile(const std::string& path, const Vec3& scale, TriMesh* out);

// Merges vertices at exactly the same position and drops triangles with a repeated vertex.
// Unused vertices are dropped; the first occurrence of a position keeps its order.
TriMesh WeldVertices(const TriMesh& mesh);

// Edge counts of a triangle mesh (vertices compared by index: weld first).
struct MeshTopology {
  int open_edges = 0;          // used by one triangle: a hole's rim
  int non_manifold_edges = 0;  // used by three or more triangles
  int flipped_edges = 0;       // used by two triangles running it the same way
  // Closed, consistently oriented 2-manifold: every edge shared by exactly two triangles
  // running it in opposite directions.
  bool closed() const { return open_edges == 0 && non_manifold_edges == 0 && flipped_edges == 0; }
};
MeshTopology CheckTopology(const TriMesh& mesh);

// Signed volume enclosed by the triangles (divergence theorem): positive for a closed mesh
// with outward (counter-clockwise) triangles, negative when it is inside out.
double SignedVolume(const TriMesh& mesh);

// Reverses the winding of every triangle.
void FlipTriangles(TriMesh* mesh);

// The convex hull of `points` (qhull), as outward counter-clockwise triangles over the hull's
// vertices only (coplanar facets are merged, then fan-triangulated). Returns an empty string
// or an error message: fewer than 4 points, or all of them in a plane or on a line (a flat
// hull has no volume).
std::string ConvexHull(const std::vector<Vec3>& points, TriMesh* out);

}  // namespace guidesim
