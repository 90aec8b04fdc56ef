#pragma once
// The output folder of a render (RenderShot, RenderCompareShot) or a report: made and locked
// before any work, removed again if the run wrote nothing into it, and (renders) its manifest
// checked against the shot about to be written.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/status.h"
#include "io/frame_writer.h"
#include "scene/model.h"
#include "shot/manifest.h"

namespace guidesim {

class ShotFolder {
 public:
  // Creates `dir` and the parents it lacks, checks that it is writable and locks it: one
  // render at a time in a folder (kExclusive), or any number of a farm render's chunks at once
  // (kShared, render --chunk), each of which also locks its own frames (LockChunk). Errors:
  // "cannot create output folder 'D': ...", "output folder 'D' is not writable: ...", or the
  // lock's.
  Status Open(const std::filesystem::path& dir,
              FolderLock::Mode mode = FolderLock::Mode::kExclusive);
  // A chunk's own lock, on frames first..last: makes dir/chunks if needed and locks
  // dir/chunks/.chunk_AAAAA-BBBBB.lock (two tasks on the same frames: the second is refused).
  Status LockChunk(std::int64_t first, std::int64_t last);
  // Removes the folders Open made (only those, and only if empty), and the chunk's lock and
  // dir/chunks if this run made them: for a run that wrote nothing. Releases the locks. A shared
  // holder removes nothing while other chunks hold the folder.
  void RemoveIfMade();
  const std::filesystem::path& dir() const { return dir_; }
  // The folder, open (Open), and its chunks folder (LockChunk): their files are read and
  // written through these, never through a link planted in the folder.
  const Folder& folder() const { return folder_; }
  const Folder& chunks() const { return chunks_; }

 private:
  Folder folder_;
  Folder chunks_;
  FolderLock lock_;
  FolderLock chunk_lock_;
  std::filesystem::path dir_;
  std::filesystem::path made_;  // the topmost folder Open created (empty: dir existed)
  bool made_chunks_ = false;    // LockChunk created dir/chunks
};

// A farm render's chunks (render --chunk) list their frames in dir/kChunksFolder/NAME, NAME
// from ChunkManifestName, instead of dir/manifest.json; guidesim merge (shot/merge.h) checks
// them and merges them into manifest.json.
inline constexpr const char* kChunksFolder = "chunks";
// "chunk_AAAAA-BBBBB.json" for frames first..last.
std::string ChunkManifestName(std::int64_t first, std::int64_t last);
// The reverse: true when `name` is a chunk manifest's name (as ChunkManifestName spells it).
bool ParseChunkManifestName(const std::string& name, std::int64_t* first, std::int64_t* last);

// The manifest of a shot about to be rendered (no frames yet): guidesim's version, the scene's
// hash (ShotSceneHash), the fps, the frames' size and multisampling, the frame count, and the
// overlays' names (FrameLook's spelling).
Manifest NewShotManifest(const Model& model, const std::string& scene_bytes, int width,
                         int height, int samples, const std::string& overlays = "");
// The overlays' names, comma-separated in the order given ("" none): FrameLook's spelling.
std::string OverlayNames(const std::vector<Overlay>& overlays);

// When a render rewrites its manifest (every 25 frames, RenderShot): only once the time since
// the last write is at least 20 times what that write took, so that rewriting a list that
// grows with the shot costs at most about 5% of the run (linear in the frames, not quadratic:
// 20,000 frames spent most of 125 s there). The last write, at the end, is always made.
class ManifestSchedule {
 public:
  bool Due() const;
  // Writes `manifest` as `name` in `folder` atomically, and times it.
  Status Write(const Folder& folder, const std::string& name, const Manifest& manifest);

 private:
  std::chrono::steady_clock::time_point last_end_{};
  double last_seconds_ = 0;
};

// The frames handed to a FrameWriter, listed in the manifest only once they are whole on disk.
class ManifestFrames {
 public:
  void Submit(const std::string& file_name, const FrameEntry& entry) {
    submitted_[file_name] = entry;
  }
  // Moves the frames the writer has finished into manifest->frames.
  void Collect(FrameWriter& writer, Manifest* manifest);

 private:
  std::map<std::string, FrameEntry> submitted_;  // file name -> what it shows, being written
};

// A folder holds one shot: frame files (frame_*.png) with no manifest of a shot beside them
// (manifest.json, or a chunk's list in chunks/) are someone else's, and are refused unless
// `force`: "output folder 'D' holds N frame files (frame_00000.png, ...) but no manifest.json
// ...".
Status CheckFramesHaveManifest(const Folder& folder, bool force);

// Checks the folder's manifest.json (or, with `chunks`, the chunk list `chunk_name` in it), if
// there is one, against `manifest` (the shot about to be written): a manifest of another shot,
// or one that cannot be read (a link, a list naming other files), is an error unless `force`.
// When it is the same shot, *same_shot_frames gets the frames it lists (what --resume may
// keep); else it is left empty.
Status CheckShotManifest(const Folder& dir, const Manifest& manifest, bool force,
                         std::map<std::string, FrameEntry>* same_shot_frames,
                         const Folder* chunks = nullptr, const std::string& chunk_name = "");
// The same for every chunk manifest in the chunks folder (render --chunk): *same_shot_frames
// gets the frames all those of this shot list.
Status CheckChunkManifests(const Folder& dir, const Folder& chunks, const Manifest& manifest,
                           bool force, std::map<std::string, FrameEntry>* same_shot_frames);

}  // namespace guidesim
