#pragma once
// Triangle-mesh files (assimp: OBJ, STL, PLY, glTF/GLB, ...), topology checks and convex
// hulls (qhull). Neither assimp nor qhull types leave lib/io.
#include <string>
#include <vector>

#include "core/status.h"
#include "math/trimesh.h"
#include "math/types.h"

namespace guidesim {

// Limits on mesh files (each refused with an error that names the limit and the number found).
inline constexpr long long kMaxMeshFileBytes = 512ll << 20;  // the file and each file it uses
inline constexpr long long kMaxMeshTriangles = 10'000'000;   // after triangulation and instancing
inline constexpr int kMaxMeshNodeDepth = 1000;               // scene-graph nesting (node levels)
inline constexpr long long kMaxMeshNodes = 1'000'000;        // scene-graph nodes
inline constexpr int kMaxMeshNesting = 1000;                 // glTF JSON or XML (Collada) nesting
inline constexpr double kMaxMeshCoordinate = 1e6;            // |x|, |y|, |z| after scale (m)
// Polygons with more corners than this are fan-triangulated (linear time) instead of
// ear-clipped by assimp (quadratic time); a fan is exact for convex polygons and keeps the
// area, volume and closedness of any planar one.
inline constexpr int kMaxEarClippedPolygon = 64;

// Reads every mesh of the file's scene graph with its node transforms applied (a mirroring
// transform keeps the triangles' winding outward), triangulated (points and lines dropped),
// then scaled component-wise by `scale`. Vertices at exactly the same position are welded
// (assimp keeps vertices apart that differ only in normal or texture coordinates) and
// triangles that collapse onto an edge are dropped. An error (*out empty) says why: the file
// cannot be opened or is not a regular file (directories, FIFOs and devices are refused
// without blocking), is past a limit above, cannot be read (with assimp's reason), has a face
// index out of range, a coordinate that is not finite or past kMaxMeshCoordinate, or holds
// no triangles. Files the mesh refers to (glTF buffers) are read with the same checks.
// Never crashes, hangs or recurses without bound, whatever the bytes.
Status ReadMeshFile(const std::string& path, const Vec3& scale, TriMesh* out);

// Same, from bytes in memory. `extension` is the format hint, as in a file name ("obj", "stl",
// "ply", "gltf", "glb", "off"; with or without the dot, any case; empty: guessed from the
// bytes). External files (glTF .bin buffers, OBJ .mtl) are never opened.
Status ReadMeshFromMemory(const std::string& bytes, const std::string& extension,
                          const Vec3& scale, TriMesh* out);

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

// Vertices less than this fraction of the points' bounding-box diagonal outside the hull of
// the others may be left out of a convex hull (1e-5: 10 um on a 1 m mesh).
inline constexpr double kHullTolerance = 1e-5;

// The convex hull of `points` (qhull), as outward counter-clockwise triangles over the hull's
// vertices only (coplanar facets are merged, then fan-triangulated), to kHullTolerance: every
// point is inside the hull or less than kHullTolerance x the diagonal outside it. Near-linear
// time (a million points on a sphere: about a second). An error (*out empty) says why: fewer
// than 4 points, or all of them in a plane or on a line (a flat hull has no volume).
Status ConvexHull(const std::vector<Vec3>& points, TriMesh* out);

}  // namespace guidesim
