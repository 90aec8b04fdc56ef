#include "io/video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

extern char** environ;

namespace guidesim {
namespace {

namespace fs = std::filesystem;

std::string Extension(const std::string& path) { return fs::path(path).extension().string(); }

std::vector<std::string> Codec(const std::string& ext) {
  if (ext == ".mp4") {
    // yuv420p needs even sizes: pad by one pixel where needed.
    return {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast",
            "-crf", "18", "-pix_fmt", "yuv420p", "-movflags", "+faststart"};
  }
  if (ext == ".webm") {
    return {"-c:v", "libvpx-vp9", "-deadline", "realtime", "-cpu-used", "8", "-b:v", "0",
            "-crf", "32"};
  }
  return {"-filter_complex", "split[a][b];[a]palettegen[p];[b][p]paletteuse"};  // .gif
}

// "exited with status 1", "was killed by signal 9".
std::string StatusText(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "failed (wait status " + std::to_string(status) + ")";
}

}  // namespace

bool VideoWriter::SupportedExtension(const std::string& path) {
  const std::string ext = Extension(path);
  return ext == ".mp4" || ext == ".webm" || ext == ".gif";
}

std::string VideoWriter::FindFfmpeg() {
  const char* env = std::getenv("PATH");
  std::stringstream dirs(env ? env : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / "ffmpeg";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return {};
}

Status VideoWriter::CheckFolder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  const fs::path dir = parent.empty() ? fs::path(".") : parent;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) {
    return Status::Error("--video: the folder of '" + path + "', '" + dir.string() +
                         "', does not exist (guidesim creates the frame folder, not the video's)");
  }
  if (!fs::is_directory(st))
    return Status::Error("--video: '" + dir.string() + "' is not a folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    return Status::Error("--video: cannot write into '" + dir.string() +
                         "': " + std::strerror(errno));
  }
  return OkStatus();
}

std::string VideoWriter::ReadLog() const {
  std::string s;
  if (log_fd_ < 0) return s;
  char buf[4096];
  // The first 4 KiB is plenty: ffmpeg's first error line says why.
  const ssize_t n = ::pread(log_fd_, buf, sizeof buf, 0);
  if (n > 0) s.assign(buf, static_cast<size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  return s;
}

VideoWriter::~VideoWriter() {
  if (pipe_) {  // abandoned (an error elsewhere): stop ffmpeg, keep no partial video
    std::fclose(pipe_);
    ::kill(pid_, SIGTERM);
    Wait();
    out_.reset();  // removes the temporary file
  }
  if (log_fd_ >= 0) ::close(log_fd_);
}

int VideoWriter::Wait() {
  int status = 0;
  if (pid_ <= 0) return status;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return status;
}

Status VideoWriter::Open(const std::string& path, int width, int height, double fps) {
  if (pipe_) return Status::Error("video is already open");
  const std::string ffmpeg = FindFfmpeg();
  if (ffmpeg.empty()) {
    return Status::Error(
        "--video needs the ffmpeg program, and there is none on PATH (Debian package "
        "ffmpeg; scripts/install-deps.sh installs it)");
  }
  path_ = path;
  width_ = width;
  height_ = height;
  // The one safe writer makes the temporary file (unpredictable name, no link followed, the
  // final name checked); ffmpeg writes it through the descriptor it inherits as fd 3, so it
  // never opens a name in the folder itself.
  out_ = std::make_unique<AtomicFile>(path);
  if (Status s = out_->Open(); !s.ok()) {
    out_.reset();
    return s;
  }
  const std::string ext = Extension(path);
  const std::string format = ext == ".mp4" ? "mp4" : ext == ".webm" ? "webm" : "gif";
  if (log_fd_ < 0) {
    std::string tmpl = (fs::temp_directory_path() / "guidesim-ffmpeg-XXXXXX").string();
    log_fd_ = ::mkostemp(tmpl.data(), O_CLOEXEC);
    if (log_fd_ < 0) {
      return Status::Error("cannot make a log file for ffmpeg in '" +
                           fs::temp_directory_path().string() + "': " + std::strerror(errno));
    }
    ::unlink(tmpl.c_str());
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error",
                                   "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
                                   std::to_string(width) + "x" + std::to_string(height), "-r",
                                   rate, "-i", "-"};
  for (std::string& a : Codec(ext)) args.push_back(std::move(a));
  args.push_back("-f");
  args.push_back(format);
  args.push_back("file:/proc/self/fd/3");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return Status::Error("cannot start ffmpeg: " + std::string(std::strerror(errno)));
  // ffmpeg reads the frames on its stdin and writes its messages into the log; SIGPIPE,
  // which guidesim ignores, is back to the default for it.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd_, 2);
  posix_spawn_file_actions_adddup2(&actions, out_->fd(), 3);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  const int e = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fds[0]);
  if (e != 0) {
    ::close(fds[1]);
    pid_ = -1;
    return Status::Error("cannot start ffmpeg '" + ffmpeg + "': " + std::strerror(e));
  }
  pipe_ = ::fdopen(fds[1], "w");
  if (!pipe_) {
    ::close(fds[1]);
    Wait();
    return Status::Error("cannot start ffmpeg: " + std::string(std::strerror(errno)));
  }
  return OkStatus();
}

Status VideoWriter::Write(const Image& image) {
  if (!pipe_) return Status::Error("video is not open");
  if (image.width != width_ || image.height != height_)
    return Status::Error("video frame of the wrong size");
  if (std::fwrite(image.rgb.data(), 1, image.rgb.size(), pipe_) != image.rgb.size()) {
    // ffmpeg has gone (or is going): wait for it, so its log is complete, and say why.
    const std::string write_error = std::strerror(errno);
    std::fclose(pipe_);
    pipe_ = nullptr;
    const int status = Wait();
    out_.reset();
    const std::string why = ReadLog();
    return Status::Error(
        "ffmpeg stopped taking frames for '" + path_ +
        "': " + (why.empty() ? "ffmpeg " + StatusText(status) + " (" + write_error + ")" : why));
  }
  return OkStatus();
}

Status VideoWriter::Close() {
  if (!pipe_) return Status::Error("video is not open");
  const bool flushed = std::fclose(pipe_) == 0;
  pipe_ = nullptr;
  const int status = Wait();
  if (!flushed || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = ReadLog();
    out_.reset();
    return Status::Error("ffmpeg failed writing '" + path_ +
                         "': " + (why.empty() ? "ffmpeg " + StatusText(status) : why));
  }
  Status committed = out_->Commit();
  out_.reset();
  return committed;
}

}  // namespace guidesim
