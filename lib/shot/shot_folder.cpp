#include "shot/shot_folder.h"

#include <algorithm>
#include <cstdio>
#include <vector>
#include <system_error>

#include "core/hash.h"
#include "core/regular_file.h"
#include "guidesim/version.h"

namespace guidesim {

namespace fs = std::filesystem;

Status ShotFolder::Open(const fs::path& dir, FolderLock::Mode mode) {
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
  return lock_.Acquire(dir.string(), mode);
}

std::string ChunkManifestName(std::int64_t first, std::int64_t last) {
  char name[64];
  std::snprintf(name, sizeof name, "chunk_%05lld-%05lld.json", static_cast<long long>(first),
                static_cast<long long>(last));
  return name;
}

bool ParseChunkManifestName(const std::string& name, std::int64_t* first, std::int64_t* last) {
  long long a = 0, b = 0;
  int end = 0;
  if (std::sscanf(name.c_str(), "chunk_%lld-%lld.json%n", &a, &b, &end) != 2 ||
      end != static_cast<int>(name.size()) || a < 0 || b < a) {
    return false;
  }
  *first = a;
  *last = b;
  return ChunkManifestName(a, b) == name;  // the canonical spelling only
}

std::string FrameFileName(std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05lld.png", static_cast<long long>(frame));
  return name;
}

Status ShotFolder::LockChunk(std::int64_t first, std::int64_t last) {
  const fs::path chunks = dir_ / kChunksFolder;
  std::error_code ec;
  made_chunks_ = !fs::exists(fs::symlink_status(chunks, ec));
  fs::create_directories(chunks, ec);
  if (ec) {
    return Status::Error("cannot create the chunks folder '" + chunks.string() + "': " +
                         ec.message());
  }
  const std::string name = ChunkManifestName(first, last);
  const std::string lock_name = "." + name.substr(0, name.size() - 5) + ".lock";
  return chunk_lock_.Acquire(chunks.string(), FolderLock::Mode::kExclusive, lock_name,
                             "frames " + std::to_string(first) + ":" + std::to_string(last) +
                                 " of output folder '" + dir_.string() + "'");
}

void ShotFolder::RemoveIfMade() {
  chunk_lock_.Release(/*remove_file=*/true);
  if (made_chunks_) {
    std::error_code ec;
    fs::remove(dir_ / kChunksFolder, ec);  // only if empty: no other chunk is in it
  }
  if (made_.empty()) return;
  // A shared holder: only while no other chunk holds the folder (else it keeps its lock file).
  if (!lock_.Release(/*remove_file=*/true)) return;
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
                         std::map<std::string, std::string>* same_shot_frames,
                         const fs::path& file) {
  same_shot_frames->clear();
  const fs::path path = dir / file;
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
                         "' holds frames of another shot (" +
                         (file == "manifest.json" ? "" : file.string() + ": ") +
                         "different scene, guidesim version, fps, size or samples" +
                         (parsed.ok() ? "" : "; " + parsed.message()) +
                         "): use --force to overwrite it, or choose another -o");
  }
  if (parsed.ok() && old.SameShot(manifest)) *same_shot_frames = old.frames;
  return OkStatus();
}

Status CheckChunkManifests(const fs::path& dir, const Manifest& manifest, bool force,
                           std::map<std::string, std::string>* same_shot_frames) {
  same_shot_frames->clear();
  std::error_code ec;
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / kChunksFolder, ec)) {
    std::int64_t first = 0, last = 0;
    const std::string name = e.path().filename().string();
    if (ParseChunkManifestName(name, &first, &last)) names.push_back(name);
  }
  std::sort(names.begin(), names.end());  // the same message whatever the folder's order
  for (const std::string& name : names) {
    std::map<std::string, std::string> frames;
    if (Status s = CheckShotManifest(dir, manifest, force, &frames, fs::path(kChunksFolder) / name);
        !s.ok()) {
      return s;
    }
    same_shot_frames->insert(frames.begin(), frames.end());
  }
  return OkStatus();
}

}  // namespace guidesim
