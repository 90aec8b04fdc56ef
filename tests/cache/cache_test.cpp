// The cache file: write and read back bit for bit, identity checks, every byte flip and every
// truncation, resume, the writer's lock, hostile lengths.
#include "cache/cache.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cache/crc32.h"
#include "cache_test_util.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using test::Dump;
using test::FakeState;
using test::MakeIdentity;
using test::MakeSnapshot;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// Writes frames [from, to) of a shot with a checkpoint before every `every`-th frame (frame
// 0 excluded), as a simulate --cache would.
void WriteFrames(CacheWriter* w, std::int64_t from, std::int64_t to, int every, int bodies) {
  for (std::int64_t f = from; f < to; ++f) {
    if (every > 0 && f > 0 && f % every == 0 && f != from) {
      ASSERT_TRUE(w->AppendCheckpoint(f, FakeState(f)).ok());
    }
    const Status st = w->AppendFrame(MakeSnapshot(f, bodies));
    ASSERT_TRUE(st.ok()) << st.message();
  }
}

// The loop of a simulate --cache with the writer's own checkpoint policy.
void WriteFramesAsSimulate(CacheWriter* w, int bodies) {
  for (std::int64_t f = w->frames_written(); f < 7; ++f) {
    if (w->CheckpointDue()) {
      ASSERT_TRUE(w->AppendCheckpoint(w->frames_written(), FakeState(w->frames_written())).ok());
    }
    ASSERT_TRUE(w->AppendFrame(MakeSnapshot(f, bodies)).ok());
  }
}

// A whole cache: 7 frames, 3 bodies, checkpoints before frames 2, 4 and 6.
std::string WriteWholeCache(const std::string& path, const CacheIdentity& id = MakeIdentity()) {
  CacheWriter w;
  Status st = CacheWriter::Create(path, id, 2, &w);
  EXPECT_TRUE(st.ok()) << st.message();
  WriteFrames(&w, 0, id.frame_count, 2, static_cast<int>(id.body_count));
  st = w.Finish();
  EXPECT_TRUE(st.ok()) << st.message();
  return ReadAll(path);
}

// The records of a cache file: (offset, total bytes) each, read from the framing alone.
std::vector<std::pair<std::size_t, std::size_t>> Records(const std::string& bytes) {
  std::vector<std::pair<std::size_t, std::size_t>> r;
  for (std::size_t o = 0; o + 20 <= bytes.size();) {
    std::uint64_t len = 0;
    cache_detail::ByteReader(std::string_view(bytes).substr(o + 8, 8)).U64(&len);
    r.push_back({o, static_cast<std::size_t>(24 + len)});
    o += static_cast<std::size_t>(24 + len);
  }
  return r;
}

class CacheTest : public test::TempDirTest {
 protected:
  std::string Path(const std::string& name = "shot.gsc") const { return (dir_ / name).string(); }
};

TEST_F(CacheTest, WritesAndReadsBackBitForBit) {
  const std::string path = Path();
  WriteWholeCache(path);
  CacheReader r;
  Status st = CacheReader::Open(path, MakeIdentity(), &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.note(), "");
  EXPECT_EQ(r.frames(), 7);
  EXPECT_EQ(r.checkpoints(), 3);
  EXPECT_EQ(r.checkpoint_every(), 2);
  EXPECT_EQ(r.identity().build_id, "guidesim 0.1.0 test");
  for (std::int64_t f = 0; f < 7; ++f) {
    FrameSnapshot s;
    ASSERT_TRUE(r.ReadFrame(f, &s).ok());
    EXPECT_EQ(Dump(s), Dump(MakeSnapshot(f, 3))) << "frame " << f;
  }
  FrameSnapshot s;
  st = r.ReadFrame(7, &s);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cache '" + path + "' has no frame 7 (it has 7)");

  std::optional<CacheCheckpoint> cp;
  ASSERT_TRUE(r.CheckpointAtOrBefore(1, &cp).ok());
  EXPECT_FALSE(cp.has_value());
  ASSERT_TRUE(r.CheckpointAtOrBefore(2, &cp).ok());
  ASSERT_TRUE(cp.has_value());
  EXPECT_EQ(cp->next_frame, 2);
  EXPECT_EQ(cp->payload, FakeState(2));
  ASSERT_TRUE(r.CheckpointAtOrBefore(5, &cp).ok());
  ASSERT_TRUE(cp.has_value());
  EXPECT_EQ(cp->next_frame, 4);
  EXPECT_EQ(cp->payload, FakeState(4));
  ASSERT_TRUE(r.CheckpointAtOrBefore(100, &cp).ok());
  EXPECT_EQ(cp->next_frame, 6);
}

