#pragma once
// What makes two runs "the same shot", in one place for the caches and the output folders
// (issue 24, point 4): the scene file's bytes and the geometry of every mesh it reads; a cache
// adds the build, fps, frame and body counts (CacheIdentity), a folder the version, fps, size
// and multisampling (Manifest::SameShot), and each frame its state hash and look.
#include <cstdint>
#include <string>

#include "cache/cache.h"
#include "scene/model.h"

namespace guidesim {

// The scene's hash (FNV-1a 64): its file's bytes and the geometry of every mesh it reads, as
// loaded (an edited mesh file is another scene).
std::uint64_t ShotSceneHash(const std::string& scene_bytes, const Model& model);

// The identity a cache of this shot must have (build_id: the caller's, e.g. the version and
// a hash of its binary).
CacheIdentity ShotCacheIdentity(const std::string& build_id, std::uint64_t scene_hash,
                                const Model& model);

}  // namespace guidesim
