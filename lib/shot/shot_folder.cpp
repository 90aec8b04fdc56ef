#include "shot/shot_folder.h"

#include <system_error>

#include "core/hash.h"
#include "core/regular_file.h"
#include "guidesim/version.h"

namespace guidesim {

namespace fs = std::filesystem;

Status ShotFolder::Open(const fs::path& dir) {
  dir_ = dir;
  made_.clear();
  std::error_code ec;
  for (fs::path p = dir; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    made_ = p;
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) return Status::Error("cannot create output folder '" + dir.string() + "': " + ec.message());
  AtomicFile probe((dir / ".guidesim-write-test").string());
  if (Status s = probe.Open(); !s.ok()) {
    return Status::Error("output folder '" + dir.string() + "' is not writable: " + s.message());
  }
  return lock_.Acquire(dir.string());
}

void ShotFolder::RemoveIfMade() {
  if (made_.empty()) return;
  lock_.Release(/*remove_file=*/true);
  for (fs::path p = dir_;; p = p.parent_path()) {
    std::error_code ec;
    fs::remove(p, ec);  // only if empty
    if (p == made_ || p.empty() || p == p.parent_path()) break;
  }
}

void ManifestFrames::Collect(FrameWriter& writer, Manifest* manifest) {
  for (const std::string& path : writer.TakeWritten()) {
    const std::string name = fs::path(path).filename().string();
    if (auto it = submitted_.find(name); it != submitted_.end()) {
      manifest->frames[name] = it->second;
      submitted_.erase(it);
    }
  }
}

Manifest NewShotManifest(const Model& model, const std::string& scene_bytes, int width,
                         int height, int samples) {
  Manifest manifest;
  manifest.version = kVersion;
  manifest.scene_hash = HashHex(Fnv1a64(scene_bytes.data(), scene_bytes.size()));
  manifest.fps = model.fps;
  manifest.width = width;
  manifest.height = height;
  manifest.samples = samples;
  manifest.frame_count = model.FrameCount();
  return manifest;
}

Status CheckShotManifest(const fs::path& dir, const Manifest& manifest, bool force,
                         std::map<std::string, std::string>* same_shot_frames) {
  same_shot_frames->clear();
  const fs::path path = dir / "manifest.json";
  std::error_code ec;
  if (!fs::exists(fs::status(path, ec))) return OkStatus();
  std::string text;
  Status read = ReadRegularFile(path.string(), kMaxManifestBytes, &text);
  if (!read.ok()) read = read.Prefixed("cannot read '" + path.string() + "': ");
  if (!fs::is_regular_file(fs::status(path, ec))) {
    // A folder, FIFO or device: neither readable nor replaceable (read without blocking).
    return Status::Error(read.message() + ": remove it, or choose another -o");
  }
  Manifest old;
  const Status parsed = read.ok() ? Manifest::FromJson(text, &old) : read;
  if ((!parsed.ok() || !old.SameShot(manifest)) && !force) {
    return Status::Error("output folder '" + dir.string() +
                         "' holds frames of another shot (different scene, guidesim version, "
                         "fps, size or samples" +
                         (parsed.ok() ? "" : "; " + parsed.message()) +
                         "): use --force to overwrite it, or choose another -o");
  }
  if (parsed.ok() && old.SameShot(manifest)) *same_shot_frames = old.frames;
  return OkStatus();
}

}  // namespace guidesim
