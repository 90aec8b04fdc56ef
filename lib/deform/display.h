#pragma once
// The deformed surface of an implicit deformable body, for display (issue 11;
// shared/research/implicit-model.md, sections 1 "Bulge" and 4): every vertex of the body's
// rest mesh moves along its own fixed core ray (from its nearest core point through it) onto
// the contact surface S where it lies inside a partner, and is pushed out by Gascuel's C1
// bulge h(r) around S. The topology never changes, so nothing pops between frames.
#include <optional>
#include <vector>

#include "deform/contact.h"
#include "math/trimesh.h"

namespace guidesim::deform {

// The rest mesh of a deformable body and each vertex's core ray (body frame).
struct DisplayMesh {
  TriMesh rest;                  // the rest (outer) surface, closed, CCW seen from outside
  std::vector<Vec3> ray_origin;  // per vertex: its nearest core point (m)
  std::vector<Vec3> ray_dir;     // per vertex: unit, from ray_origin through the vertex
};

// The rest surface of `flesh` (the core grown by T: a sphere, a capsule, a box or a cylinder
// rounded by T), with about 2 x `detail` segments around a full turn (detail clamped into
// [8, 256]; 64: a 6146-vertex ball, edges of about 10 mm at R = 0.2; deform/display_bulge.h).
DisplayMesh MakeDisplayMesh(const Flesh& flesh, int detail = 64);
// The detail of the bodies of a scene (the simulation's per-frame meshes and the renderer's
// rest meshes, which must be the same mesh): 2400 vertices for a ball, enough at 1280x720
// for the patch and the bulge of a toy, and 22% less drawing time than 64 (measured on the
// soft Simply Implicit: 329 against 424 ms per frame to render at 1280x720, 4x).
inline constexpr int kSceneDisplayDetail = 40;

// The bulge (scene keys deformable.bulge and .bulge_width): amplitude M = ratio x indentation
// (unset: the volume-preserving 5/12 - d/(6R)), width w (unset: 2 x indentation). M is then
// clamped into [w/6, w/3): one hump and no fold (research note, section 1); ratio 0 draws no
// bulge at all. The exact rule: ResolveBulge in deform/display_bulge.h.
struct BulgeOptions {
  std::optional<double> ratio;
  std::optional<double> width;   // (unit: m)
};

// The surface of body a (flesh, at motion ma) pressed by `partners`, in a's body frame, into
// *out (same vertex count and triangles as mesh.rest).
void DeformMesh(const DisplayMesh& mesh, const Flesh& flesh, const Motion& ma,
                const std::vector<Partner>& partners, const BulgeOptions& bulge, TriMesh* out);

}  // namespace guidesim::deform
