#pragma once
// manifest.json of an output folder: what made its frames (the scene file's hash, the
// guidesim version, fps and size) and, per frame, a hash of the simulated state it shows.
// `render --resume` keeps the frames that still match; a folder made by another scene or
// version is refused unless `--force`.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "math/pose.h"

namespace guidesim {

// FNV-1a, 64 bits: stable across runs and machines (not cryptographic).
std::uint64_t Fnv1a64(const void* data, size_t size, std::uint64_t seed = 14695981039346656037ull);
std::string HashHex(std::uint64_t h);
// The hash of the poses a frame shows (positions, orientations, visibility).
std::uint64_t HashPoses(const std::vector<BodyPose>& poses);

struct Manifest {
  std::string version;
  std::string scene_hash;        // FNV-1a 64 of the scene file's bytes, hex
  double fps = 0;
  int width = 0, height = 0, samples = 0;
  int frame_count = 0;           // frames of the whole shot
  std::map<std::string, std::string> frames;  // file name -> state hash (hex)

  // The same scene, version and picture settings (frames may differ).
  bool SameShot(const Manifest& other) const;
  std::string ToJson() const;
  // Parses `text`; false (and *error) when it is not a guidesim manifest.
  static bool FromJson(const std::string& text, Manifest* out, std::string* error);
};

}  // namespace guidesim
