#include "shot/shot_folder.h"

#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <vector>
#include <system_error>

#include "core/hash.h"
#include "shot/identity.h"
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
  if (Status s = folder_.Open(dir.string()); !s.ok()) return s;
  AtomicFile probe(folder_, ".guidesim-write-test");
  if (Status s = probe.Open(); !s.ok()) {
    return Status::Error("output folder '" + dir.string() + "' is not writable: " + s.message());
  }
  return lock_.Acquire(folder_, mode, FolderLock::kLockFileName, "");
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

Status ShotFolder::LockChunk(std::int64_t first, std::int64_t last) {
  made_chunks_ = ::mkdirat(folder_.fd(), kChunksFolder, 0755) == 0;
  if (!made_chunks_ && errno != EEXIST) {
    return Status::Error("cannot create the chunks folder '" + folder_.PathOf(kChunksFolder) +
                         "': " + std::strerror(errno));
  }
  if (Status s = chunks_.OpenInside(folder_, kChunksFolder); !s.ok()) return s;
  const std::string name = ChunkManifestName(first, last);
  const std::string lock_name = "." + name.substr(0, name.size() - 5) + ".lock";
  return chunk_lock_.Acquire(chunks_, FolderLock::Mode::kExclusive, lock_name,
                             "frames " + std::to_string(first) + ":" + std::to_string(last) +
                                 " of output folder '" + dir_.string() + "'");
}

void ShotFolder::RemoveIfMade() {
  chunk_lock_.Release(/*remove_file=*/true);
  if (made_chunks_) {
    (void)folder_.RemoveEmptyFolder(kChunksFolder);  // only if empty: no other chunk is in it
  }
  if (made_.empty()) return;
  // A shared holder: only while no other chunk holds the folder (else it keeps its lock file).
  if (!lock_.Release(/*remove_file=*/true)) return;
  for (fs::path p = dir_;; p = p.parent_path()) {
    std::error_code ec;
    if (fs::is_directory(fs::symlink_status(p, ec))) fs::remove(p, ec);  // only if empty
    if (p == made_ || p.empty() || p == p.parent_path()) break;
  }
}

bool ManifestSchedule::Due() const {
  const double since =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_end_).count();
  return since >= 20 * last_seconds_;
}

Status ManifestSchedule::Write(const Folder& folder, const std::string& name,
                               const Manifest& manifest) {
  const auto t0 = std::chrono::steady_clock::now();
  Status s = WriteFileAtomically(folder, name, manifest.ToJson());
  last_end_ = std::chrono::steady_clock::now();
  last_seconds_ = std::chrono::duration<double>(last_end_ - t0).count();
  return s;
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

std::string OverlayNames(const std::vector<Overlay>& overlays) {
  static const char* const kNames[] = {"paths", "targets", "trails", "forces", "contacts"};
  std::string out;
  for (const Overlay o : overlays) {
    if (!out.empty()) out += ",";
    out += kNames[static_cast<int>(o)];
  }
  return out;
}

Manifest NewShotManifest(const Model& model, const std::string& scene_bytes, int width,
                         int height, int samples, const std::string& overlays) {
  Manifest manifest;
  manifest.version = kVersion;
  manifest.scene_hash = HashHex(ShotSceneHash(scene_bytes, model));
  manifest.overlays = overlays;
  manifest.fps = model.fps;
  manifest.width = width;
  manifest.height = height;
  manifest.samples = samples;
  manifest.frame_count = model.FrameCount();
  return manifest;
}

Status CheckFramesHaveManifest(const Folder& folder, bool force) {
  if (force) return OkStatus();
  std::vector<std::string> frames;
  bool listed = false;
  for (const std::string& name : folder.Names()) {
    std::int64_t frame = 0;
    // A file or a link of a frame's name (a folder of that name is no frame: a render fails
    // on it at that frame).
    if (ParseFrameFileName(name, &frame) && folder.Exists(name) && !folder.IsFolder(name)) {
      frames.push_back(name);
    }
    if (name == "manifest.json") listed = true;
  }
  if (frames.empty() || listed) return OkStatus();
  Folder chunks;
  std::int64_t first = 0, last = 0;
  if (chunks.OpenInside(folder, kChunksFolder).ok()) {
    for (const std::string& name : chunks.Names()) {
      if (ParseChunkManifestName(name, &first, &last)) return OkStatus();  // a farm's shot
    }
  }
  return Status::Error("output folder '" + folder.path() + "' holds " +
                       std::to_string(frames.size()) + " frame file" +
                       (frames.size() == 1 ? "" : "s") + " (" + frames.front() +
                       (frames.size() > 1 ? ", ..." : "") +
                       ") but no manifest.json: they are not a guidesim shot's, or their "
                       "manifest was lost; use --force to overwrite them, or choose another -o");
}

Status CheckShotManifest(const Folder& dir, const Manifest& manifest, bool force,
                         std::map<std::string, FrameEntry>* same_shot_frames,
                         const Folder* chunks, const std::string& chunk_name) {
  same_shot_frames->clear();
  const Folder& holder = chunks ? *chunks : dir;
  const std::string name = chunks ? chunk_name : "manifest.json";
  const std::string shown = chunks ? std::string(kChunksFolder) + "/" + chunk_name : "";
  struct stat st {};
  if (::fstatat(holder.fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return OkStatus();
  std::string text;
  Status read = ReadRegularFileAt(holder.fd(), name, kMaxManifestBytes, &text,
                                  /*follow_links=*/false);
  if (!read.ok()) read = read.Prefixed("cannot read '" + holder.PathOf(name) + "': ");
  if (!S_ISREG(st.st_mode)) {
    // A link, folder, FIFO or device: neither readable nor replaceable (read without blocking).
    return Status::Error(read.message() + ": remove it, or choose another -o");
  }
  Manifest old;
  const Status parsed = read.ok() ? Manifest::FromJson(text, &old) : read;
  if ((!parsed.ok() || !old.SameShot(manifest)) && !force) {
    return Status::Error("output folder '" + dir.path() +
                         "' holds frames of another shot (" +
                         (shown.empty() ? "" : shown + ": ") +
                         "different scene, guidesim version, fps, size or samples" +
                         (parsed.ok() ? "" : "; " + parsed.message()) +
                         "): use --force to overwrite it, or choose another -o");
  }
  if (parsed.ok() && old.SameShot(manifest)) *same_shot_frames = old.frames;
  return OkStatus();
}

Status CheckChunkManifests(const Folder& dir, const Folder& chunks, const Manifest& manifest,
                           bool force, std::map<std::string, FrameEntry>* same_shot_frames) {
  same_shot_frames->clear();
  // Names() is sorted: the same message whatever the folder's order.
  for (const std::string& name : chunks.Names()) {
    std::int64_t first = 0, last = 0;
    if (!ParseChunkManifestName(name, &first, &last)) continue;
    std::map<std::string, FrameEntry> frames;
    if (Status s = CheckShotManifest(dir, manifest, force, &frames, &chunks, name); !s.ok()) {
      return s;
    }
    same_shot_frames->insert(frames.begin(), frames.end());
  }
  return OkStatus();
}

}  // namespace guidesim
