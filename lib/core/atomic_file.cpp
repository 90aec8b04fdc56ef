#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>

namespace guidesim {
namespace {
std::atomic<unsigned> g_counter{0};

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  tmp_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_counter++);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_.c_str());
  }
}

Status AtomicFile::Open() {
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) return Status::Error("cannot write '" + path_ + "': " + std::strerror(errno));
  return OkStatus();
}

Status AtomicFile::Commit() {
  if (!file_) return Status::Error("cannot write '" + path_ + "': file is not open");
  std::string error;
  if (std::ferror(file_) || std::fflush(file_) != 0) error = std::strerror(errno);
  if (std::fclose(file_) != 0 && error.empty()) error = std::strerror(errno);
  file_ = nullptr;
  if (error.empty() && std::rename(tmp_.c_str(), path_.c_str()) != 0) error = std::strerror(errno);
  if (!error.empty()) {
    std::remove(tmp_.c_str());
    return Status::Error("cannot write '" + path_ + "': " + error);
  }
  return OkStatus();
}

Status WriteFileAtomically(const std::string& path, const std::string& bytes) {
  AtomicFile out(path);
  if (Status s = out.Open(); !s.ok()) return s;
  if (std::fwrite(bytes.data(), 1, bytes.size(), out.file()) != bytes.size()) {
    return Status::Error("cannot write '" + path + "': " + std::strerror(errno));
  }
  return out.Commit();
}

FolderLock::~FolderLock() { Release(); }

Status FolderLock::Acquire(const std::string& folder, Mode mode, const std::string& file_name,
                           const std::string& what) {
  Release();
  const std::string subject = what.empty() ? "output folder '" + folder + "'" : what;
  path_ = (folder.empty() ? std::string(".") : folder) + "/" + file_name;
  const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    return Status::Error("cannot lock " + subject + ": cannot open '" + path_ +
                         "': " + std::strerror(errno));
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
      return Status::Error("cannot lock " + subject + ": cannot write '" + path_ + "': " + e);
    }
  }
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
    ::unlink(path_.c_str());  // while still holding the lock
  } else if (exclusive_) {
    // The process id goes with the lock: a later shared holder must not be named by it.
    if (::ftruncate(fd_, 0) != 0) {
      // Nothing to do: a stale id only makes a later message name a finished process.
    }
  }
  ::close(fd_);
  fd_ = -1;
  return removed || !remove_file;
}

}  // namespace guidesim
