#include "shot/merge.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <system_error>
#include <vector>

#include "core/atomic_file.h"
#include "core/progress.h"
#include "core/regular_file.h"
#include "io/png.h"
#include "io/video.h"
#include "shot/frame_source.h"
#include "shot/manifest.h"
#include "shot/shot_folder.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

ShotResult Fail(ShotExit exit, std::string error) {
  ShotResult r;
  r.exit = exit;
  r.error = std::move(error);
  return r;
}

// A manifest of the folder: manifest.json, or a chunk's (its frames first..last).
struct Listing {
  fs::path file;                 // relative to the folder
  Manifest manifest;
  bool chunk = false;
  std::int64_t first = 0, last = -1;
};

// Why `m` is not a manifest of the shot `want` (scene, version, fps, frame count; and the
// picture settings of `picture` when given), or "".
std::string OtherShot(const Manifest& m, const Manifest& want, const Manifest* picture) {
  if (m.scene_hash != want.scene_hash) return "another scene file (its hash differs)";
  if (m.version != want.version) return "guidesim " + m.version + ", not " + want.version;
  if (m.fps != want.fps || m.frame_count != want.frame_count) return "another fps or frame count";
  if (picture && (m.width != picture->width || m.height != picture->height ||
                  m.samples != picture->samples)) {
    return std::to_string(m.width) + "x" + std::to_string(m.height) + " at " +
           std::to_string(m.samples) + "x samples, not " + std::to_string(picture->width) + "x" +
           std::to_string(picture->height) + " at " + std::to_string(picture->samples) + "x";
  }
  return "";
}

// A frame of the folder: a PNG, and no link (what it points to is no frame of this shot).
Status ReadFrame(const Folder& folder, const std::string& name, Image* image) {
  if (!folder.IsRegularFile(name) && folder.Exists(name)) {
    return Status::Error("not a regular file (a link, a folder or a device)");
  }
  return ReadPng(folder.PathOf(name), image);
}

}  // namespace

std::string FrameRanges(const std::vector<std::int64_t>& frames, std::size_t max_ranges) {
  std::string out;
  std::size_t ranges = 0, more = 0;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (ranges < max_ranges) {
      if (!out.empty()) out += ", ";
      out += std::to_string(frames[i]);
      if (j > i) out += ":" + std::to_string(frames[j]);
    } else {
      more += j - i + 1;
    }
    ++ranges;
    i = j + 1;
  }
  if (more > 0) out += " and " + std::to_string(more) + " more";
  return out;
}

