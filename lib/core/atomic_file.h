#pragma once
// The one way guidesim writes a file (docs/security.md). Every output, whatever its kind (a
// frame, a manifest, a CSV, a video, a glTF file, a report, a heat map), is written to a new
// file of an unpredictable name in the destination folder, created there through the folder's
// descriptor with O_CREAT | O_EXCL | O_NOFOLLOW (so a link planted under that name is never
// followed), then renamed over the final name. An interrupted run never leaves a truncated
// file under the final name. The final name is refused when it is a symbolic link, a device,
// a FIFO, a socket or a directory, or when it is a file this run reads (ProtectInputFile),
// compared by device and inode, not by spelling. Deletions go through the folder's descriptor
// too, and never follow a link.
#include <sys/types.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/unique_fd.h"

namespace guidesim {

// A file's identity: its device and inode.
struct FileId {
  std::uint64_t dev = 0, ino = 0;
  bool operator==(const FileId&) const = default;
};

// A folder opened once, whose files are then named relative to its descriptor: a folder
// renamed or replaced by a link meanwhile changes nothing of what is read or written.
class Folder {
 public:
  // Opens `path` ("" is the working folder). Links in `path` are followed: it is the folder
  // the user named. Errors: "cannot open folder 'P': REASON".
  Status Open(const std::string& path);
  // Opens `name`, a folder inside `parent`, without following a link (a link there, planted
  // by whoever can write `parent`, is refused: "'P/name' is a symbolic link ...").
  Status OpenInside(const Folder& parent, const std::string& name);
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  // path() / name, for messages.
  std::string PathOf(const std::string& name) const;
  // Whether `name` is there (a link counts, even a dangling one).
  bool Exists(const std::string& name) const;
  // Whether `name` is a folder in it (a link to one is not).
  bool IsFolder(const std::string& name) const;
  // Whether `name` is a regular file in it (a link is not, whatever it points to).
  bool IsRegularFile(const std::string& name) const;
  // The names of its entries, sorted (no "." or ".."); empty if it cannot be read.
  std::vector<std::string> Names() const;
  // Removes the file `name` (a link is removed itself, never what it points to). No error
  // when it is not there.
  Status Remove(const std::string& name) const;
  // Removes the folder `name` if it is empty (false otherwise).
  bool RemoveEmptyFolder(const std::string& name) const;

 private:
  UniqueFd fd_;
  std::string path_;
};

// Registers a file this run reads (the scene, a mesh, a cache it reads, a frame it compares):
// no output of this process may then be written onto it, by any name or link. A path that
// does not exist is ignored. For tests: ClearProtectedInputs.
void ProtectInputFile(const std::string& path, const std::string& what);
void ClearProtectedInputs();

// Why the entry `name` of `folder` cannot be replaced by an output, or ok when it can (it does
// not exist, or it is a regular file this run does not read). `shown` is the path for the
// message: "cannot write 'P': it is a symbolic link ...", "... it is a character device, not a
// regular file", "... it is the scene file this run reads".
Status CheckOutputTarget(const Folder& folder, const std::string& name, const std::string& shown);

// An output named on the command line (--csv FILE): its option and path.
struct NamedPath {
  std::string option;  // "--csv"
  std::string path;
};
// Refuses two outputs that are one file, whatever their spelling (the same folder, by device
// and inode, and the same name; or one existing file under two names), and an output that is
// one of `inputs` ("--csv and --contacts-csv name one file ('a.csv', './a.csv')", "--csv names
// the scene file 'x.yaml', which this run reads"). Empty paths are skipped.
Status CheckDistinctFiles(const std::vector<NamedPath>& outputs,
                          const std::vector<NamedPath>& inputs);

// A file being written under a temporary name in the folder of `path`. Commit() closes it and
// renames it to `path`; destroying it uncommitted removes the temporary file.
class AtomicFile {
 public:
  // `path`: the final name; its folder is opened (following links: the user named it).
  explicit AtomicFile(std::string path);
  // `name` inside the open `folder` (which stays open as long as this lives).
  AtomicFile(const Folder& folder, std::string name);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Checks the final name (CheckOutputTarget) and creates the temporary file. An error is a
  // message such as "cannot write 'x': Permission denied".
  Status Open();
  std::FILE* file() { return file_; }
  // The temporary file's descriptor (for a child process that writes it: VideoWriter).
  int fd() const { return file_ ? ::fileno(file_) : -1; }
  // Closes the temporary file and renames it to path() (checked again first); on an error (a
  // write that failed, a full disk) it removes the temporary file.
  Status Commit();
  const std::string& path() const { return path_; }

 private:
  void RemoveTemporary();

  std::string path_;             // for messages
  std::string name_;             // in the folder
  std::string tmp_;              // the temporary file's name in the folder
  Folder own_;                   // the folder when opened from `path`
  const Folder* folder_ = nullptr;
  std::FILE* file_ = nullptr;
};

// Writes `bytes` to `path` (or to `name` in `folder`) atomically.
Status WriteFileAtomically(const std::string& path, const std::string& bytes);
Status WriteFileAtomically(const Folder& folder, const std::string& name,
                           const std::string& bytes);

// A lock on a folder, held until destruction (or the process's end): flock(2) on a file inside
// it (kLockFileName unless told), which stays there (removing it would race with the next
// holder). An exclusive holder writes its process id into it, for the message of the one
// refused, and clears it on release. Shared holders (the chunks of a farm render, rendering
// into one folder at once) exclude the exclusive ones and write nothing. The lock file is
// opened (and removed) through the folder's descriptor, never through a link.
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
  // The same in an open folder.
  Status Acquire(const Folder& folder, Mode mode, const std::string& file_name,
                 const std::string& what);
  // Releases the lock; with remove_file, also deletes the lock file (for a folder about to
  // be removed because nothing was written into it). A shared holder deletes it only when no
  // one else holds the lock; false when the file was kept for that reason.
  bool Release(bool remove_file = false);

 private:
  int fd_ = -1;
  bool exclusive_ = false;
  UniqueFd dir_;                 // the folder, for removing the lock file
  std::string name_;
};

}  // namespace guidesim
