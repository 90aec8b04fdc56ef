#include "core/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

namespace guidesim {
namespace {

// The system's message for `err`, in the words of the reasons above.
std::string ErrnoReason(int err) {
  if (err == ENOENT || err == ENOTDIR) return "no such file";
  if (err == EACCES || err == EPERM) return "permission denied";
  if (err == EISDIR) return "it is a directory";
  std::string s = std::strerror(err);
  if (!s.empty()) s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

// "64 MiB", "4 KiB", or "" when the limit is no whole number of either.
std::string Units(std::uint64_t bytes) {
  constexpr std::uint64_t kMiB = std::uint64_t{1} << 20, kKiB = std::uint64_t{1} << 10;
  if (bytes >= kMiB && bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  if (bytes >= kKiB && bytes % kKiB == 0) return std::to_string(bytes / kKiB) + " KiB";
  return "";
}

std::string Limit(std::uint64_t limit) {
  const std::string units = Units(limit);
  return "the limit of " + std::to_string(limit) + " bytes" +
         (units.empty() ? std::string() : " (" + units + ")");
}

// open(2) without blocking (a FIFO with no writer would block open itself), then fstat on the
// descriptor: a regular file's descriptor (back in blocking mode) in *fd and its size in
// *size, or an error (the reason) and *fd = -1.
Status OpenRegular(int dirfd, const std::string& path, int extra_flags, int* fd_out,
                   std::uint64_t* size) {
  *fd_out = -1;
  const int fd =
      ::openat(dirfd, path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY | extra_flags);
  if (fd < 0 && errno == ELOOP && (extra_flags & O_NOFOLLOW)) {
    return Status::Error("it is a symbolic link (guidesim reads no file of an output folder "
                         "through a link)");
  }
  if (fd < 0) return Status::Error(ErrnoReason(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return Status::Error(ErrnoReason(e));
  }
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISDIR(st.st_mode)    ? nullptr
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "a special file";
    ::close(fd);
    return Status::Error(kind ? std::string("it is not a regular file but ") + kind
                              : "it is a directory");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  *size = static_cast<std::uint64_t>(st.st_size);
  *fd_out = fd;
  return OkStatus();
}

}  // namespace

std::string TooLargeReason(std::uint64_t found, std::uint64_t limit) {
  return "it is " + std::to_string(found) + " bytes, more than " + Limit(limit);
}

Status ReadRegularFile(const std::string& path, std::uint64_t max_bytes, std::string* bytes) {
  return ReadRegularFileAt(AT_FDCWD, path, max_bytes, bytes, /*follow_links=*/true);
}

Status ReadRegularFileAt(int dirfd, const std::string& name, std::uint64_t max_bytes,
                         std::string* bytes, bool follow_links) {
  bytes->clear();
  std::uint64_t size = 0;
  int fd = -1;
  if (Status s = OpenRegular(dirfd, name, follow_links ? 0 : O_NOFOLLOW, &fd, &size); !s.ok()) {
    return s;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (size > max_bytes) return Status::Error(TooLargeReason(size, max_bytes));
  std::string reason;  // empty while the read goes well
  // The size fstat gave, then whatever the file grew by since (a file of /proc says 0), in
  // steps of 64 KiB, up to one byte past the limit.
  const std::uint64_t cap = max_bytes == UINT64_MAX ? max_bytes : max_bytes + 1;
  bytes->resize(static_cast<size_t>(size));
  size_t done = 0;
  for (;;) {
    if (done == bytes->size()) {
      if (bytes->size() >= cap) break;
      bytes->resize(static_cast<size_t>(std::min<std::uint64_t>(cap, bytes->size() + 65536)));
    }
    const ssize_t n = ::read(fd, bytes->data() + done, bytes->size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      reason = ErrnoReason(errno);
      break;
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  bytes->resize(done);
  if (reason.empty() && done > max_bytes) {
    reason = "it grew to more than " + Limit(max_bytes) + " while being read";
  }
  if (reason.empty()) return OkStatus();
  bytes->clear();
  return Status::Error(reason);
}

Status OpenRegularFile(const std::string& path, std::FILE** file) {
  *file = nullptr;
  std::uint64_t size = 0;
  int fd = -1;
  if (Status s = OpenRegular(AT_FDCWD, path, 0, &fd, &size); !s.ok()) return s;
  *file = ::fdopen(fd, "rb");
  if (!*file) {
    const int e = errno;
    ::close(fd);
    return Status::Error(ErrnoReason(e));
  }
  return OkStatus();
}

}  // namespace guidesim