TEST_F(CacheTest, TheFileStartsWithTheFixedPreamble) {
  const std::string bytes = WriteWholeCache(Path());
  EXPECT_EQ(bytes.substr(0, 8), std::string("GREC\x01\x00\x00\x00", 8));
  EXPECT_EQ(bytes.substr(20, 12), std::string("GSIMCACH\x02\x00\x00\x00", 12));
  // The end record: type 4, 8 bytes of payload holding 7.
  const auto recs = Records(bytes);
  ASSERT_EQ(recs.size(), 1u + 7u + 3u + 1u);
  EXPECT_EQ(recs.back().first + recs.back().second, bytes.size());
  EXPECT_EQ(bytes.substr(recs.back().first, 16),
            std::string("GREC\x04\0\0\0\x08\0\0\0\0\0\0\0", 16));
}

TEST_F(CacheTest, AnotherSceneBuildShapeOrVersionIsRefused) {
  const std::string path = Path();
  WriteWholeCache(path);
  const std::string c = "cache '" + path + "'";
  CacheReader r;
  CacheIdentity id = MakeIdentity();
  id.scene_hash = 0x5678;
  Status st = CacheReader::Open(path, id, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), c + " was made from another scene (scene hash 0123456789abcdef, this "
                              "scene 0000000000005678): simulate it again");

  id = MakeIdentity();
  id.build_id = "guidesim 0.2.0 abc";
  st = CacheReader::Open(path, id, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), c + " was made by another build of guidesim (build 'guidesim 0.1.0 "
                              "test', this build 'guidesim 0.2.0 abc'): simulate it again");

  id = MakeIdentity(8, 3);
  id.fps = 24;
  st = CacheReader::Open(path, id, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), c + " was made for 7 frames at 30 fps with 3 bodies, this scene has 8 "
                              "frames at 24 fps with 3 bodies: simulate it again");

  // Format version 3 (the version sits at bytes 28..31, before any checksum is looked at).
  std::string bytes = ReadAll(path);
  bytes[28] = 3;
  WriteAll(path, bytes);
  st = CacheReader::Open(path, MakeIdentity(), &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            c + " has format version 3, this guidesim reads version 2: simulate it again");
}

