#pragma once
// Atomic output: write to a temporary file in the destination folder, then rename it over
// the destination. An interrupted run never leaves a truncated file under the final name.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "core/status.h"

namespace guidesim {

// A file being written under a temporary name next to `path`. Commit() closes it and renames
// it to `path`; destroying it uncommitted removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Creates the temporary file. An error is a message such as
  // "cannot write 'x': Permission denied".
  Status Open();
  std::FILE* file() { return file_; }
  // Closes the temporary file and renames it to path(); on an error (a write that failed, a
  // full disk) it removes the temporary file.
  Status Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_;
  std::FILE* file_ = nullptr;
};

// Writes `bytes` to `path` atomically.
Status WriteFileAtomically(const std::string& path, const std::string& bytes);

// A lock on a folder, held until destruction (or the process's end): flock(2) on a file inside
// it (kLockFileName unless told), which stays there (removing it would race with the next
// holder). An exclusive holder writes its process id into it, for the message of the one
// refused, and clears it on release. Shared holders (the chunks of a farm render, rendering
// into one folder at once) exclude the exclusive ones and write nothing.
class FolderLock {
 public:
  static constexpr const char* kLockFileName = ".guidesim.lock";
  enum class Mode { kExclusive, kShared };
  FolderLock() = default;
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // Takes the lock without waiting. An error says the folder is in use by another process
  // (its id when known), or that the lock file cannot be made. `what` names the locked thing
  // in the messages (default: "output folder 'FOLDER'").
  Status Acquire(const std::string& folder, Mode mode = Mode::kExclusive,
                 const std::string& file_name = kLockFileName, const std::string& what = "");
  // Releases the lock; with remove_file, also deletes the lock file (for a folder about to
  // be removed because nothing was written into it). A shared holder deletes it only when no
  // one else holds the lock; false when the file was kept for that reason.
  bool Release(bool remove_file = false);

 private:
  int fd_ = -1;
  bool exclusive_ = false;
  std::string path_;
};

}  // namespace guidesim
