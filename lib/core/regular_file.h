#pragma once
// Reading input files safely: only a regular file (symbolic links followed), opened without
// blocking and checked with fstat on the open descriptor (no race between a check and the
// open), read with a size limit. A FIFO (which would block), a device such as /dev/zero (which
// never ends), a socket or a directory is refused at once, without a read.
//
// The functions' errors give only the REASON, never the path, so that each caller keeps its own
// wording around it ("cannot read the scene file: REASON", "mesh 'x' cannot be read as a
// mesh (REASON)", "cannot read 'PATH': REASON"). The reasons:
//   "no such file", "permission denied", "it is a directory",
//   "it is not a regular file but a FIFO" (a character device, a block device, a socket,
//     a special file),
//   "it is N bytes, more than the limit of M bytes (K MiB)",
//   "it grew to more than the limit of M bytes (K MiB) while being read",
//   else the system's message (lower case), e.g. "too many levels of symbolic links".
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/status.h"

namespace guidesim {

// Reads the whole of `path` into *bytes if it is a regular file of at most `max_bytes`. The
// size fstat gives is checked first; the file is then read to its end (past that size if it
// grew since), but never past `max_bytes`. On an error, its message is the reason (and
// *bytes is empty).
Status ReadRegularFile(const std::string& path, std::uint64_t max_bytes, std::string* bytes);

// The same for the file `name` of the folder open as `dirfd` (a name relative to it). Unless
// follow_links, a symbolic link is refused ("it is a symbolic link ..."): for the files of an
// output folder, which others may be able to write (docs/security.md).
Status ReadRegularFileAt(int dirfd, const std::string& name, std::uint64_t max_bytes,
                         std::string* bytes, bool follow_links);

// Opens `path` for reading (a stream, no size limit) only if it is a regular file: the stream
// in *file (the caller closes it), or an error whose message is the reason (*file nullptr).
Status OpenRegularFile(const std::string& path, std::FILE** file);

// "it is N bytes, more than the limit of M bytes (K MiB)": the reason ReadRegularFile gives
// for a file over its limit, for callers that check bytes they got another way.
std::string TooLargeReason(std::uint64_t found, std::uint64_t limit);

}  // namespace guidesim