TEST_F(CacheTest, NotACacheEmptyOrMissing) {
  CacheReader r;
  const std::string yaml = Write("scene.yaml", "guidesim: 1\nname: x\n");
  Status st = CacheReader::Open(yaml, MakeIdentity(), &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "'" + yaml + "' is not a guidesim cache (it does not start with a cache header)");
  const std::string empty = Write("empty.gsc", "");
  st = CacheReader::Open(empty, MakeIdentity(), &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cache '" + empty + "' is empty: simulate it again");
  st = CacheReader::Open(Path("none.gsc"), MakeIdentity(), &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot read cache '" + Path("none.gsc") + "': no such file");
  st = CacheReader::Open(dir_.string(), MakeIdentity(), &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot read cache '" + dir_.string() + "': it is a directory");
  const std::string fifo = Path("fifo.gsc");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  st = CacheReader::Open(fifo, MakeIdentity(), &r);  // refused at once, not waited on
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot read cache '" + fifo + "': it is not a regular file but a FIFO");
}

// Every single byte changed, anywhere in the file, is an error: never a cache read as good.
// Past the header, the message names the record the byte is in and its offset.
TEST_F(CacheTest, EverySingleByteFlipIsDetected) {
  const std::string path = Path();
  const std::string good = WriteWholeCache(path, MakeIdentity(3, 2));
  const auto recs = Records(good);
  ASSERT_EQ(recs.size(), 1u + 3u + 1u + 1u);
  const std::string flipped = Path("flipped.gsc");
  const std::string c = "cache '" + flipped + "'";
  WriteAll(flipped, good);
  const int fd = ::open(flipped.c_str(), O_WRONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  auto put = [&](std::size_t at, char byte) {
    ASSERT_EQ(::pwrite(fd, &byte, 1, static_cast<off_t>(at)), 1);
  };
  for (int mask : {0x01, 0x80, 0xff}) {
    for (std::size_t i = 0; i < good.size(); ++i) {
      put(i, static_cast<char>(good[i] ^ mask));  // the one byte changed in place
      CacheReader r;
      const Status st = CacheReader::Open(flipped, MakeIdentity(3, 2), &r);
      put(i, good[i]);
      ASSERT_FALSE(st.ok()) << "byte " << i << " mask " << mask << " went unnoticed";
      std::size_t k = 0;
      while (i >= recs[k].first + recs[k].second) ++k;
      if (k == 0) {
        const bool known =
            st.message().find(c + " is corrupted: the header record at byte 0") == 0 ||
            st.message().find("is not a guidesim cache") != std::string::npos ||
            st.message().find("has format version") != std::string::npos;
        EXPECT_TRUE(known) << "byte " << i << ": " << st.message();
      } else {
        const std::string want = c + " is corrupted: record " + std::to_string(k) + " at byte " +
                                 std::to_string(recs[k].first) + ": ";
        EXPECT_EQ(st.message().substr(0, want.size()), want) << "byte " << i;
        EXPECT_NE(st.message().find("simulate it again"), std::string::npos);
      }
    }
  }
  ::close(fd);
  // The messages of the three kinds of damage.
  std::string bad = good;
  bad[recs[2].first + 30] ^= 1;  // a payload byte of frame 1
  WriteAll(flipped, bad);
  CacheReader r;
  Status st = CacheReader::Open(flipped, MakeIdentity(3, 2), &r);
  EXPECT_EQ(st.message(), c + " is corrupted: record 2 at byte " + std::to_string(recs[2].first) +
                              ": a frame record: checksum mismatch: simulate it again");
  bad = good;
  bad[recs[2].first + 9] ^= 1;  // its length
  WriteAll(flipped, bad);
  st = CacheReader::Open(flipped, MakeIdentity(3, 2), &r);
  EXPECT_EQ(st.message(), c + " is corrupted: record 2 at byte " + std::to_string(recs[2].first) +
                              ": record header checksum mismatch: simulate it again");
  bad = good;
  bad[recs[2].first] = 'X';  // its marker
  WriteAll(flipped, bad);
  st = CacheReader::Open(flipped, MakeIdentity(3, 2), &r);
  EXPECT_EQ(st.message(), c + " is corrupted: record 2 at byte " + std::to_string(recs[2].first) +
                              ": no record marker: simulate it again");
}

// A cache cut at any length (an interrupted simulate) is an error only if its header is not
// whole; else a valid prefix: the whole frames before the cut read back exactly, nothing more.
TEST_F(CacheTest, EveryTruncationIsAnErrorOrAValidPrefix) {
  const std::string path = Path();
  const CacheIdentity id = MakeIdentity(3, 2);
  const std::string good = WriteWholeCache(path, id);
  const auto recs = Records(good);
  const std::size_t header_end = recs[0].second;
  const std::string cut = Path("cut.gsc");
  const std::string c = "cache '" + cut + "'";
  WriteAll(cut, good);
  for (std::size_t n = good.size() + 1; n-- > 0;) {  // cut shorter and shorter, in place
    ASSERT_EQ(::truncate(cut.c_str(), static_cast<off_t>(n)), 0);
    CacheReader r;
    const Status st = CacheReader::Open(cut, id, &r);
    if (n < header_end) {
      ASSERT_FALSE(st.ok()) << n;
      if (n == 0) {
        EXPECT_EQ(st.message(), c + " is empty: simulate it again");
      } else {
        EXPECT_EQ(st.message(),
                  c + " ends inside its header (" + std::to_string(n) +
                      " bytes): its simulate was interrupted as it began: simulate it again");
      }
      continue;
    }
    ASSERT_TRUE(st.ok()) << n << ": " << st.message();
    // Whole frame records before the cut: records 1, 2, 3 are frames 0, 1, 2 (checkpoint
    // before frame 2 is record 3, so frame 2 is record 4).
    std::int64_t whole = 0;
    bool at_boundary = false;
    for (std::size_t k = 0; k < recs.size(); ++k) {
      const std::size_t end = recs[k].first + recs[k].second;
      if (end == n) at_boundary = true;
      if (end <= n && k >= 1 && k != 3 && k != 5) ++whole;
    }
    EXPECT_EQ(r.frames(), whole) << n;
    EXPECT_EQ(r.complete(), n == good.size()) << n;
    for (std::int64_t f = 0; f < r.frames(); ++f) {
      FrameSnapshot s;
      ASSERT_TRUE(r.ReadFrame(f, &s).ok());
      EXPECT_EQ(Dump(s), Dump(MakeSnapshot(f, 2))) << n << " frame " << f;
    }
    if (n < good.size()) {
      EXPECT_EQ(r.note().find(c + " is incomplete: "), 0u) << r.note();
      EXPECT_EQ(r.note().find("cut short") != std::string::npos, !at_boundary)
          << n << ": " << r.note();
    }
  }
  // The note of a cut in frame 1's record, in words.
  WriteAll(cut, good.substr(0, recs[2].first + 30));
  CacheReader r;
  ASSERT_TRUE(CacheReader::Open(cut, id, &r).ok());
  EXPECT_EQ(r.note(), c + " is incomplete: record 2 at byte " + std::to_string(recs[2].first) +
                          " (a frame record) is cut short: 30 of its " +
                          std::to_string(recs[2].second) +
                          " bytes are there; frames 0..0 of 3 are usable (an interrupted "
                          "simulate: --resume completes it)");
  WriteAll(cut, good.substr(0, recs[2].first));
  ASSERT_TRUE(CacheReader::Open(cut, id, &r).ok());
  EXPECT_EQ(r.note(), c + " is incomplete: frames 0..0 of 3 are usable and there is no end "
                          "record (its simulate was interrupted or is still running)");
}

// A crash can leave zeros where the last blocks were never written: a valid prefix too.
// A damaged record followed by more data is an error, not a prefix.
TEST_F(CacheTest, ZerosAtTheEndAreATornTailDamageBeforeDataIsNot) {
  const std::string path = Path();
  const CacheIdentity id = MakeIdentity(3, 2);
  const std::string good = WriteWholeCache(path, id);
  const auto recs = Records(good);
  const std::string p = Path("zeros.gsc");
  WriteAll(p, good.substr(0, recs[3].first) + std::string(5000, '\0'));
  CacheReader r;
  Status st = CacheReader::Open(p, id, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(r.frames(), 2);
  EXPECT_FALSE(r.complete());
  EXPECT_NE(r.note().find("5000 zero bytes follow the last record at byte " +
                          std::to_string(recs[3].first)),
            std::string::npos)
      << r.note();
  // The same zeros followed by one record's worth of data again: corrupted.
  WriteAll(p, good.substr(0, recs[3].first) + std::string(5000, '\0') + good.substr(recs[3].first));
  st = CacheReader::Open(p, id, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cache '" + p + "' is corrupted: record 3 at byte " +
                              std::to_string(recs[3].first) +
                              ": no record marker: simulate it again");
  // Anything after the end record.
  WriteAll(p, good + good.substr(recs[1].first, recs[1].second));
  st = CacheReader::Open(p, id, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cache '" + p + "' is corrupted: record 6 at byte " +
                              std::to_string(good.size()) +
                              ": data after the end record: simulate it again");
}

// The same zeros from inside a record to the end of the file (its marker, its record header,
// its header's checksum, its payload, its trailer): a torn tail too, the records before it
// usable. Zeros that stop before the end, or a damaged byte before the zeros, are corruption.
TEST_F(CacheTest, ZerosFromInsideARecordToTheEndAreATornTail) {
  const CacheIdentity id = MakeIdentity(3, 2);
  const std::string good = WriteWholeCache(Path(), id);
  const auto recs = Records(good);
  ASSERT_EQ(recs.size(), 6u);  // header, frames 0 and 1, checkpoint, frame 2, end
  const std::string p = Path("zeros.gsc");
  const std::string c = "cache '" + p + "'";
  auto zeroed = [&](std::size_t from) {
    return good.substr(0, from) + std::string(good.size() - from, '\0');
  };
  for (const std::size_t k : {2u, 5u}) {  // frame 1, the end record
    const auto [rec, len] = recs[k];
    const std::size_t trailer = rec + len - 4;
    for (const std::size_t at : {rec + 1, rec + 6, rec + 18, rec + 30, trailer, trailer + 3}) {
      if (at >= rec + len) continue;  // the end record has 8 bytes of payload
      WriteAll(p, zeroed(at));
      CacheReader r;
      const Status st = CacheReader::Open(p, id, &r);
      ASSERT_TRUE(st.ok()) << "record " << k << " zeroed from byte " << at << ": " << st.message();
      EXPECT_FALSE(r.complete());
      EXPECT_EQ(r.frames(), k == 2 ? 1 : 3) << at;
      std::size_t zeros = at;  // where the zeros begin: some of the record's bytes are zeros
      while (zeros > rec && good[zeros - 1] == 0) --zeros;
      EXPECT_EQ(r.note(), c + " is incomplete: record " + std::to_string(k) + " at byte " +
                              std::to_string(rec) + " is zeroed from byte " +
                              std::to_string(zeros) + " on: " +
                              std::to_string(good.size() - zeros) +
                              " zero bytes to the end of the file (a write interrupted by a "
                              "crash); frames 0.." + (k == 2 ? "0" : "2") +
                              " of 3 are usable (an interrupted simulate: --resume completes it)");
      for (std::int64_t f = 0; f < r.frames(); ++f) {
        FrameSnapshot s;
        ASSERT_TRUE(r.ReadFrame(f, &s).ok());
        EXPECT_EQ(Dump(s), Dump(MakeSnapshot(f, 2)));
      }
    }
  }
  const std::size_t rec = recs[2].first, trailer = rec + recs[2].second - 4;
  auto refused = [&](const std::string& bytes, const std::string& what) {
    WriteAll(p, bytes);
    CacheReader r;
    const Status st = CacheReader::Open(p, id, &r);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.message(), c + " is corrupted: record 2 at byte " + std::to_string(rec) + ": " +
                                what + ": simulate it again");
  };
  // Zeros that do not reach the end of the file.
  std::string bad = good;
  std::fill(bad.begin() + static_cast<std::ptrdiff_t>(rec + 30), bad.end(), '\0');
  bad.back() = 'x';  // one byte of data at the end
  refused(bad, "a frame record: checksum mismatch");
  bad = good;
  std::fill_n(bad.begin() + static_cast<std::ptrdiff_t>(rec + 1), 3, '\0');
  refused(bad, "no record marker");
  // A byte written before the zeros that is not what it must be: a marker, a checksum.
  bad = zeroed(rec + 2);
  bad[rec + 1] = 'X';
  refused(bad, "no record marker");
  bad = zeroed(rec + 18);
  bad[rec + 16] ^= 1;
  refused(bad, "record header checksum mismatch");
  bad = zeroed(trailer + 2);
  bad[trailer] ^= 1;
  refused(bad, "a frame record: checksum mismatch");
}

// simulate --resume: the interrupted file is cut after its last checkpoint, and the writer
// continued from there ends with the same bytes as an uninterrupted run.
TEST_F(CacheTest, ResumeEndsWithTheBytesOfAnUninterruptedRun) {
  const CacheIdentity id = MakeIdentity();
  const std::string whole = WriteWholeCache(Path("whole.gsc"), id);
  const auto recs = Records(whole);
  for (std::int64_t stop_after : {0, 1, 2, 3, 5, 6, 7}) {
    const std::string path = Path("resumed.gsc");
    {
      CacheWriter w;
      ASSERT_TRUE(CacheWriter::Create(path, id, 2, &w).ok());
      WriteFrames(&w, 0, stop_after, 2, 3);
      // ... and killed in the middle of the next frame's record: half of it on disk.
    }
    std::string part = ReadAll(path);
    const std::string next = whole.substr(part.size(), 40);
    WriteAll(path, part + next);

    CacheWriter w;
    CacheCheckpoint from;
    Status st = CacheWriter::Resume(path, id, &w, &from);
    ASSERT_TRUE(st.ok()) << st.message();
    const std::int64_t expect_from = stop_after < 2 ? 0 : (stop_after - 1) / 2 * 2;
    // (A checkpoint before frame f is written just before frame f: stop_after frames done
    // means the last checkpoint is before frame 2 * floor((stop_after - 1) / 2).)
    EXPECT_EQ(from.next_frame, expect_from) << stop_after;
    EXPECT_EQ(from.payload, expect_from == 0 ? std::string() : FakeState(expect_from));
    EXPECT_EQ(w.frames_written(), expect_from);
    // The file was cut right after that checkpoint (or the header).
    std::size_t cut = recs[0].second;
    for (const auto& [o, n] : recs) {
      if (whole.substr(o + 4, 4) == std::string("\x03\0\0\0", 4) &&
          whole.substr(o + 20, 8) == std::string(reinterpret_cast<const char*>(&expect_from), 8)) {
        cut = o + n;
      }
    }
    EXPECT_EQ(fs::file_size(path), cut) << stop_after;
    // Continued the way the simulation does: from the checkpoint, no second checkpoint there.
    for (std::int64_t f = from.next_frame; f < id.frame_count; ++f) {
      if (f > 0 && f % 2 == 0 && f != from.next_frame) {
        ASSERT_TRUE(w.AppendCheckpoint(f, FakeState(f)).ok());
      }
      ASSERT_TRUE(w.AppendFrame(MakeSnapshot(f, 3)).ok());
    }
    ASSERT_TRUE(w.Finish().ok());
    EXPECT_TRUE(ReadAll(path) == whole) << "stopped after " << stop_after;
  }
  // The same with the writer's policy: CheckpointDue() after a resume does not repeat the
  // checkpoint resumed from, and checkpoints where an uninterrupted run does.
  for (std::int64_t stop_after : {0, 1, 2, 3, 4, 5, 7}) {
    const std::string path = Path("policy.gsc");
    {
      CacheWriter w;
      ASSERT_TRUE(CacheWriter::Create(path, id, 2, &w).ok());
      for (std::int64_t f = 0; f < stop_after; ++f) {
        if (w.CheckpointDue()) {
          ASSERT_TRUE(w.AppendCheckpoint(f, FakeState(f)).ok());
        }
        ASSERT_TRUE(w.AppendFrame(MakeSnapshot(f, 3)).ok());
      }
    }
    CacheWriter w;
    CacheCheckpoint from;
    ASSERT_TRUE(CacheWriter::Resume(path, id, &w, &from).ok());
    EXPECT_EQ(w.checkpoint_every(), 2);
    WriteFramesAsSimulate(&w, 3);
    ASSERT_TRUE(w.Finish().ok());
    EXPECT_TRUE(ReadAll(path) == whole) << "policy, stopped after " << stop_after;
  }
  // A complete cache resumes from its last checkpoint, to the same bytes.
  const std::string path = Path("whole.gsc");
  CacheWriter w;
  CacheCheckpoint from;
  ASSERT_TRUE(CacheWriter::Resume(path, id, &w, &from).ok());
  EXPECT_EQ(from.next_frame, 6);
  for (std::int64_t f = 6; f < 7; ++f) ASSERT_TRUE(w.AppendFrame(MakeSnapshot(f, 3)).ok());
  ASSERT_TRUE(w.Finish().ok());
  EXPECT_TRUE(ReadAll(path) == whole);
}

TEST_F(CacheTest, ResumeRefusesAnotherSceneAndDamage) {
  const std::string path = Path();
  const std::string good = WriteWholeCache(path);
  CacheIdentity id = MakeIdentity();
  id.scene_hash = 42;
  CacheWriter w;
  CacheCheckpoint from;
  Status st = CacheWriter::Resume(path, id, &w, &from);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "cannot resume: cache '" + path +
                "' was made from another scene "
                "(scene hash 0123456789abcdef, this scene 000000000000002a): simulate it again");
  EXPECT_TRUE(ReadAll(path) == good);  // untouched
  std::string bad = good;
  bad[good.size() / 2] ^= 0x10;
  WriteAll(path, bad);
  st = CacheWriter::Resume(path, MakeIdentity(), &w, &from);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message().find("cannot resume: cache '" + path + "' is corrupted: record "), 0u)
      << st.message();
  EXPECT_TRUE(ReadAll(path) == bad);  // untouched
}

TEST_F(CacheTest, ASecondWriterIsRefusedWhileTheFirstHoldsTheLock) {
  const std::string path = Path();
  const CacheIdentity id = MakeIdentity();
  CacheWriter first;
  ASSERT_TRUE(CacheWriter::Create(path, id, 2, &first).ok());
  ASSERT_TRUE(first.AppendFrame(MakeSnapshot(0, 3)).ok());
  const std::string before = ReadAll(path);
  const std::string want = "cache '" + path +
                           "' is being written by another process (it holds "
                           "the file's lock): wait for it to finish, or choose another cache file";
  CacheWriter second;
  Status st = CacheWriter::Create(path, id, 2, &second);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), want);
  CacheCheckpoint from;
  st = CacheWriter::Resume(path, id, &second, &from);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot resume: " + want);
  EXPECT_TRUE(ReadAll(path) == before);  // neither truncated it
  // Another process is refused the same way.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    CacheWriter w;
    const Status s = CacheWriter::Create(path, id, 2, &w);
    ::_exit(!s.ok() && s.message() == want ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  // A reader needs no lock: it sees the frame written so far.
  CacheReader r;
  ASSERT_TRUE(CacheReader::Open(path, id, &r).ok());
  EXPECT_EQ(r.frames(), 1);
  EXPECT_FALSE(r.complete());
  // The lock goes with the writer.
  first = CacheWriter();
  EXPECT_TRUE(CacheWriter::Create(path, id, 2, &second).ok());
}

TEST_F(CacheTest, AReaderFollowsACacheBeingWritten) {
  const std::string path = Path();
  const CacheIdentity id = MakeIdentity();
  CacheWriter w;
  ASSERT_TRUE(CacheWriter::Create(path, id, 2, &w).ok());
  CacheReader r;
  ASSERT_TRUE(CacheReader::Open(path, id, &r).ok());
  EXPECT_EQ(r.frames(), 0);
  EXPECT_EQ(r.note(), "cache '" + path +
                          "' is incomplete: it has no frames yet and there is no "
                          "end record (its simulate was interrupted or is still running)");
  WriteFrames(&w, 0, 3, 2, 3);
  ASSERT_TRUE(r.Refresh().ok());
  EXPECT_EQ(r.frames(), 3);
  WriteFrames(&w, 3, 7, 2, 3);
  ASSERT_TRUE(w.Finish().ok());
  ASSERT_TRUE(r.Refresh().ok());
  EXPECT_EQ(r.frames(), 7);
  EXPECT_TRUE(r.complete());
  FrameSnapshot s;
  ASSERT_TRUE(r.ReadFrame(6, &s).ok());
  EXPECT_EQ(Dump(s), Dump(MakeSnapshot(6, 3)));
}

TEST_F(CacheTest, CreateRefusesToOverwriteAFileThatIsNotACache) {
  const std::string scene = Write("scene.yaml", "guidesim: 1\nname: precious\n");
  CacheWriter w;
  const Status st = CacheWriter::Create(scene, MakeIdentity(), 2, &w);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "'" + scene +
                              "' exists and is not a guidesim cache: refusing to "
                              "overwrite it (remove it, or choose another cache file)");
  EXPECT_EQ(ReadAll(scene), "guidesim: 1\nname: precious\n");
  // An old cache, even a damaged one, is replaced.
  const std::string old = Path();
  const std::string good = WriteWholeCache(old);
  WriteAll(old, good.substr(0, 25));
  ASSERT_TRUE(CacheWriter::Create(old, MakeIdentity(), 2, &w).ok());
}

