#include "io/mesh_isolation.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <new>
#include <vector>

#include "io/mesh.h"

// Address-space limits and AddressSanitizer do not mix (its shadow memory is terabytes of
// reserved address space): under ASan the child has a time budget only.
#if defined(__SANITIZE_ADDRESS__)
#define GUIDESIM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GUIDESIM_ASAN 1
#endif
#endif

namespace guidesim {
namespace {

// The child's answer on the pipe: u64 error length (0: ok), error bytes, u64 vertex count, the
// vertices (3 doubles each), u64 triangle count, the triangles (3 int32 each). Native byte
// order: both ends are this process image.
void Put(std::string* out, std::uint64_t n) { out->append(reinterpret_cast<const char*>(&n), 8); }

std::string Serialize(const Status& status, const TriMesh& mesh) {
  const std::string& error = status.message();  // empty when ok
  std::string s;
  Put(&s, error.size());
  s += error;
  Put(&s, mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) {
    const double xyz[3] = {v.x(), v.y(), v.z()};
    s.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  }
  Put(&s, mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const std::int32_t abc[3] = {t[0], t[1], t[2]};
    s.append(reinterpret_cast<const char*>(abc), sizeof abc);
  }
  return s;
}

// Reads what Serialize wrote: the child's status in *status and its mesh; false when the bytes
// are short (the child died while writing).
bool Deserialize(const std::string& s, Status* status, TriMesh* mesh) {
  size_t at = 0;
  auto get = [&](std::uint64_t* n) {
    if (s.size() - at < 8) return false;
    std::memcpy(n, s.data() + at, 8);
    at += 8;
    return true;
  };
  std::uint64_t n = 0;
  if (!get(&n) || s.size() - at < n) return false;
  *status = n == 0 ? OkStatus() : Status::Error(s.substr(at, n));
  at += n;
  if (!get(&n) || (s.size() - at) / 24 < n) return false;
  mesh->vertices.resize(n);
  for (Vec3& v : mesh->vertices) {
    double xyz[3];
    std::memcpy(xyz, s.data() + at, sizeof xyz);
    at += sizeof xyz;
    v = Vec3(xyz[0], xyz[1], xyz[2]);
  }
  if (!get(&n) || (s.size() - at) / 12 < n) return false;
  mesh->triangles.resize(n);
  for (auto& t : mesh->triangles) {
    std::int32_t abc[3];
    std::memcpy(abc, s.data() + at, sizeof abc);
    at += sizeof abc;
    t = {abc[0], abc[1], abc[2]};
  }
  return at == s.size();
}

bool WriteAll(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<size_t>(w);
  }
  return true;
}

std::string SignalText(int sig) {
  const char* name = sig == SIGSEGV   ? "SIGSEGV"
                     : sig == SIGABRT ? "SIGABRT"
                     : sig == SIGBUS  ? "SIGBUS"
                     : sig == SIGFPE  ? "SIGFPE"
                     : sig == SIGILL  ? "SIGILL"
                     : sig == SIGKILL ? "SIGKILL"
                                      : nullptr;
  return "signal " + std::to_string(sig) + (name ? std::string(", ") + name : std::string());
}

std::string Gigabytes(std::size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GB", static_cast<double>(bytes) / 1e9);
  return buf;
}

}  // namespace

Status RunMeshReaderIsolated(const std::function<Status(TriMesh*)>& read, TriMesh* out,
                             const MeshIsolation& limits) {
  *out = TriMesh{};
  if (!limits.isolate) return read(out);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return Status::Error(std::string("cannot be read: cannot start the mesh reader (") +
                         std::strerror(errno) + ")");
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return Status::Error(std::string("cannot be read: cannot start the mesh reader (") +
                         std::strerror(errno) + ")");
  }
  if (pid == 0) {  // the child: read, answer, leave without running the parent's exit handlers
    ::close(fds[0]);
#ifndef GUIDESIM_ASAN
    const rlimit as{limits.memory_bytes, limits.memory_bytes};
    ::setrlimit(RLIMIT_AS, &as);
#endif
    Status result;
    TriMesh mesh;
    try {
      result = read(&mesh);
    } catch (const std::bad_alloc&) {
      result = Status::Error("cannot be read: the mesh reader needs more than the limit of " +
                             Gigabytes(limits.memory_bytes) + " of memory for it");
      mesh = TriMesh{};
    } catch (const std::exception& e) {
      result = Status::Error(std::string("cannot be read (") + e.what() + ")");
      mesh = TriMesh{};
    }
    std::string answer;
    try {
      answer = Serialize(result, mesh);
    } catch (const std::bad_alloc&) {
      answer =
          Serialize(Status::Error("cannot be read: the mesh reader needs more than the limit of " +
                                  Gigabytes(limits.memory_bytes) + " of memory for it"),
                    TriMesh{});
    }
    ::_exit(WriteAll(fds[1], answer) ? 0 : 3);
  }
  ::close(fds[1]);
  // The parent: collect the answer until the child closes the pipe or the budget runs out.
  std::string answer;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(limits.seconds > 0 ? limits.seconds : 60);
  char buf[1 << 16];
  for (;;) {
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min(left * 1000 + 1, 60000.0)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // re-check the deadline
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;  // the child closed its end (done or dead)
    answer.append(buf, static_cast<size_t>(r));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    char secs[32];
    std::snprintf(secs, sizeof secs, "%g", limits.seconds > 0 ? limits.seconds : 60);
    return Status::Error(
        std::string("cannot be read: the mesh reader (assimp) did not finish within ") + secs +
        " s, the limit for one file");
  }
  if (WIFSIGNALED(status)) {
    return Status::Error("cannot be read: the mesh reader (assimp) crashed on this file (" +
                         SignalText(WTERMSIG(status)) +
                         "); it is damaged or not a mesh of its format");
  }
  Status result;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !Deserialize(answer, &result, out)) {
    *out = TriMesh{};
    return Status::Error("cannot be read: the mesh reader stopped without an answer (exit status " +
                         std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
  if (!result.ok()) *out = TriMesh{};
  return result;
}

// The default time budget: 60 s, plus 1 s per MiB of input (reading 512 MiB of OBJ text takes
// minutes; a hang on a few bytes is cut after a minute).
MeshIsolation WithBudget(MeshIsolation limits, double bytes) {
  if (limits.seconds <= 0) limits.seconds = 60 + bytes / (1 << 20);
  return limits;
}

Status ReadMeshFileIsolated(const std::string& path, const Vec3& scale, TriMesh* out,
                            const MeshIsolation& limits) {
  struct stat st {};
  const double bytes = ::stat(path.c_str(), &st) == 0 ? static_cast<double>(st.st_size) : 0.0;
  return RunMeshReaderIsolated([&](TriMesh* mesh) { return ReadMeshFile(path, scale, mesh); },
                               out, WithBudget(limits, bytes));
}

Status ReadMeshFromMemoryIsolated(const std::string& bytes, const std::string& extension,
                                  const Vec3& scale, TriMesh* out, const MeshIsolation& limits) {
  return RunMeshReaderIsolated(
      [&](TriMesh* mesh) { return ReadMeshFromMemory(bytes, extension, scale, mesh); }, out,
      WithBudget(limits, static_cast<double>(bytes.size())));
}

}  // namespace guidesim
