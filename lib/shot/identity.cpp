#include "shot/identity.h"

#include "core/hash.h"

namespace guidesim {

std::uint64_t ShotSceneHash(const std::string& scene_bytes, const Model& model) {
  std::uint64_t h = Fnv1a64(scene_bytes.data(), scene_bytes.size());
  // Mesh geometry, as loaded (the files may change while the scene does not).
  auto add_mesh = [&](const Shape& shape, auto& self) -> void {
    if (shape.kind == ShapeKind::kMesh && shape.mesh.triangles) {
      for (const Vec3& v : shape.mesh.triangles->vertices) h = Fnv1a64(v.data(), 3 * sizeof(double), h);
      for (const auto& t : shape.mesh.triangles->triangles) h = Fnv1a64(t.data(), 3 * sizeof(int), h);
    }
    for (const ShapeChild& c : shape.children) self(c.shape, self);
  };
  for (const Body& b : model.bodies) add_mesh(b.shape, add_mesh);
  return h;
}

CacheIdentity ShotCacheIdentity(const std::string& build_id, std::uint64_t scene_hash,
                                const Model& model) {
  CacheIdentity id;
  id.build_id = build_id;
  id.scene_hash = scene_hash;
  id.fps = model.fps;
  id.frame_count = model.FrameCount();
  id.body_count = static_cast<std::int64_t>(model.bodies.size());
  return id;
}

}  // namespace guidesim