TEST_F(CacheTest, TheWriterRefusesWhatTheReaderWouldRefuse) {
  const std::string path = Path();
  CacheWriter w;
  CacheIdentity id = MakeIdentity();
  id.build_id = std::string(5000, 'b');
  Status st = CacheWriter::Create(path, id, 2, &w);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot write cache '" + path +
                              "': the build id is 5000 bytes, more "
                              "than the limit of 4096 bytes");
  id = MakeIdentity(7, 100'001);
  st = CacheWriter::Create(path, id, 2, &w);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot write cache '" + path +
                              "': the body count is 100001, outside "
                              "the limit of 0..100000");
  ASSERT_TRUE(CacheWriter::Create(path, MakeIdentity(), 2, &w).ok());
  st = w.AppendFrame(MakeSnapshot(1, 3));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot write cache '" + path + "': frame 1 given where frame 0 is due");
  st = w.AppendFrame(MakeSnapshot(0, 4));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cannot write cache '" + path +
                              "': frame 0: the snapshot has 4 poses, "
                              "the cache has 3 bodies");
  ASSERT_TRUE(w.AppendFrame(MakeSnapshot(0, 3)).ok());
  st = w.AppendCheckpoint(2, "x");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "cannot write cache '" + path + "': a checkpoint for frame 2 after 1 frames");
  st = w.Finish();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "cannot write cache '" + path + "': only 1 of the shot's 7 frames were written");
  // None of it reached the file: it reads as one good frame.
  CacheReader r;
  ASSERT_TRUE(CacheReader::Open(path, MakeIdentity(), &r).ok());
  EXPECT_EQ(r.frames(), 1);
}

