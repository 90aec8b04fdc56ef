#pragma once
// The output folder of a render (RenderShot, RenderCompareShot) or a report: made and locked
// before any work, removed again if the run wrote nothing into it, and (renders) its manifest
// checked against the shot about to be written.
#include <filesystem>
#include <map>
#include <string>

#include "core/atomic_file.h"
#include "core/status.h"
#include "io/frame_writer.h"
#include "scene/model.h"
#include "shot/manifest.h"

namespace guidesim {

class ShotFolder {
 public:
  // Creates `dir` and the parents it lacks, checks that it is writable and locks it (one
  // render at a time in a folder). Errors: "cannot create output folder 'D': ...", "output
  // folder 'D' is not writable: ...", or the lock's.
  Status Open(const std::filesystem::path& dir);
  // Removes the folders Open made (only those, and only if empty): for a run that wrote
  // nothing. Releases the lock.
  void RemoveIfMade();
  const std::filesystem::path& dir() const { return dir_; }

 private:
  FolderLock lock_;
  std::filesystem::path dir_;
  std::filesystem::path made_;  // the topmost folder Open created (empty: dir existed)
};

// The manifest of a shot about to be rendered (no frames yet): guidesim's version, the hash of
// the scene file's bytes, the fps, the frames' size and multisampling, the frame count.
Manifest NewShotManifest(const Model& model, const std::string& scene_bytes, int width,
                         int height, int samples);

// The frames handed to a FrameWriter, listed in the manifest only once they are whole on disk.
class ManifestFrames {
 public:
  void Submit(const std::string& file_name, const std::string& state_hash) {
    submitted_[file_name] = state_hash;
  }
  // Moves the frames the writer has finished into manifest->frames.
  void Collect(FrameWriter& writer, Manifest* manifest);

 private:
  std::map<std::string, std::string> submitted_;  // file name -> state hash, being written
};

// Checks dir/manifest.json, if there is one, against `manifest` (the shot about to be
// written): a manifest of another shot, or one that cannot be read, is an error unless
// `force`. When it is the same shot, *same_shot_frames gets the frames it lists (what
// --resume may keep); else it is left empty.
Status CheckShotManifest(const std::filesystem::path& dir, const Manifest& manifest, bool force,
                         std::map<std::string, std::string>* same_shot_frames);

}  // namespace guidesim
