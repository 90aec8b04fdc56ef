#include "core/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <mutex>

namespace guidesim {
namespace {

// The files this process reads (ProtectInputFile), by identity.
struct Protected {
  FileId id;
  std::string what;
};
std::mutex g_protected_mutex;
std::vector<Protected> g_protected;

FileId IdOf(const struct stat& st) {
  return {static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

// "a character device", ... for what is not a regular file; "" for a regular file.
std::string KindOf(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

// What `id` is among the protected inputs ("the scene file"), or "".
std::string ProtectedAs(const FileId& id) {
  std::lock_guard<std::mutex> lock(g_protected_mutex);
  for (const Protected& p : g_protected) {
    if (p.id == id) return p.what;
  }
  return "";
}

// 16 hex digits nobody can predict (getrandom; the clock and a counter if it fails).
std::string RandomTag() {
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t v = 0;
  if (::getrandom(&v, sizeof v, GRND_NONBLOCK) != static_cast<ssize_t>(sizeof v)) {
    v = static_cast<std::uint64_t>(
            std::chrono::steady_clock::now().time_since_epoch().count()) ^
        (counter++ * 0x9E3779B97F4A7C15ull) ^ static_cast<std::uint64_t>(::getpid());
  }
  static const char digits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<size_t>(i)] = digits[v & 15];
  return s;
}

// The folder of `path` and its last component ("a/b.csv": "a", "b.csv"; "b.csv": "", "b.csv").
void SplitPath(const std::string& path, std::string* folder, std::string* name) {
  const std::filesystem::path p(path);
  *folder = p.parent_path().string();
  *name = p.filename().string();
  if (!path.empty() && path.back() == '/') *name = "";  // "a/": a folder, no file name
}

}  // namespace

// ---------------------------------------------------------------------------- Folder

Status Folder::Open(const std::string& path) {
  path_ = path;
  fd_ = ::open(path.empty() ? "." : path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) {
    return Status::Error("cannot open folder '" + (path.empty() ? "." : path) +
                         "': " + std::strerror(errno));
  }
  return OkStatus();
}

Status Folder::OpenInside(const Folder& parent, const std::string& name) {
  path_ = parent.PathOf(name);
  fd_ = ::openat(parent.fd(), name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd_ >= 0) return OkStatus();
  const int e = errno;
  struct stat st {};
  if (::fstatat(parent.fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode)) {
    return Status::Error("'" + path_ +
                         "' is a symbolic link: guidesim follows no link inside an output "
                         "folder (remove it)");
  }
  return Status::Error("cannot open folder '" + path_ + "': " + std::strerror(e));
}

std::string Folder::PathOf(const std::string& name) const {
  return path_.empty() ? name : (std::filesystem::path(path_) / name).string();
}

bool Folder::Exists(const std::string& name) const {
  struct stat st {};
  return ::fstatat(fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
}

bool Folder::IsFolder(const std::string& name) const {
  struct stat st {};
  return ::fstatat(fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(st.st_mode);
}

bool Folder::IsRegularFile(const std::string& name) const {
  struct stat st {};
  return ::fstatat(fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode);
}

std::vector<std::string> Folder::Names() const {
  std::vector<std::string> names;
  const int dup = ::openat(fd_, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dup < 0) return names;
  DIR* d = ::fdopendir(dup);
  if (!d) {
    ::close(dup);
    return names;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") names.push_back(n);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

Status Folder::Remove(const std::string& name) const {
  if (::unlinkat(fd_, name.c_str(), 0) == 0 || errno == ENOENT) return OkStatus();
  return Status::Error("cannot remove '" + PathOf(name) + "': " + std::strerror(errno));
}

bool Folder::RemoveEmptyFolder(const std::string& name) const {
  return ::unlinkat(fd_, name.c_str(), AT_REMOVEDIR) == 0;
}

// ---------------------------------------------------------------------------- inputs, targets

void ProtectInputFile(const std::string& path, const std::string& what) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return;
  std::lock_guard<std::mutex> lock(g_protected_mutex);
  g_protected.push_back({IdOf(st), what});
}

void ClearProtectedInputs() {
  std::lock_guard<std::mutex> lock(g_protected_mutex);
  g_protected.clear();
}

Status CheckOutputTarget(const Folder& folder, const std::string& name, const std::string& shown) {
  const std::string cannot = "cannot write '" + shown + "': ";
  if (name.empty() || name == "." || name == "..") {
    return Status::Error(cannot + "it is a directory, not a file name");
  }
  struct stat st {};
  if (::fstatat(folder.fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
    if (errno == ENOENT) return OkStatus();
    return Status::Error(cannot + std::strerror(errno));
  }
  if (S_ISLNK(st.st_mode)) {
    return Status::Error(cannot +
                         "it is a symbolic link (guidesim writes no file through a link: "
                         "remove it, or name the file it points to)");
  }
  if (const std::string kind = KindOf(st.st_mode); !kind.empty()) {
    return Status::Error(cannot + "it is " + kind + ", not a regular file");
  }
  if (const std::string what = ProtectedAs(IdOf(st)); !what.empty()) {
    return Status::Error(cannot + "it is " + what + " this run reads");
  }
  return OkStatus();
}

namespace {

// Where a path would be written: its folder's identity and its name, and the identity of the
// file there now (when there is one).
struct Place {
  bool folder_ok = false;
  FileId folder;
  std::string name;
  bool exists = false;
  FileId file;
};

Place PlaceOf(const std::string& path) {
  Place p;
  std::string folder;
  SplitPath(path, &folder, &p.name);
  struct stat st {};
  if (::stat(folder.empty() ? "." : folder.c_str(), &st) == 0) {
    p.folder_ok = true;
    p.folder = IdOf(st);
  }
  if (::stat(path.c_str(), &st) == 0) {  // through a link: the file it would reach
    p.exists = true;
    p.file = IdOf(st);
  }
  return p;
}

bool SameFile(const Place& a, const Place& b) {
  if (a.exists && b.exists && a.file == b.file) return true;
  return a.folder_ok && b.folder_ok && a.folder == b.folder && a.name == b.name;
}

}  // namespace

Status CheckDistinctFiles(const std::vector<NamedPath>& outputs,
                          const std::vector<NamedPath>& inputs) {
  std::vector<std::pair<const NamedPath*, Place>> seen;
  for (const NamedPath& in : inputs) {
    if (!in.path.empty()) seen.push_back({&in, PlaceOf(in.path)});
  }
  const size_t input_count = seen.size();
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) continue;
    Place place = PlaceOf(out.path);
    for (size_t k = 0; k < seen.size(); ++k) {
      if (!SameFile(seen[k].second, place)) continue;
      const NamedPath& other = *seen[k].first;
      if (k < input_count) {
        return Status::Error(out.option + " names " + other.option + " '" + other.path +
                             "', which this run reads: choose another file");
      }
      return Status::Error(other.option + " and " + out.option + " name one file ('" +
                           other.path + "', '" + out.path + "'): give each its own");
    }
    seen.push_back({&out, std::move(place)});
  }
  return OkStatus();
}

// ---------------------------------------------------------------------------- AtomicFile

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  std::string folder;
  SplitPath(path_, &folder, &name_);
}

AtomicFile::AtomicFile(const Folder& folder, std::string name)
    : path_(folder.PathOf(name)), name_(std::move(name)), folder_(&folder) {}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
    RemoveTemporary();
  }
}

void AtomicFile::RemoveTemporary() {
  if (folder_ && !tmp_.empty()) (void)::unlinkat(folder_->fd(), tmp_.c_str(), 0);
  tmp_.clear();
}

Status AtomicFile::Open() {
  if (file_) return Status::Error("cannot write '" + path_ + "': it is already open");
  if (!folder_) {
    std::string folder, name;
    SplitPath(path_, &folder, &name);
    if (Status s = own_.Open(folder); !s.ok()) return s.Prefixed("cannot write '" + path_ + "': ");
    folder_ = &own_;
  }
  if (Status s = CheckOutputTarget(*folder_, name_, path_); !s.ok()) return s;
  // A dot file of the final name (cut short: the name's limit is 255 bytes) and a random tag.
  const std::string stem = "." + name_.substr(0, std::min<size_t>(name_.size(), 200)) + ".tmp-";
  int fd = -1;
  for (int attempt = 0; attempt < 8 && fd < 0; ++attempt) {
    tmp_ = stem + RandomTag();
    fd = ::openat(folder_->fd(), tmp_.c_str(),
                  O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY, 0644);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    const std::string e = std::strerror(errno);
    tmp_.clear();
    return Status::Error("cannot write '" + path_ + "': " + e);
  }
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    const std::string e = std::strerror(errno);
    ::close(fd);
    RemoveTemporary();
    return Status::Error("cannot write '" + path_ + "': " + e);
  }
  return OkStatus();
}

Status AtomicFile::Commit() {
  if (!file_) return Status::Error("cannot write '" + path_ + "': file is not open");
  std::string error;
  if (std::ferror(file_) || std::fflush(file_) != 0) error = std::strerror(errno);
  if (std::fclose(file_) != 0 && error.empty()) error = std::strerror(errno);
  file_ = nullptr;
  // Checked again: the name may have become a link, a device or an input meanwhile.
  if (error.empty()) {
    if (Status s = CheckOutputTarget(*folder_, name_, path_); !s.ok()) {
      RemoveTemporary();
      return s;
    }
    if (::renameat(folder_->fd(), tmp_.c_str(), folder_->fd(), name_.c_str()) != 0) {
      error = std::strerror(errno);
    }
  }
  if (!error.empty()) {
    RemoveTemporary();
    return Status::Error("cannot write '" + path_ + "': " + error);
  }
  tmp_.clear();
  return OkStatus();
}

namespace {
Status WriteAll(AtomicFile& out, const std::string& bytes) {
  if (Status s = out.Open(); !s.ok()) return s;
  if (std::fwrite(bytes.data(), 1, bytes.size(), out.file()) != bytes.size()) {
    return Status::Error("cannot write '" + out.path() + "': " + std::strerror(errno));
  }
  return out.Commit();
}
}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  AtomicFile out(path);
  return WriteAll(out, bytes);
}