// A record whose length field is huge: refused (past 1 GiB) or taken as a torn tail (within
// it but past the end of the file), never allocated.
TEST_F(CacheTest, AHugeLengthFieldIsRefusedWithoutAllocating) {
  const std::string path = Path();
  const CacheIdentity id = MakeIdentity();
  const std::string good = WriteWholeCache(path, id);
  const auto recs = Records(good);
  auto forge = [&](std::uint64_t length) {
    // Record 1 (frame 0) with its length replaced and its header checksum made right.
    std::string b = good.substr(0, recs[1].first);
    std::string h;
    cache_detail::ByteWriter w(&h);
    w.Bytes("GREC");
    w.U32(2);
    w.U64(length);
    w.U32(cache_detail::Crc32(0, std::string_view(h).substr(4, 12)));
    return b + h + good.substr(recs[1].first + 20);
  };
  struct rusage before {};
  ::getrusage(RUSAGE_SELF, &before);
  const std::string p = Path("huge.gsc");
  WriteAll(p, forge(std::uint64_t{1} << 62));
  CacheReader r;
  Status st = CacheReader::Open(p, id, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "cache '" + p + "' is corrupted: record 1 at byte " +
                              std::to_string(recs[1].first) +
                              ": a frame record declares a payload of "
                              "4611686018427387904 bytes, more than the limit of 1073741824 bytes "
                              "(1 GiB): simulate it again");
  WriteAll(p, forge(std::uint64_t{1} << 29));  // 512 MiB, the file holds a few KiB
  st = CacheReader::Open(p, id, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(r.frames(), 0);
  EXPECT_NE(r.note().find("(a frame record) is cut short"), std::string::npos) << r.note();
  struct rusage after {};
  ::getrusage(RUSAGE_SELF, &after);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 64 * 1024) << "KiB";  // far below 512 MiB
}

