// The frame record's codec: bit-exact round trips, the byte layout (little-endian), and
// hostile payloads refused without allocating.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "cache/crc32.h"
#include "cache/snapshot_codec.h"
#include "cache_test_util.h"
#include "scene/model.h"

namespace guidesim {
namespace {

using test::Dump;
using test::MakeSnapshot;

// The cache's limits are the scene's: a cache of a scene the reader accepts is accepted.
static_assert(kMaxCacheBodies == limits::kMaxBodies);
static_assert(kMaxCacheFrames == limits::kMaxFrames);

// A field added to snapshot.h must be added to the codec (snapshot_codec.cpp), to
// docs/cache-format.md and to test::Dump, and kCacheFormatVersion bumped: these sizes (x86-64,
// libstdc++ and libc++ alike) change with any new field, and this test says so.
TEST(SnapshotCodec, EveryFieldOfTheSnapshotIsEncoded) {
  EXPECT_EQ(sizeof(FrameSnapshot), 136u) << "a field was added to FrameSnapshot: encode it";
  EXPECT_EQ(sizeof(BodyPose), 80u) << "a field was added to BodyPose: encode it";
  EXPECT_EQ(sizeof(GuideMark), 80u) << "a field was added to GuideMark: encode it";
  EXPECT_EQ(sizeof(ContactMark), 56u) << "a field was added to ContactMark: encode it";
  EXPECT_EQ(sizeof(GuideSample), 240u) << "a field was added to GuideSample: encode it "
                                          "(snapshot/sample_bytes.h)";
  EXPECT_EQ(sizeof(BodyMesh), 56u) << "a field was added to BodyMesh: encode it";
  EXPECT_EQ(sizeof(TriMesh), 48u) << "a field was added to TriMesh: encode it";
}

TEST(SnapshotCodec, RoundTripsBitForBit) {
  for (std::int64_t frame : {0, 1, 5}) {
    const FrameSnapshot s = MakeSnapshot(frame, 3);
    std::string bytes;
    EncodeSnapshot(s, &bytes);
    FrameSnapshot back;
    ASSERT_TRUE(DecodeSnapshot(bytes, 3, &back).ok());
    EXPECT_EQ(Dump(back), Dump(s));
    // memcmp of the odd doubles themselves (NaN != NaN, -0.0 == 0.0 for operator==).
    EXPECT_EQ(std::memcmp(back.poses[0].position.data(), s.poses[0].position.data(), 24), 0);
    EXPECT_EQ(std::memcmp(back.poses[1].rotation.coeffs().data(),
                          s.poses[1].rotation.coeffs().data(), 32),
              0);
    EXPECT_EQ(test::Bits(back.poses[0].position.x()), test::Bits(-0.0));
    EXPECT_EQ(test::Bits(back.poses[0].position.y()),
              test::Bits(test::QuietNaN(0x1234 + static_cast<std::uint64_t>(frame))));
    EXPECT_EQ(test::Bits(back.poses[1].rotation.w()), test::Bits(test::SignallingNaN(0xbeef)));
    std::string again;
    EncodeSnapshot(back, &again);
    EXPECT_EQ(again, bytes);
  }
}

TEST(SnapshotCodec, EmptySnapshotOfAStaticScene) {
  FrameSnapshot s;
  std::string bytes;
  EncodeSnapshot(s, &bytes);
  EXPECT_EQ(bytes.size(), 8u + 8u + 5 * 4u);
  FrameSnapshot back;
  ASSERT_TRUE(DecodeSnapshot(bytes, 0, &back).ok());
  EXPECT_EQ(Dump(back), Dump(s));
}

// The layout of docs/cache-format.md, byte for byte: little-endian on any host.
TEST(SnapshotCodec, ByteLayoutIsLittleEndian) {
  FrameSnapshot s;
  s.frame = 3;
  s.time = 1.0;
  BodyPose p;
  p.position = Vec3(2.0, -0.0, 0.5);
  p.rotation = Quat(1, 0, 0, 0);
  p.visible = true;
  s.poses.push_back(p);
  std::string b;
  EncodeSnapshot(s, &b);
  auto hex = [](const std::string& x) {
    std::string h;
    for (unsigned char c : x) {
      static const char* d = "0123456789abcdef";
      h += d[c >> 4];
      h += d[c & 15];
    }
    return h;
  };
  // clang-format off
  EXPECT_EQ(hex(b),
            "0300000000000000"   // frame (i64)
            "000000000000f03f"   // time 1.0 (f64)
            "01000000"           // pose count
            "0000000000000040"   // x = 2.0
            "0000000000000080"   // y = -0.0
            "000000000000e03f"   // z = 0.5
            "000000000000f03f"   // w = 1
            "0000000000000000" "0000000000000000" "0000000000000000"  // x y z
            "01"                 // visible
            "00000000" "00000000" "00000000" "00000000");  // guides, contacts, meshes, samples
  // clang-format on
}

// A contact mark and a guidance sample, byte for byte (docs/cache-format.md).
TEST(SnapshotCodec, ContactAndSampleLayout) {
  FrameSnapshot s;
  s.poses.resize(3);
  s.contacts.push_back({Vec3(0, 0, 0), Vec3(0, 1, 0), 2, 0});
  GuideSample g;
  g.body = 1;
  g.time = 0.5;
  g.has_translation = true;
  g.force_saturated = true;
  g.path_dist = 0.25;
  s.samples.push_back(g);
  std::string b;
  EncodeSnapshot(s, &b);
  const std::size_t poses = 8 + 8 + 4 + 3 * 57 + 4;  // frame, time, poses, guide count
  ASSERT_EQ(b.size(), poses + 4 + 56 + 4 + 4 + 197);
  EXPECT_EQ(b.substr(poses + 4 + 48, 8), std::string("\x02\0\0\0\0\0\0\0", 8));  // bodies 2, 0
  const std::size_t sample = poses + 4 + 56 + 4 + 4;
  EXPECT_EQ(b.substr(sample, 4), std::string("\x01\0\0\0", 4));                  // body 1
  EXPECT_EQ(b.substr(sample + 4, 8), std::string("\0\0\0\0\0\0\xe0\x3f", 8));  // 0.5
  EXPECT_EQ(b[sample + 68], '\x03');  // flags: translation, force saturated
  FrameSnapshot back;
  ASSERT_TRUE(DecodeSnapshot(b, 3, &back).ok());
  EXPECT_EQ(Dump(back), Dump(s));
  // An unknown flag, a contact of a body with itself, samples out of time order: refused.
  std::string bad = b;
  bad[sample + 68] = '\x83';  // bit 7: unknown (bits 5 and 6 are the disabled actuators)
  Status st = DecodeSnapshot(bad, 3, &back);
  EXPECT_EQ(st.message(), "a guidance sample has unknown flags");
  s.contacts[0].body_b = 2;
  EXPECT_EQ(ValidateSnapshot(s, 3).message(), "contact 0 names bodies 2 and 2, not two of the 3 bodies");
  s.contacts[0].body_b = 0;
  s.samples.push_back(g);
  s.samples.back().time = 0.25;
  EXPECT_EQ(ValidateSnapshot(s, 3).message(),
            "guidance sample 1 is not after the one before it (time, then body order)");
}

TEST(SnapshotCodec, Crc32IsZlibs) {
  // The check value of CRC-32/ISO-HDLC.
  EXPECT_EQ(cache_detail::Crc32(0, std::string_view("123456789")), 0xcbf43926u);
  EXPECT_EQ(cache_detail::Crc32(cache_detail::Crc32(0, std::string_view("1234")),
                                std::string_view("56789")),
            0xcbf43926u);
}

std::string Encoded(const FrameSnapshot& s) {
  std::string b;
  EncodeSnapshot(s, &b);
  return b;
}

void PutU32(std::string* b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    (*b)[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i));
}

TEST(SnapshotCodec, HugeCountsAreRefusedBeforeAllocating) {
  FrameSnapshot s = MakeSnapshot(2, 3);
  std::string b = Encoded(s);
  FrameSnapshot out;
  // The pose count (at byte 16) set to 2^32 - 1: 245 GB of poses if believed.
  std::string bad = b;
  PutU32(&bad, 16, 0xffffffffu);
  Status st = DecodeSnapshot(bad, 3, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "the pose count is 4294967295, more than the " +
                              std::to_string(b.size() - 20) + " bytes left in the record can hold");
  // The pose count right in size but not the body count.
  st = DecodeSnapshot(b, 4, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "the pose count is 3, the cache has 4 bodies");
  // The guide count, after the 3 poses of 57 bytes.
  bad = b;
  PutU32(&bad, 20 + 3 * 57, 0x40000000u);
  st = DecodeSnapshot(bad, 3, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("the guide count is 1073741824, more than the"), std::string::npos)
      << st.message();
}

TEST(SnapshotCodec, BadIndicesAndFlagsAreRefused) {
  FrameSnapshot out;
  FrameSnapshot s = MakeSnapshot(1, 3, false);
  s.meshes[0].mesh.triangles[2][1] = 4;
  Status st = ValidateSnapshot(s, 3);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "mesh 0 triangle 2 has vertex index 4, outside its 4 vertices");
  std::string b = Encoded(s);
  st = DecodeSnapshot(b, 3, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "mesh 0 triangle 2 has vertex index 4, outside its 4 vertices");

  s = MakeSnapshot(1, 3, false);
  s.guides[0].body = 3;
  st = ValidateSnapshot(s, 3);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "guide 0 names body 3, outside the 3 bodies");

  s = MakeSnapshot(1, 3, false);
  s.meshes.push_back(s.meshes[0]);
  st = ValidateSnapshot(s, 3);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(),
            "mesh 1 names body 2, not after body 2 (they are in body order, once each)");

  // A visible flag of 2 (the first pose's last byte).
  s = MakeSnapshot(1, 3, false);
  b = Encoded(s);
  b[20 + 56] = 2;
  st = DecodeSnapshot(b, 3, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "a visible flag is 2, not 0 or 1");

  // Bytes left over, and a payload cut short.
  b = Encoded(MakeSnapshot(1, 3, false));
  st = DecodeSnapshot(b + "x", 3, &out);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "1 bytes are left after the snapshot");
  for (std::size_t n = 0; n < b.size(); ++n) {
    EXPECT_FALSE(DecodeSnapshot(std::string_view(b).substr(0, n), 3, &out).ok()) << n;
  }
}

}  // namespace
}  // namespace guidesim
