#include "cache/cache.h"

#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <utility>

#include "cache/crc32.h"
#include "cache/snapshot_codec.h"

namespace guidesim {
namespace {

using cache_detail::ByteReader;
using cache_detail::ByteWriter;
using cache_detail::Crc32;

// Record framing (docs/cache-format.md, "Records").
constexpr char kRecordMagic[4] = {'G', 'R', 'E', 'C'};
constexpr char kFileMagic[8] = {'G', 'S', 'I', 'M', 'C', 'A', 'C', 'H'};
constexpr std::uint64_t kRecordHeaderBytes = 20;  // magic, type, length, header CRC
constexpr std::uint64_t kRecordTrailerBytes = 4;  // CRC of type, length and payload
constexpr std::uint32_t kHeaderRecord = 1;
constexpr std::uint32_t kFrameRecord = 2;
constexpr std::uint32_t kCheckpointRecord = 3;
constexpr std::uint32_t kEndRecord = 4;
// The first bytes of every cache of every version: record header of the header record (its
// length and header CRC vary), the file magic and the format version.
constexpr std::uint64_t kPreambleBytes = kRecordHeaderBytes + 8 + 4;
// The header payload: magic, version, build id (length + bytes), hash, fps, 3 counts.
constexpr std::uint64_t kMaxHeaderPayload = 8 + 4 + 4 + kMaxBuildIdBytes + 8 * 5;
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;  // streamed checksum reads

const char* RecordName(std::uint32_t type) {
  switch (type) {
    case kHeaderRecord:
      return "the header record";
    case kFrameRecord:
      return "a frame record";
    case kCheckpointRecord:
      return "a checkpoint record";
    case kEndRecord:
      return "the end record";
    default:
      return "a record of unknown type";
  }
}

std::string Hex16(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = digits[v & 15];
  return s;
}

std::string Num(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Reason(int e) {
  switch (e) {
    case ENOENT:
      return "no such file";
    case EACCES:
      return "permission denied";
    case EISDIR:
      return "it is a directory";
    default:
      return std::strerror(e);
  }
}

// Opens a regular file without blocking (a FIFO is refused, not waited on). -1 and the
// reason on failure.
int OpenRegular(const std::string& path, int flags, std::string* reason, int dirfd = AT_FDCWD) {
  const int fd = ::openat(dirfd, path.c_str(), flags | O_NONBLOCK | O_CLOEXEC | O_NOCTTY, 0644);
  if (fd < 0) {
    *reason = Reason(errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    *reason = Reason(errno);
    ::close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    *reason = S_ISDIR(st.st_mode)    ? "it is a directory"
              : S_ISFIFO(st.st_mode) ? "it is not a regular file but a FIFO"
                                     : "it is not a regular file";
    ::close(fd);
    return -1;
  }
  const int fl = ::fcntl(fd, F_GETFL);
  if (fl >= 0) (void)::fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  return fd;
}

// Takes the writer's exclusive lock without waiting.
Status LockForWriting(int fd, const std::string& path) {
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return OkStatus();
  if (errno == EWOULDBLOCK) {
    return Status::Error("cache '" + path +
                         "' is being written by another process (it holds the file's lock): "
                         "wait for it to finish, or choose another cache file");
  }
  return Status::Error("cannot lock cache '" + path + "': " + std::strerror(errno));
}

// Reads up to n bytes at offset; the count read (less at the end of the file), -1 on error.
long long PRead(int fd, std::uint64_t offset, void* buf, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t r =
        ::pread(fd, static_cast<char*>(buf) + done, n - done, static_cast<off_t>(offset + done));
    if (r < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (r == 0) break;
    done += static_cast<std::size_t>(r);
  }
  return static_cast<long long>(done);
}

bool PWrite(int fd, std::uint64_t offset, const char* data, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pwrite(fd, data + done, n - done, static_cast<off_t>(offset + done));
    if (r < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (r == 0) {
      errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(r);
  }
  return true;
}

Status FileSize(int fd, const std::string& path, std::uint64_t* size) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    return Status::Error("cannot read cache '" + path + "': " + std::strerror(errno));
  }
  *size = static_cast<std::uint64_t>(st.st_size);
  return OkStatus();
}

// The 20 bytes before a payload.
std::string RecordHeader(std::uint32_t type, std::uint64_t length) {
  std::string h;
  ByteWriter w(&h);
  w.Bytes(std::string_view(kRecordMagic, 4));
  w.U32(type);
  w.U64(length);
  w.U32(Crc32(0, std::string_view(h).substr(4, 12)));
  return h;
}

struct ParsedRecordHeader {
  bool magic_ok = false;
  bool crc_ok = false;
  std::uint32_t type = 0;
  std::uint64_t length = 0;
  std::uint32_t crc_start = 0;  // CRC of type and length, where the trailer's CRC starts
};

ParsedRecordHeader ParseRecordHeader(std::string_view h) {
  ParsedRecordHeader p;
  p.magic_ok = h.substr(0, 4) == std::string_view(kRecordMagic, 4);
  ByteReader r(h.substr(4));
  std::uint32_t crc = 0;
  (void)r.U32(&p.type);
  (void)r.U64(&p.length);
  (void)r.U32(&crc);
  p.crc_start = Crc32(0, h.substr(4, 12));
  p.crc_ok = crc == p.crc_start;
  return p;
}

std::string Trailer(std::uint32_t crc) {
  std::string t;
  ByteWriter(&t).U32(crc);
  return t;
}

Status ValidateIdentity(const CacheIdentity& id, std::int64_t checkpoint_every) {
  if (id.build_id.size() > kMaxBuildIdBytes) {
    return Status::Error("the build id is " + std::to_string(id.build_id.size()) +
                         " bytes, more than the limit of " + std::to_string(kMaxBuildIdBytes) +
                         " bytes");
  }
  if (!(id.fps > 0) || id.fps > 1e9) {  // NaN fails the first test
    return Status::Error("the fps is " + Num(id.fps) + ", not a positive number");
  }
  if (id.frame_count < 1 || id.frame_count > kMaxCacheFrames) {
    return Status::Error("the frame count is " + std::to_string(id.frame_count) + ", outside 1.." +
                         std::to_string(kMaxCacheFrames));
  }
  if (id.body_count < 0 || id.body_count > kMaxCacheBodies) {
    return Status::Error("the body count is " + std::to_string(id.body_count) +
                         ", outside the limit of 0.." + std::to_string(kMaxCacheBodies));
  }
  if (checkpoint_every < 0 || checkpoint_every > kMaxCacheFrames) {
    return Status::Error("the checkpoint interval is " + std::to_string(checkpoint_every) +
                         " frames, outside 0.." + std::to_string(kMaxCacheFrames));
  }
  return OkStatus();
}

std::string HeaderPayload(const CacheIdentity& id, int checkpoint_every) {
  std::string p;
  ByteWriter w(&p);
  w.Bytes(std::string_view(kFileMagic, 8));
  w.U32(kCacheFormatVersion);
  w.U32(static_cast<std::uint32_t>(id.build_id.size()));
  w.Bytes(id.build_id);
  w.U64(id.scene_hash);
  w.F64(id.fps);
  w.I64(id.frame_count);
  w.I64(id.body_count);
  w.I64(checkpoint_every);
  return p;
}

// Whether the first n bytes of a file (n < kPreambleBytes or not) can be the start of a
// guidesim cache of any version: record marker, type 1, and the file magic.
bool LooksLikeCacheStart(std::string_view b) {
  const std::string_view want_head("GREC\x01\x00\x00\x00", 8);
  const std::size_t n1 = std::min<std::size_t>(b.size(), 8);
  if (b.substr(0, n1) != want_head.substr(0, n1)) return false;
  if (b.size() > kRecordHeaderBytes) {
    const std::size_t n2 = std::min<std::size_t>(b.size() - kRecordHeaderBytes, 8);
    if (b.substr(kRecordHeaderBytes, n2) != std::string_view(kFileMagic, n2)) return false;
  }
  return true;
}

// Where the zeros that end the file begin, searched back from its end to `from`: `size` when
// its last byte is not zero, `from` when every byte from there on is.
Status ZerosToEnd(int fd, const std::string& path, std::uint64_t from, std::uint64_t size,
                  std::uint64_t* start) {
  std::string buf;
  for (*start = size; *start > from;) {
    const std::size_t n =
        static_cast<std::size_t>(std::min<std::uint64_t>(kChunkBytes, *start - from));
    buf.resize(n);
    const long long got = PRead(fd, *start - n, buf.data(), n);
    if (got < 0) return Status::Error("cannot read cache '" + path + "': " + std::strerror(errno));
    if (got != static_cast<long long>(n)) {
      return Status::Error("cache '" + path +
                           "' changed while being read (it became shorter): open it again");
    }
    const auto last = std::find_if(buf.rbegin(), buf.rend(), [](char c) { return c != 0; });
    *start -= static_cast<std::uint64_t>(last - buf.rbegin());
    if (last != buf.rend()) break;
  }
  return OkStatus();
}

void SyncParentFolder(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  const int dfd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;
  (void)::fsync(dfd);
  ::close(dfd);
}

}  // namespace

// ---------------------------------------------------------------------------- CacheReader


Status CacheReader::Open(const std::string& path, const CacheIdentity& expected, CacheReader* out) {
  return OpenImpl(path, &expected, false, out);
}

Status CacheReader::Inspect(const std::string& path, CacheReader* out) {
  return OpenImpl(path, nullptr, false, out);
}

Status CacheReader::OpenImpl(const std::string& path, const CacheIdentity* expected,
                             bool for_writing, CacheReader* out) {
  CacheReader r;
  r.path_ = path;
  const std::string cache = "cache '" + path + "'";
  const std::string again = ": simulate it again";
  std::string reason;
  r.fd_ = OpenRegular(path, for_writing ? O_RDWR : O_RDONLY, &reason);
  if (r.fd_ < 0) return Status::Error("cannot read " + cache + ": " + reason);
  if (for_writing) {
    if (Status st = LockForWriting(r.fd_, path); !st.ok()) return st;
  }
  std::uint64_t size = 0;
  if (Status st = FileSize(r.fd_, path, &size); !st.ok()) return st;
  if (size == 0) return Status::Error(cache + " is empty" + again);

  // The preamble: what every version shares.
  std::string pre(static_cast<std::size_t>(std::min<std::uint64_t>(size, kPreambleBytes)), '\0');
  if (PRead(r.fd_, 0, pre.data(), pre.size()) != static_cast<long long>(pre.size())) {
    return Status::Error("cannot read " + cache + ": " + std::strerror(errno));
  }
  if (!LooksLikeCacheStart(pre)) {
    return Status::Error("'" + path +
                         "' is not a guidesim cache (it does not start with "
                         "a cache header)");
  }
  const std::string truncated_header = cache + " ends inside its header (" + std::to_string(size) +
                                       " bytes): its simulate was interrupted as it began" + again;
  if (pre.size() < kPreambleBytes) return Status::Error(truncated_header);
  std::uint32_t version = 0;
  (void)ByteReader(std::string_view(pre).substr(kRecordHeaderBytes + 8)).U32(&version);
  if (version != kCacheFormatVersion) {
    return Status::Error(cache + " has format version " + std::to_string(version) +
                         ", this guidesim reads version " + std::to_string(kCacheFormatVersion) +
                         again);
  }
  const std::string corrupt = cache + " is corrupted: the header record at byte 0: ";
  const ParsedRecordHeader h = ParseRecordHeader(pre);
  if (!h.crc_ok) return Status::Error(corrupt + "checksum mismatch" + again);
  if (h.length > kMaxHeaderPayload) {
    return Status::Error(corrupt + "its payload is " + std::to_string(h.length) +
                         " bytes, more than the limit of " + std::to_string(kMaxHeaderPayload) +
                         " bytes" + again);
  }
  const std::uint64_t extent = kRecordHeaderBytes + h.length + kRecordTrailerBytes;
  if (extent > size) return Status::Error(truncated_header);
  std::string payload(static_cast<std::size_t>(h.length), '\0');
  char trailer[4];
  if (PRead(r.fd_, kRecordHeaderBytes, payload.data(), payload.size()) !=
          static_cast<long long>(payload.size()) ||
      PRead(r.fd_, kRecordHeaderBytes + h.length, trailer, 4) != 4) {
    return Status::Error("cannot read " + cache + ": " + std::strerror(errno));
  }
  std::uint32_t crc = 0;
  (void)ByteReader(std::string_view(trailer, 4)).U32(&crc);
  if (crc != Crc32(h.crc_start, payload)) {
    return Status::Error(corrupt + "checksum mismatch" + again);
  }
  ByteReader p(payload);
  std::string_view magic, build;
  std::uint32_t build_len = 0;
  std::int64_t checkpoint_every = 0;
  CacheIdentity id;
  bool ok = p.Bytes(8, &magic) && p.U32(&version) && p.U32(&build_len);
  if (ok && build_len > kMaxBuildIdBytes) {
    return Status::Error(corrupt + "its build id is " + std::to_string(build_len) +
                         " bytes, more than the limit of " + std::to_string(kMaxBuildIdBytes) +
                         " bytes" + again);
  }
  ok = ok && p.Bytes(build_len, &build) && p.U64(&id.scene_hash) && p.F64(&id.fps) &&
       p.I64(&id.frame_count) && p.I64(&id.body_count) && p.I64(&checkpoint_every);
  if (!ok || p.remaining() != 0) {
    return Status::Error(corrupt + "its payload has the wrong length" + again);
  }
  id.build_id = std::string(build);
  if (Status st = ValidateIdentity(id, checkpoint_every); !st.ok()) {
    return Status::Error(corrupt + st.message() + again);
  }
  r.identity_ = std::move(id);
  r.checkpoint_every_ = static_cast<int>(checkpoint_every);
  r.header_end_ = r.scan_offset_ = extent;
  r.records_ = 1;

  if (expected) {
    const CacheIdentity& e = *expected;
    const CacheIdentity& f = r.identity_;
    if (e.scene_hash != f.scene_hash) {
      return Status::Error(cache + " was made from another scene (scene hash " +
                           Hex16(f.scene_hash) + ", this scene " + Hex16(e.scene_hash) + ")" +
                           again);
    }
    if (e.build_id != f.build_id) {
      return Status::Error(cache + " was made by another build of guidesim (build '" + f.build_id +
                           "', this build '" + e.build_id + "')" + again);
    }
    if (std::bit_cast<std::uint64_t>(e.fps) != std::bit_cast<std::uint64_t>(f.fps) ||
        e.frame_count != f.frame_count || e.body_count != f.body_count) {
      auto shape = [](const CacheIdentity& i) {
        return std::to_string(i.frame_count) + " frames at " + Num(i.fps) + " fps with " +
               std::to_string(i.body_count) + " bodies";
      };
      return Status::Error(cache + " was made for " + shape(f) + ", this scene has " + shape(e) +
                           again);
    }
  }
  if (Status st = r.Scan(); !st.ok()) return st;
  *out = std::move(r);
  return OkStatus();
}

Status CacheReader::Refresh() {
  if (fd_ < 0) return Status::Error("cache reader is not open");
  return Scan();
}

Status CacheReader::Scan() {
  const std::string cache = "cache '" + path_ + "'";
  const std::string again = ": simulate it again";
  std::uint64_t size = 0;
  if (Status st = FileSize(fd_, path_, &size); !st.ok()) return st;
  torn_.clear();
  std::string payload;
  while (scan_offset_ < size) {
    const std::uint64_t off = scan_offset_;
    const std::uint64_t rem = size - off;
    const std::string where =
        "record " + std::to_string(records_) + " at byte " + std::to_string(off);
    auto corrupt = [&](const std::string& what) {
      return Status::Error(cache + " is corrupted: " + where + ": " + what + again);
    };
    if (complete_) return corrupt("data after the end record");
    auto read_exact = [&](std::uint64_t at, char* buf, std::size_t n) -> Status {
      const long long got = PRead(fd_, at, buf, n);
      if (got == static_cast<long long>(n)) return OkStatus();
      if (got < 0) return Status::Error("cannot read " + cache + ": " + std::strerror(errno));
      return Status::Error(cache + " changed while being read (it became shorter): open it again");
    };
    char hb[kRecordHeaderBytes];
    const std::size_t hn = static_cast<std::size_t>(std::min(rem, kRecordHeaderBytes));
    if (Status st = read_exact(off, hb, hn); !st.ok()) return st;
    const std::string_view head(hb, hn);
    const std::size_t mn = std::min<std::size_t>(hn, 4);
    // Damage from which zeros run to the end of the file is a crash's torn tail (ZeroedTail).
    bool zeroed = false;
    auto zeroed_from = [&](std::uint64_t end, const KnownBytes& known) {
      return ZeroedTail(off, end, size, known, &zeroed);
    };
    if (head.substr(0, mn) != std::string_view(kRecordMagic, mn)) {
      if (Status st = zeroed_from(off + mn, {off, head.substr(0, mn), {kRecordMagic, mn}});
          !st.ok()) {
        return st;
      }
      if (zeroed) break;
      return corrupt("no record marker");
    }
    if (hn < kRecordHeaderBytes) {
      torn_ = where + " is cut short inside its record header";
      break;
    }
    const ParsedRecordHeader h = ParseRecordHeader(head);
    if (!h.crc_ok) {
      const std::string crc = Trailer(h.crc_start);  // of bytes 4..15, stored at 16..19
      if (Status st = zeroed_from(off + kRecordHeaderBytes, {off + 16, head.substr(16, 4), crc});
          !st.ok()) {
        return st;
      }
      if (zeroed) break;
      return corrupt("record header checksum mismatch");
    }
    if (h.type != kFrameRecord && h.type != kCheckpointRecord && h.type != kEndRecord) {
      return corrupt("unknown record type " + std::to_string(h.type));
    }
    const std::string what = RecordName(h.type);
    if (h.length > kMaxRecordPayloadBytes) {
      return corrupt(what + " declares a payload of " + std::to_string(h.length) +
                     " bytes, more than the limit of " + std::to_string(kMaxRecordPayloadBytes) +
                     " bytes (1 GiB)");
    }
    const std::uint64_t extent = kRecordHeaderBytes + h.length + kRecordTrailerBytes;
    if (extent > rem) {
      torn_ = where + " (" + what + ") is cut short: " + std::to_string(rem) + " of its " +
              std::to_string(extent) + " bytes are there";
      break;
    }
    // The payload: kept whole for frames and the end record, streamed for checkpoints
    // (their first 8 bytes kept).
    std::uint32_t crc = h.crc_start;
    if (h.type != kCheckpointRecord) {
      payload.resize(static_cast<std::size_t>(h.length));  // within the file: checked above
      if (Status st = read_exact(off + kRecordHeaderBytes, payload.data(), payload.size());
          !st.ok()) {
        return st;
      }
      crc = Crc32(crc, payload);
    } else {
      payload.clear();
      std::string chunk;
      for (std::uint64_t done = 0; done < h.length;) {
        const std::size_t n =
            static_cast<std::size_t>(std::min<std::uint64_t>(kChunkBytes, h.length - done));
        chunk.resize(n);
        if (Status st = read_exact(off + kRecordHeaderBytes + done, chunk.data(), n); !st.ok()) {
          return st;
        }
        crc = Crc32(crc, chunk);
        if (payload.size() < 8)
          payload.append(chunk, 0, std::min<std::size_t>(8 - payload.size(), n));
        done += n;
      }
    }
    char tb[4];
    if (Status st = read_exact(off + kRecordHeaderBytes + h.length, tb, 4); !st.ok()) return st;
    std::uint32_t want = 0;
    (void)ByteReader(std::string_view(tb, 4)).U32(&want);
    if (want != crc) {
      const std::string computed = Trailer(crc);
      const std::uint64_t trailer_at = off + kRecordHeaderBytes + h.length;
      if (Status st = zeroed_from(off + extent, {trailer_at, {tb, 4}, computed}); !st.ok()) {
        return st;
      }
      if (zeroed) break;
      return corrupt(what + ": checksum mismatch");
    }

    ByteReader p(payload);
    const std::int64_t have = frames();
    if (h.type == kFrameRecord) {
      if (have >= identity_.frame_count) {
        return corrupt("a frame record past the shot's " + std::to_string(identity_.frame_count) +
                       " frames");
      }
      FrameSnapshot s;
      if (Status st = DecodeSnapshot(payload, identity_.body_count, &s); !st.ok()) {
        return corrupt("frame " + std::to_string(have) + ": " + st.message());
      }
      if (s.frame != have) {
        return corrupt("frame " + std::to_string(s.frame) + " where frame " + std::to_string(have) +
                       " was due");
      }
      frame_offsets_.push_back({off, h.length});
      frame_bytes_ += extent;
    } else if (h.type == kCheckpointRecord) {
      std::int64_t next = 0;
      if (!p.I64(&next)) return corrupt("a checkpoint record shorter than 8 bytes");
      if (next != have) {
        return corrupt("a checkpoint for frame " + std::to_string(next) + " after " +
                       std::to_string(have) + " frames (it must follow frame " +
                       std::to_string(next - 1) + ")");
      }
      if (!checkpoints_.empty() && checkpoints_.back().next_frame >= next) {
        return corrupt("a second checkpoint for frame " + std::to_string(next));
      }
      checkpoints_.push_back({next, {off, h.length}, off + extent});
      checkpoint_bytes_ += extent;
    } else {
      std::int64_t count = 0;
      if (!p.I64(&count) || p.remaining() != 0) {
        return corrupt("the end record's payload is not 8 bytes");
      }
      if (count != have || count != identity_.frame_count) {
        return corrupt("the end record says " + std::to_string(count) + " frames, " +
                       std::to_string(have) + " were written of the shot's " +
                       std::to_string(identity_.frame_count));
      }
      complete_ = true;
    }
    scan_offset_ = off + extent;
    ++records_;
  }
  return OkStatus();
}

Status CacheReader::ZeroedTail(std::uint64_t off, std::uint64_t end, std::uint64_t size,
                               const KnownBytes& known, bool* zeroed) {
  *zeroed = false;
  std::uint64_t zeros = 0;  // where the zeros that end the file begin, searched back to off
  if (Status st = ZerosToEnd(fd_, path_, off, size, &zeros); !st.ok()) return st;
  if (zeros >= end) return OkStatus();  // the damage is not (only) zeros
  // The bytes of `known` before the zeros were written: they must be right.
  const std::size_t n = static_cast<std::size_t>(
      std::min<std::uint64_t>(zeros - std::min(zeros, known.at), known.found.size()));
  if (known.found.substr(0, n) != known.want.substr(0, n)) return OkStatus();
  const std::string count = std::to_string(size - zeros) + " zero bytes";
  torn_ = zeros == off ? count + " follow the last record at byte " + std::to_string(off)
                       : "record " + std::to_string(records_) + " at byte " + std::to_string(off) +
                             " is zeroed from byte " + std::to_string(zeros) + " on: " + count +
                             " to the end of the file";
  torn_ += " (a write interrupted by a crash)";
  *zeroed = true;
  return OkStatus();
}

std::string CacheReader::note() const {
  if (complete_) return {};
  const std::string cache = "cache '" + path_ + "'";
  const std::string frames_part = frames() == 0
                                      ? std::string("it has no frames yet")
                                      : "frames 0.." + std::to_string(frames() - 1) + " of " +
                                            std::to_string(identity_.frame_count) + " are usable";
  if (!torn_.empty()) {
    return cache + " is incomplete: " + torn_ + "; " + frames_part +
           " (an interrupted simulate: --resume completes it)";
  }
  return cache + " is incomplete: " + frames_part +
         " and there is no end record (its simulate was interrupted or is still running)";
}

Status CacheReader::ReadPayload(const Span& span, std::uint32_t type, std::string* payload) const {
  const std::string cache = "cache '" + path_ + "'";
  const std::string bad = cache + " changed or is corrupted: " + RecordName(type) + " at byte " +
                          std::to_string(span.offset) + ": ";
  if (fd_ < 0) return Status::Error(cache + " is not open");
  char hb[kRecordHeaderBytes];
  const long long n = PRead(fd_, span.offset, hb, sizeof hb);
  if (n < 0) return Status::Error("cannot read " + cache + ": " + std::strerror(errno));
  if (n != static_cast<long long>(sizeof hb)) return Status::Error(bad + "the file is shorter");
  const ParsedRecordHeader h = ParseRecordHeader(std::string_view(hb, sizeof hb));
  if (!h.magic_ok || !h.crc_ok || h.type != type || h.length != span.length) {
    return Status::Error(bad + "its record header differs from the one scanned");
  }
  std::string p(static_cast<std::size_t>(span.length) + kRecordTrailerBytes, '\0');
  const long long m = PRead(fd_, span.offset + kRecordHeaderBytes, p.data(), p.size());
  if (m < 0) return Status::Error("cannot read " + cache + ": " + std::strerror(errno));
  if (m != static_cast<long long>(p.size())) return Status::Error(bad + "the file is shorter");
  std::uint32_t want = 0;
  (void)ByteReader(std::string_view(p).substr(span.length)).U32(&want);
  p.resize(static_cast<std::size_t>(span.length));
  if (Crc32(h.crc_start, p) != want) return Status::Error(bad + "checksum mismatch");
  *payload = std::move(p);
  return OkStatus();
}

Status CacheReader::ReadFrame(std::int64_t i, FrameSnapshot* out) const {
  if (i < 0 || i >= frames()) {
    return Status::Error("cache '" + path_ + "' has no frame " + std::to_string(i) + " (it has " +
                         std::to_string(frames()) + (complete_ ? "" : "; " + note()) + ")");
  }
  std::string payload;
  const Span& span = frame_offsets_[static_cast<std::size_t>(i)];
  if (Status st = ReadPayload(span, kFrameRecord, &payload); !st.ok()) return st;
  FrameSnapshot s;
  if (Status st = DecodeSnapshot(payload, identity_.body_count, &s); !st.ok() || s.frame != i) {
    return Status::Error("cache '" + path_ + "' changed or is corrupted: frame " +
                         std::to_string(i) + ": " +
                         (st.ok() ? "it holds frame " + std::to_string(s.frame) : st.message()));
  }
  *out = std::move(s);
  return OkStatus();
}

Status CacheReader::CheckpointAtOrBefore(std::int64_t frame,
                                         std::optional<CacheCheckpoint>* out) const {
  out->reset();
  auto it =
      std::upper_bound(checkpoints_.begin(), checkpoints_.end(), frame,
                       [](std::int64_t f, const CheckpointEntry& c) { return f < c.next_frame; });
  if (it == checkpoints_.begin()) return OkStatus();
  const CheckpointEntry& c = *std::prev(it);
  std::string payload;
  if (Status st = ReadPayload(c.span, kCheckpointRecord, &payload); !st.ok()) return st;
  CacheCheckpoint cp;
  cp.next_frame = c.next_frame;
  cp.payload = payload.substr(8);
  *out = std::move(cp);
  return OkStatus();
}

// ---------------------------------------------------------------------------- CacheWriter


Status CacheWriter::Create(const std::string& path, const CacheIdentity& identity,
                           int checkpoint_every, CacheWriter* out) {
  const std::string cannot = "cannot write cache '" + path + "': ";
  if (Status st = ValidateIdentity(identity, checkpoint_every); !st.ok()) {
    return st.Prefixed(cannot);
  }
  CacheWriter w;
  w.path_ = path;
  w.identity_ = identity;
  w.checkpoint_every_ = checkpoint_every;
  // The name is checked as every output's is (core/atomic_file.h: no link, no device, no file
  // this run reads), then opened through its folder without following a link. The cache is
  // written in place (its records are appended and checked), not renamed into place.
  Folder folder;
  const std::filesystem::path p(path);
  if (Status st = folder.Open(p.parent_path().string()); !st.ok()) return st.Prefixed(cannot);
  const std::string name = p.filename().string();
  if (Status st = CheckOutputTarget(folder, name, path); !st.ok()) {
    return Status::Error("cannot write cache" + st.message().substr(std::string("cannot write").size()));
  }
  std::string reason;
  w.fd_ = OpenRegular(name, O_RDWR | O_CREAT | O_NOFOLLOW, &reason, folder.fd());
  if (w.fd_ < 0) return Status::Error(cannot + reason);
  if (Status st = LockForWriting(w.fd_, path); !st.ok()) return st;
  std::uint64_t size = 0;
  if (Status st = FileSize(w.fd_, path, &size); !st.ok()) return st;
  if (size > 0) {
    std::string pre(static_cast<std::size_t>(std::min<std::uint64_t>(size, kPreambleBytes)), '\0');
    if (PRead(w.fd_, 0, pre.data(), pre.size()) != static_cast<long long>(pre.size())) {
      return Status::Error(cannot + std::strerror(errno));
    }
    if (!LooksLikeCacheStart(pre)) {
      return Status::Error("'" + path +
                           "' exists and is not a guidesim cache: refusing to "
                           "overwrite it (remove it, or choose another cache file)");
    }
  }
  if (::ftruncate(w.fd_, 0) != 0) return Status::Error(cannot + std::strerror(errno));
  if (Status st = w.AppendRecord(kHeaderRecord, HeaderPayload(identity, checkpoint_every), {},
                                 "the header");
      !st.ok()) {
    return st;
  }
  if (::fdatasync(w.fd_) != 0) return Status::Error(cannot + std::strerror(errno));
  SyncParentFolder(path);
  *out = std::move(w);
  return OkStatus();
}

Status CacheWriter::Resume(const std::string& path, const CacheIdentity& identity, CacheWriter* out,
                           CacheCheckpoint* from) {
  CacheReader r;
  if (Status st = CacheReader::OpenImpl(path, &identity, true, &r); !st.ok()) {
    return st.Prefixed("cannot resume: ");
  }
  const std::string cannot = "cannot resume cache '" + path + "': ";
  CacheCheckpoint cp;
  std::uint64_t cut = r.header_end_;
  if (!r.checkpoints_.empty()) {
    const CacheReader::CheckpointEntry& c = r.checkpoints_.back();
    std::string payload;
    if (Status st = r.ReadPayload(c.span, kCheckpointRecord, &payload); !st.ok()) return st;
    cp.next_frame = c.next_frame;
    cp.payload = payload.substr(8);
    cut = c.end;
  }
  if (::ftruncate(r.fd_, static_cast<off_t>(cut)) != 0 || ::fdatasync(r.fd_) != 0) {
    return Status::Error(cannot + std::strerror(errno));
  }
  CacheWriter w;
  w.fd_ = std::move(r.fd_);  // with its lock
  w.path_ = path;
  w.identity_ = r.identity_;
  w.checkpoint_every_ = r.checkpoint_every_;
  w.offset_ = cut;
  w.frames_ = cp.next_frame;
  w.last_checkpoint_ = r.checkpoints_.empty() ? -1 : cp.next_frame;
  *out = std::move(w);
  *from = std::move(cp);
  return OkStatus();
}

Status CacheWriter::AppendRecord(std::uint32_t type, std::string_view prefix, std::string_view body,
                                 const char* what) {
  const std::string cannot = "cannot write cache '" + path_ + "': ";
  if (fd_ < 0) return Status::Error(cannot + "it is not open");
  if (failed_) return Status::Error(cannot + "an earlier write failed");
  const std::uint64_t length = prefix.size() + body.size();
  if (length > kMaxRecordPayloadBytes) {
    return Status::Error(cannot + what + " is " + std::to_string(length) +
                         " bytes, more than the limit of " +
                         std::to_string(kMaxRecordPayloadBytes) + " bytes (1 GiB) of a record");
  }
  // One write for small records (a reader never sees half a frame in practice), the
  // pieces in turn for big ones (no copy of a large checkpoint).
  const std::string head = RecordHeader(type, length);
  const ParsedRecordHeader h = ParseRecordHeader(head);
  const std::string tail = Trailer(Crc32(Crc32(h.crc_start, prefix), body));
  const std::uint64_t o = offset_;
  bool ok = true;
  if (length <= kChunkBytes) {
    std::string rec;
    rec.reserve(head.size() + length + tail.size());
    rec.append(head).append(prefix).append(body).append(tail);
    ok = PWrite(fd_, o, rec.data(), rec.size());
  } else {
    ok = PWrite(fd_, o, head.data(), head.size()) &&
         PWrite(fd_, o + head.size(), prefix.data(), prefix.size()) &&
         PWrite(fd_, o + head.size() + prefix.size(), body.data(), body.size()) &&
         PWrite(fd_, o + head.size() + length, tail.data(), tail.size());
  }
  if (!ok) {
    const std::string e = std::strerror(errno);
    failed_ = true;
    (void)::ftruncate(fd_, static_cast<off_t>(o));  // keep the valid prefix, if we can
    return Status::Error(cannot + e);
  }
  offset_ = o + head.size() + length + tail.size();
  return OkStatus();
}

Status CacheWriter::AppendFrame(const FrameSnapshot& snapshot) {
  const std::string cannot = "cannot write cache '" + path_ + "': ";
  if (frames_ >= identity_.frame_count) {
    return Status::Error(cannot + "frame " + std::to_string(snapshot.frame) +
                         " is past the shot's " + std::to_string(identity_.frame_count) +
                         " frames");
  }
  if (snapshot.frame != frames_) {
    return Status::Error(cannot + "frame " + std::to_string(snapshot.frame) +
                         " given where frame " + std::to_string(frames_) + " is due");
  }
  if (Status st = ValidateSnapshot(snapshot, identity_.body_count); !st.ok()) {
    return st.Prefixed(cannot + "frame " + std::to_string(frames_) + ": ");
  }
  encode_buffer_.clear();
  EncodeSnapshot(snapshot, &encode_buffer_);
  if (Status st = AppendRecord(kFrameRecord, encode_buffer_, {}, "a frame"); !st.ok()) return st;
  ++frames_;
  return OkStatus();
}

Status CacheWriter::AppendCheckpoint(std::int64_t next_frame, const std::string& payload) {
  const std::string cannot = "cannot write cache '" + path_ + "': ";
  if (next_frame != frames_ || next_frame <= last_checkpoint_) {
    return Status::Error(cannot + "a checkpoint for frame " + std::to_string(next_frame) +
                         " after " + std::to_string(frames_) + " frames" +
                         (next_frame <= last_checkpoint_ ? " (there is one for it already)" : ""));
  }
  if (payload.size() > kMaxRecordPayloadBytes - 8) {
    return Status::Error(cannot + "a checkpoint is " + std::to_string(payload.size()) +
                         " bytes, more than the limit of " +
                         std::to_string(kMaxRecordPayloadBytes - 8) + " bytes (1 GiB - 8)");
  }
  std::string p;
  ByteWriter(&p).I64(next_frame);
  if (Status st = AppendRecord(kCheckpointRecord, p, payload, "a checkpoint"); !st.ok()) return st;
  if (::fdatasync(fd_) != 0) {
    failed_ = true;
    return Status::Error(cannot + std::strerror(errno));
  }
  last_checkpoint_ = next_frame;
  return OkStatus();
}

Status CacheWriter::Finish() {
  const std::string cannot = "cannot write cache '" + path_ + "': ";
  if (fd_ >= 0 && frames_ != identity_.frame_count) {
    return Status::Error(cannot + "only " + std::to_string(frames_) + " of the shot's " +
                         std::to_string(identity_.frame_count) + " frames were written");
  }
  std::string p;
  ByteWriter(&p).I64(frames_);
  if (Status st = AppendRecord(kEndRecord, p, {}, "the end record"); !st.ok()) return st;
  if (::fsync(fd_) != 0) {
    failed_ = true;
    return Status::Error(cannot + std::strerror(errno));
  }
  fd_.reset();  // releases the lock
  return OkStatus();
}

}  // namespace guidesim
