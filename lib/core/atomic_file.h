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

// An exclusive lock on a folder, held until destruction (or the process's end): flock(2) on
// the file kLockFileName inside it, which stays there (removing it would race with the next
// holder) and holds the holder's process id, for the message of the one refused.
class FolderLock {
 public:
  static constexpr const char* kLockFileName = ".guidesim.lock";
  FolderLock() = default;
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // Takes the lock without waiting. An error says the folder is in use by another process
  // (its id when known), or that the lock file cannot be made.
  Status Acquire(const std::string& folder);
  // Releases the lock; with remove_file, also deletes the lock file (for a folder about to
  // be removed because nothing was written into it).
  void Release(bool remove_file = false);

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace guidesim
