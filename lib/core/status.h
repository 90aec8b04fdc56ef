#pragma once
// The one error convention of lib/: a function that can fail returns a Status (results go
// through pointer out-parameters). A Status is either ok or an error with a message written
// for the user, e.g. "cannot read 'a.obj': no such file". Library code does not throw across
// its API for anything input or the system can cause; exceptions of the libraries we use
// (yaml-cpp, assimp, std) are caught inside the module that calls them and become a Status.
// Two things are not a Status:
//   - the errors of a scene file: Diagnostics (core/diagnostics.h), every error of the file
//     at once, each with its file:line:col; the loader returns them with the Model;
//   - a broken precondition, a bug of the caller that no input can cause (a spline of fewer
//     than 2 keys, which the loader never makes): std::invalid_argument.
#include <string>
#include <utility>

namespace guidesim {

class [[nodiscard]] Status {
 public:
  Status() = default;  // ok
  static Status Error(std::string message) {
    Status s;
    s.error_ = true;
    s.message_ = message.empty() ? std::string("unknown error") : std::move(message);
    return s;
  }
  bool ok() const { return !error_; }
  // The error's message; empty when ok.
  const std::string& message() const { return message_; }
  // The same error with `context` in front: "cannot write 'x.png': " + message.
  Status Prefixed(const std::string& context) const {
    return ok() ? *this : Error(context + message_);
  }

 private:
  bool error_ = false;
  std::string message_;
};

inline Status OkStatus() { return Status(); }

}  // namespace guidesim
