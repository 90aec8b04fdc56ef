#pragma once
// An owned POSIX file descriptor: closed on destruction or reset (which also releases any
// flock held through it), moved not copied. Reads as the int it holds.
#include <unistd.h>

#include <utility>

namespace guidesim {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  // Takes ownership of fd (closing the one held before).
  UniqueFd& operator=(int fd) {
    reset();
    fd_ = fd;
    return *this;
  }
  operator int() const { return fd_; }  // NOLINT: reads as the descriptor
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

}  // namespace guidesim
