#pragma once
// The simulation cache (docs/cache-format.md): one file, an append-only log of checksummed
// records written in place while the simulation runs: a header (format version, build id,
// scene hash, the shot's shape), one frame record per FrameSnapshot, a checkpoint record (an
// opaque serialized State) every few frames, and an end record once the shot is complete.
// Little-endian whatever the host; doubles as bit patterns, so a frame read back is the
// snapshot that was written, bit for bit.
//
// Guarantees: an interrupted writer leaves a valid prefix (every record before the torn one
// reads back; CacheReader says the cache is incomplete and why); every record is verified by
// CRC-32 before it is used; a corrupted record followed by more data, another scene, another
// build or another format version is refused with a message naming the file. Hostile files
// never make it allocate more than one record (at most kMaxRecordPayloadBytes, and never more
// than the file holds) or read out of bounds.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "core/unique_fd.h"
#include "snapshot/snapshot.h"

namespace guidesim {

inline constexpr std::uint32_t kCacheFormatVersion = 2;
// Limits: a file past them is refused as corrupted, naming the limit and the number found.
inline constexpr std::uint64_t kMaxRecordPayloadBytes = std::uint64_t{1} << 30;  // 1 GiB
inline constexpr std::size_t kMaxBuildIdBytes = 4096;                            // 4 KiB
inline constexpr std::int64_t kMaxCacheBodies = 100'000;    // = scene kMaxBodies
inline constexpr std::int64_t kMaxCacheFrames = 1'000'000;  // = scene kMaxFrames

// What a cache was made from; a cache is used only when all of it matches.
struct CacheIdentity {
  std::string build_id;          // guidesim's version and a hash of its binary (the caller's)
  std::uint64_t scene_hash = 0;  // the caller's hash of the scene
  double fps = 0;                // the scene's fps (compared bit for bit)
  std::int64_t frame_count = 0;  // frames of the shot
  std::int64_t body_count = 0;   // Model::bodies.size()
};

// A State checkpoint: the simulation restarts from `payload` and its next frame to emit is
// `next_frame` (the frames before it are in the cache).
struct CacheCheckpoint {
  std::int64_t next_frame = 0;
  std::string payload;  // opaque: the caller's serialized State
};

// Writes a cache. Holds an exclusive lock (flock) on the file while open, so that a second
// writer is refused; readers need no lock and may read the frames already written.
// Frames are written as they come (one write per record, no fsync); AppendCheckpoint and
// Finish make everything before them durable (fdatasync / fsync).
class CacheWriter {
 public:
  CacheWriter() = default;

  // Starts a new cache at `path`, replacing an existing cache there (it refuses to replace a
  // file that is not empty and is not a guidesim cache: a mistyped --cache scene.yaml must
  // not destroy the scene). `checkpoint_every` (0: none; at most kMaxCacheFrames) is recorded
  // in the header; the caller decides when to call AppendCheckpoint.
  static Status Create(const std::string& path, const CacheIdentity& identity, int checkpoint_every,
                       CacheWriter* out);
  // Continues the cache at `path` (simulate --resume): verifies it like CacheReader::Open
  // (identity included), truncates it right after its last checkpoint record (after the
  // header if there is none: *from is then frame 0 with an empty payload) and returns that
  // checkpoint. The caller restarts its simulation from from->payload and appends frames from
  // from->next_frame on; the file then ends with the same bytes as an uninterrupted run.
  // A complete cache is resumed the same way (from its last checkpoint).
  static Status Resume(const std::string& path, const CacheIdentity& identity, CacheWriter* out,
                       CacheCheckpoint* from);

  // Appends frame number frames_written(): snapshot.frame must be that number and the
  // snapshot must pass ValidateSnapshot (snapshot_codec.h).
  Status AppendFrame(const FrameSnapshot& snapshot);
  // Appends a checkpoint; next_frame must be frames_written() and after the last checkpoint.
  // Flushes the file to disk (fdatasync) before returning.
  Status AppendCheckpoint(std::int64_t next_frame, const std::string& payload);
  // Appends the end record (all identity.frame_count frames must have been written), syncs
  // the file and releases the lock.
  Status Finish();

  // Whether a checkpoint is due before the next frame: checkpoint_every() > 0, at least one
  // frame written, frames_written() a multiple of it, and no checkpoint there yet. The
  // simulation loop asks this before each AppendFrame, so that a resumed run writes the same
  // checkpoints as an uninterrupted one (and not the one it resumed from a second time):
  //   if (w.CheckpointDue()) w.AppendCheckpoint(w.frames_written(), SerializedState());
  bool CheckpointDue() const {
    return checkpoint_every_ > 0 && frames_ > 0 && frames_ % checkpoint_every_ == 0 &&
           frames_ < identity_.frame_count && last_checkpoint_ != frames_;
  }