ShotResult MergeShot(const Model& m, const MergeShotOptions& o) {
  const std::int64_t first = o.first;
  const std::int64_t last = o.last < 0 ? m.FrameCount() - 1 : o.last;
  fs::path dir = o.output;
  if (dir.empty()) {
    if (Status s = DefaultOutputFolder(m.name, &dir); !s.ok()) return Fail(ShotExit::kUsage, s.message());
  }
  if (!o.video.empty()) {
    if (Status s = VideoWriter::CheckFolder(o.video); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  std::error_code ec;
  if (!fs::is_directory(fs::status(dir, ec))) {
    return Fail(ShotExit::kFailure, "no output folder '" + dir.string() +
                                        "': nothing to merge (the render's chunks write there)");
  }
  std::string scene_bytes;
  if (Status s = ReadRegularFile(o.scene_path, kMaxShotSceneBytes, &scene_bytes); !s.ok()) {
    return Fail(ShotExit::kFailure, "cannot read '" + o.scene_path + "': " + s.message());
  }
  // No chunk may be rendering while the lists are read and replaced (they share the lock).
  // The folder is read and changed through its descriptor; its chunks folder too, never
  // through a link (docs/security.md).
  Folder folder;
  if (Status s = folder.Open(dir.string()); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  FolderLock lock;
  if (Status s = lock.Acquire(folder, FolderLock::Mode::kExclusive, FolderLock::kLockFileName, "");
      !s.ok()) {
    return Fail(ShotExit::kFailure, s.message());
  }
  const Manifest want = NewShotManifest(m, scene_bytes, 0, 0, 0);

  // The lists: manifest.json, then the chunks' in their frames' order.
  std::vector<Listing> listings;
  std::vector<std::string> problems;  // unreadable manifests, or of another shot
  std::vector<fs::path> dropped;      // --force: those, replaced
  Folder chunks;
  auto read_listing = [&](const Folder& in, const std::string& name, Listing listing) {
    const fs::path file = &in == &folder ? fs::path(name) : fs::path(kChunksFolder) / name;
    std::string text;
    Status s = ReadRegularFileAt(in.fd(), name, kMaxManifestBytes, &text, /*follow_links=*/false);
    if (s.ok()) s = Manifest::FromJson(text, &listing.manifest);
    if (!s.ok()) {
      problems.push_back(file.string() + ": cannot be read: " + s.message());
      dropped.push_back(file);
      return;
    }
    listing.file = file;
    listings.push_back(std::move(listing));
  };
  if (fs::exists(fs::symlink_status(dir / "manifest.json", ec))) {
    read_listing(folder, "manifest.json", {});
  }
  if (fs::exists(fs::symlink_status(dir / kChunksFolder, ec))) {
    if (Status s = chunks.OpenInside(folder, kChunksFolder); !s.ok()) {
      return Fail(ShotExit::kFailure, s.message());
    }
    std::vector<std::pair<std::pair<std::int64_t, std::int64_t>, std::string>> names;
    for (const std::string& name : chunks.Names()) {
      Listing l;
      if (ParseChunkManifestName(name, &l.first, &l.last)) names.push_back({{l.first, l.last}, name});
    }
    std::sort(names.begin(), names.end());
    for (const auto& [range, name] : names) {
      Listing l;
      l.chunk = true;
      l.first = range.first;
      l.last = range.second;
      read_listing(chunks, name, l);
    }
  }
  // The picture settings: the newest chunk's (the latest work: a folder re-rendered with
  // --force holds older chunks of another size), else manifest.json's.
  const Listing* reference = nullptr;
  fs::file_time_type newest;
  for (const Listing& l : listings) {
    if (!OtherShot(l.manifest, want, nullptr).empty()) continue;
    const fs::file_time_type time = fs::last_write_time(dir / l.file, ec);
    if (!reference || (l.chunk && (!reference->chunk || time > newest))) {
      reference = &l;
      newest = time;
    }
  }
  std::vector<Listing> kept;
  for (const Listing& l : listings) {
    const std::string why = OtherShot(l.manifest, want, reference ? &reference->manifest : nullptr);
    if (why.empty()) {
      kept.push_back(l);
    } else {
      problems.push_back(l.file.string() + " is of another shot (" + why + ")");
      dropped.push_back(l.file);
    }
  }
  if (!problems.empty() && !o.force) {
    std::string error = "'" + dir.string() + "' holds manifests this scene's merge cannot take "
                        "(use --force to drop them):";
    for (const std::string& p : problems) error += "\n  " + p;
    return Fail(ShotExit::kFailure, error);
  }
  if (kept.empty()) {
    return Fail(ShotExit::kFailure, "'" + dir.string() + "' has no manifest of this shot "
                                    "(manifest.json or chunks/chunk_*.json): nothing to merge");
  }
  const Manifest& picture = reference->manifest;

  // Every frame's state hash and look; two lists must agree (the same scene and binary
  // simulate the same, and one shot is drawn with one set of options).
  std::map<std::string, std::pair<FrameEntry, const Listing*>> listed;
  for (const Listing& l : kept) {
    for (const auto& [name, entry] : l.manifest.frames) {
      auto [it, inserted] = listed.try_emplace(name, entry, &l);
      if (!inserted && it->second.first.state_hash != entry.state_hash) {
        return Fail(ShotExit::kFailure,
                    name + " is listed with two state hashes, " + it->second.first.state_hash +
                        " by " + it->second.second->file.string() + " and " + entry.state_hash +
                        " by " + l.file.string() +
                        ": they were not rendered from the same simulation (render that "
                        "chunk again with --force)");
      }
      if (!inserted && it->second.first.look != entry.look) {
        return Fail(ShotExit::kFailure,
                    name + " is listed with two looks, by " + it->second.second->file.string() +
                        " (overlays '" + it->second.second->manifest.overlays + "') and by " +
                        l.file.string() + " (overlays '" + l.manifest.overlays +
                        "'): its chunks were drawn with other options (render that chunk "
                        "again with the others' options)");
      }
    }
  }

  // Every frame asked for: listed, and a whole PNG of the shot's size.
  ShotResult result;
  result.dir = dir;
  result.first = first;
  result.last = last;
  const auto t0 = std::chrono::steady_clock::now();
  Progress progress(static_cast<long>(last - first + 1), "frames", o.progress);
  std::vector<std::int64_t> missing;
  std::vector<std::string> bad;
  for (std::int64_t f = first; f <= last; ++f) {
    const std::string name = FrameFileName(f);
    if (listed.find(name) == listed.end()) {
      missing.push_back(f);
    } else {
      Image image;
      Status s = ReadFrame(folder, name, &image);
      if (s.ok() && (image.width != picture.width || image.height != picture.height)) {
        s = Status::Error(std::to_string(image.width) + "x" + std::to_string(image.height) +
                          ", not " + std::to_string(picture.width) + "x" +
                          std::to_string(picture.height));
      }
      if (!s.ok()) bad.push_back(name + ": " + s.message());
    }
    ++result.written;
    progress.Update(result.written);
    if (const int signal = o.stop ? o.stop() : 0; signal != 0) {
      progress.Finish();
      result.exit = ShotExit::kInterrupted;
      result.signal = signal;
      return result;  // nothing written
    }
  }
  progress.Finish();
  if (!missing.empty() || !bad.empty()) {
    const std::int64_t count = last - first + 1;
    std::string error = std::to_string(missing.size() + bad.size()) + " of the " +
                        std::to_string(count) + " frames " + std::to_string(first) + ":" +
                        std::to_string(last) + " in '" + dir.string() +
                        "' are missing or bad; nothing merged:";
    // The missing frames by the chunk that was to render them.
    std::map<const Listing*, std::vector<std::int64_t>> by_chunk;
    std::vector<std::int64_t> uncovered;
    for (const std::int64_t f : missing) {
      const Listing* owner = nullptr;
      for (const Listing& l : kept) {
        if (l.chunk && l.first <= f && f <= l.last) owner = &l;
      }
      if (owner) by_chunk[owner].push_back(f); else uncovered.push_back(f);
    }
    for (const auto& [l, frames] : by_chunk) {
      error += "\n  missing " + FrameRanges(frames) + ": " + l->file.string() + " lists " +
               std::to_string(l->last - l->first + 1 - static_cast<std::int64_t>(frames.size())) +
               " of its " + std::to_string(l->last - l->first + 1) +
               " frames (its task stopped early: render that chunk again with --resume)";
    }
    if (!uncovered.empty()) {
      error += "\n  missing " + FrameRanges(uncovered) +
               ": no chunk lists them (their task failed before its first frame, or never ran)";
    }
    for (std::size_t i = 0; i < bad.size() && i < 8; ++i) error += "\n  bad " + bad[i];
    if (bad.size() > 8) error += "\n  and " + std::to_string(bad.size() - 8) + " more bad frames";
    result.exit = ShotExit::kFailure;
    result.error = error;
    result.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }

  // One manifest for them all, then the chunks' files go.
  Manifest merged = picture;
  merged.frames.clear();
  for (const auto& [name, entry] : listed) merged.frames[name] = entry.first;
  if (Status s = WriteFileAtomically(folder, "manifest.json", merged.ToJson()); !s.ok()) {
    return Fail(ShotExit::kFailure, s.message());
  }
  result.listed = static_cast<int>(merged.frames.size());
  for (const Listing& l : kept) result.kept += l.chunk ? 1 : 0;
  std::vector<fs::path> remove;
  for (const Listing& l : kept) {
    if (l.chunk) remove.push_back(l.file);
  }
  for (const fs::path& f : dropped) {
    if (f != "manifest.json") remove.push_back(f);
  }
  // Through the chunks folder's descriptor: nothing outside it is ever removed.
  for (const fs::path& f : remove) {
    const std::string stem = f.stem().string();  // chunk_AAAAA-BBBBB
    (void)chunks.Remove(f.filename().string());
    (void)chunks.Remove("." + stem + ".lock");
  }
  if (chunks.is_open()) (void)folder.RemoveEmptyFolder(kChunksFolder);  // only if empty

  if (!o.video.empty()) {
    VideoWriter video;
    if (Status s = video.Open(o.video, picture.width, picture.height, m.fps); !s.ok()) {
      result.exit = ShotExit::kFailure;
      result.error = s.message();
      return result;
    }
    for (std::int64_t f = first; f <= last; ++f) {
      Image image;
      const std::string name = FrameFileName(f);
      Status s = ReadFrame(folder, name, &image);
      if (s.ok()) s = video.Write(image);
      if (!s.ok()) {
        result.exit = ShotExit::kFailure;
        result.error = s.message();
        return result;
      }
      if (const int signal = o.stop ? o.stop() : 0; signal != 0) {
        result.exit = ShotExit::kInterrupted;
        result.signal = signal;
        return result;  // the manifest is written; the video is not
      }
    }
    if (Status s = video.Close(); !s.ok()) {
      result.exit = ShotExit::kFailure;
      result.error = s.message();
      return result;
    }
  }
  if (!dropped.empty()) {
    result.note = "dropped " + std::to_string(dropped.size()) + " manifest" +
                  (dropped.size() == 1 ? "" : "s") + " of another shot or unreadable (--force)";
  }
  result.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace guidesim