// Hostile header fields with right checksums: refused as corruption, naming the limit.
TEST_F(CacheTest, AHostileHeaderIsRefused) {
  auto forge_header = [&](std::uint32_t build_len, const std::string& build, std::int64_t bodies) {
    std::string p;
    cache_detail::ByteWriter w(&p);
    w.Bytes("GSIMCACH");
    w.U32(kCacheFormatVersion);
    w.U32(build_len);
    w.Bytes(build);
    w.U64(1);
    w.F64(30);
    w.I64(7);
    w.I64(bodies);
    w.I64(2);
    std::string rec;
    cache_detail::ByteWriter r(&rec);
    r.Bytes("GREC");
    r.U32(1);
    r.U64(p.size());
    r.U32(cache_detail::Crc32(0, std::string_view(rec).substr(4, 12)));
    r.Bytes(p);
    r.U32(cache_detail::Crc32(cache_detail::Crc32(0, std::string_view(rec).substr(4, 12)), p));
    return rec;
  };
  const std::string p = Path();
  CacheReader r;
  WriteAll(p, forge_header(3, "abc", 1'000'000'000));
  Status st = CacheReader::Inspect(p, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "cache '" + p +
                "' is corrupted: the header record at byte 0: the body "
                "count is 1000000000, outside the limit of 0..100000: simulate it again");
  WriteAll(p, forge_header(0xfffffff0u, "abc", 3));
  st = CacheReader::Inspect(p, &r);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "cache '" + p +
                "' is corrupted: the header record at byte 0: its build "
                "id is 4294967280 bytes, more than the limit of 4096 bytes: simulate it again");
  WriteAll(p, forge_header(3, "abc", 3));
  st = CacheReader::Inspect(p, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(r.identity().build_id, "abc");
  EXPECT_EQ(r.frames(), 0);
}

}  // namespace
}  // namespace guidesim