Status WriteFileAtomically(const Folder& folder, const std::string& name,
                           const std::string& bytes) {
  AtomicFile out(folder, name);
  return WriteAll(out, bytes);
}

// ---------------------------------------------------------------------------- FolderLock

FolderLock::~FolderLock() { Release(); }

Status FolderLock::Acquire(const std::string& folder, Mode mode, const std::string& file_name,
                           const std::string& what) {
  Folder f;
  const std::string subject = what.empty() ? "output folder '" + folder + "'" : what;
  if (Status s = f.Open(folder); !s.ok()) return s.Prefixed("cannot lock " + subject + ": ");
  return Acquire(f, mode, file_name, subject);
}

Status FolderLock::Acquire(const Folder& folder, Mode mode, const std::string& file_name,
                           const std::string& what) {
  Release();
  const std::string subject = what.empty() ? "output folder '" + folder.path() + "'" : what;
  const std::string path = folder.PathOf(file_name);
  const int fd = ::openat(folder.fd(), file_name.c_str(),
                          O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY, 0644);
  if (fd < 0) {
    return Status::Error("cannot lock " + subject + ": cannot open '" + path +
                         "': " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status::Error("cannot lock " + subject + ": '" + path + "' is not a regular file");
  }
  const bool exclusive = mode == Mode::kExclusive;
  if (::flock(fd, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
    const int e = errno;
    std::string holder;
    if (e == EWOULDBLOCK) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) holder += buf[i];
    }
    ::close(fd);
    if (e != EWOULDBLOCK) {
      return Status::Error("cannot lock " + subject + ": " + std::strerror(e));
    }
    // No process id: the holders are shared ones (the chunks of a farm render).
    return Status::Error(subject + " is in use by another guidesim" +
                         (holder.empty() ? std::string(exclusive ? " (a render or the chunks of a farm render)" : "")
                                         : " (process " + holder + ")") +
                         ": wait for it to finish, or choose another -o");
  }
  if (exclusive) {
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      const std::string e = std::strerror(errno);
      ::close(fd);
      return Status::Error("cannot lock " + subject + ": cannot write '" + path + "': " + e);
    }
  }
  dir_ = ::openat(folder.fd(), ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  name_ = file_name;
  fd_ = fd;
  exclusive_ = exclusive;
  return OkStatus();
}

bool FolderLock::Release(bool remove_file) {
  if (fd_ < 0) return true;
  bool removed = remove_file;
  if (remove_file && !exclusive_) {
    // Others may hold it too (the chunks of a farm render): delete it only if it can be taken
    // exclusively. A failed conversion may drop the shared lock first; it is released anyway.
    removed = ::flock(fd_, LOCK_EX | LOCK_NB) == 0;
  }
  if (removed) {
    if (dir_ >= 0) (void)::unlinkat(dir_, name_.c_str(), 0);  // while still holding the lock
  } else if (exclusive_) {
    // The process id goes with the lock: a later shared holder must not be named by it.
    if (::ftruncate(fd_, 0) != 0) {
      // Nothing to do: a stale id only makes a later message name a finished process.
    }
  }
  ::close(fd_);
  fd_ = -1;
  dir_.reset();
  return removed || !remove_file;
}

}  // namespace guidesim