  bool is_open() const { return fd_ >= 0; }
  std::int64_t frames_written() const { return frames_; }
  int checkpoint_every() const { return checkpoint_every_; }
  const std::string& path() const { return path_; }

 private:
  // Writes one record of payload prefix + body at offset_.
  Status AppendRecord(std::uint32_t type, std::string_view prefix, std::string_view body,
                      const char* what);
  UniqueFd fd_;  // closing it releases the lock
  std::string path_;
  CacheIdentity identity_;
  int checkpoint_every_ = 0;
  std::uint64_t offset_ = 0;  // end of the last whole record
  std::int64_t frames_ = 0;
  std::int64_t last_checkpoint_ = -1;  // next_frame of the last checkpoint, -1: none
  bool failed_ = false;                // a write failed: the writer refuses to go on
  std::string encode_buffer_;
};

// Reads a cache, possibly one still being written.
class CacheReader {
 public:
  CacheReader() = default;

  // Opens `path`, checks its header against `expected` and scans every record: checksums,
  // order (frames 0, 1, 2, ...; checkpoints after the frames they follow; the end record
  // last), and every frame's content; builds the index. A torn last record (an interrupted
  // or running simulate: cut short, or zeros from inside it to the end of the file) ends the
  // valid prefix: Open succeeds, complete() is false and note() says so. A damaged record
  // followed by more data is an error.
  static Status Open(const std::string& path, const CacheIdentity& expected, CacheReader* out);
  // The same, for tools and tests: no identity check (identity() tells what it was made from).
  static Status Inspect(const std::string& path, CacheReader* out);
  // Scans the records appended since Open (a cache being written): frames() can grow.
  Status Refresh();

  bool complete() const { return complete_; }  // has the end record
  std::int64_t frames() const { return static_cast<std::int64_t>(frame_offsets_.size()); }
  // Why the cache is incomplete (empty when complete): its writer was interrupted at a torn
  // record, or it stops after frames() of frame_count frames.
  std::string note() const;
  const CacheIdentity& identity() const { return identity_; }
  int checkpoint_every() const { return checkpoint_every_; }
  const std::string& path() const { return path_; }
  // File bytes of the valid prefix, of the frame records and of the checkpoint records
  // (record framing included), for the closing figures.
  std::uint64_t valid_bytes() const { return scan_offset_; }
  std::uint64_t frame_bytes() const { return frame_bytes_; }
  std::uint64_t checkpoint_bytes() const { return checkpoint_bytes_; }
  std::int64_t checkpoints() const { return static_cast<std::int64_t>(checkpoints_.size()); }

  // Reads frame i (0 <= i < frames()), verifying its checksum again (the file may have
  // changed since Open). Thread-safe: concurrent calls on one reader are fine.
  Status ReadFrame(std::int64_t i, FrameSnapshot* out) const;
  // The last checkpoint whose next_frame <= frame; *out is nullopt if there is none (the
  // simulation then starts from t = 0).
  Status CheckpointAtOrBefore(std::int64_t frame, std::optional<CacheCheckpoint>* out) const;

 private:
  friend class CacheWriter;
  struct Span {
    std::uint64_t offset = 0;  // of the record's first byte
    std::uint64_t length = 0;  // payload bytes
  };
  struct CheckpointEntry {
    std::int64_t next_frame = 0;
    Span span;
    std::uint64_t end = 0;  // offset just past the record
  };
  // Bytes a record must hold at file offset `at` (its marker, or a checksum of what precedes
  // it), and the bytes found there.
  struct KnownBytes {
    std::uint64_t at = 0;
    std::string_view found, want;
  };
  static Status OpenImpl(const std::string& path, const CacheIdentity* expected, bool for_writing,
                         CacheReader* out);
  Status Scan();
  // Whether the damaged record at `off` (ending at `end`; the file has `size` bytes) is a
  // write interrupted by a crash: zeros from inside it to the end of the file, and the bytes
  // of `known` written before them right. Sets torn_ if so.
  Status ZeroedTail(std::uint64_t off, std::uint64_t end, std::uint64_t size,
                    const KnownBytes& known, bool* zeroed);
  Status ReadPayload(const Span& span, std::uint32_t type, std::string* payload) const;
  UniqueFd fd_;
  std::string path_;
  CacheIdentity identity_;
  int checkpoint_every_ = 0;
  std::uint64_t header_end_ = 0;
  std::uint64_t scan_offset_ = 0;  // end of the valid prefix
  std::int64_t records_ = 0;       // records in the valid prefix
  std::vector<Span> frame_offsets_;
  std::vector<CheckpointEntry> checkpoints_;
  std::uint64_t frame_bytes_ = 0;
  std::uint64_t checkpoint_bytes_ = 0;
  bool complete_ = false;
  std::string torn_;  // the torn tail's description, empty if none
};

}  // namespace guidesim
