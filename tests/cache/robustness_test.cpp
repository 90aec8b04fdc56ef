// Random damage to a valid cache (a fixed seed, so every run tries the same files): bit flips,
// overwritten runs, inserted and deleted bytes, records repeated, swapped or dropped, cuts and
// appended garbage. The reader must never crash or read out of bounds (the suite also runs
// under ASan and UBSan), and whenever it accepts a file, every frame it offers is the genuine
// frame that was written: damage is an error or shortens the cache, it never alters a frame.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "cache/crc32.h"
#include "cache/cache.h"
#include "cache_test_util.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

using test::Dump;
using test::MakeIdentity;
using test::MakeSnapshot;

class CacheRobustness : public test::TempDirTest {};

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

TEST_F(CacheRobustness, RandomDamageIsAnErrorOrAGenuinePrefix) {
  const CacheIdentity id = MakeIdentity(5, 3);
  const std::string path = (dir_ / "good.gsc").string();
  {
    CacheWriter w;
    ASSERT_TRUE(CacheWriter::Create(path, id, 2, &w).ok());
    for (std::int64_t f = 0; f < id.frame_count; ++f) {
      if (w.CheckpointDue()) {
        ASSERT_TRUE(w.AppendCheckpoint(f, test::FakeState(f)).ok());
      }
      ASSERT_TRUE(w.AppendFrame(MakeSnapshot(f, 3)).ok());
    }
    ASSERT_TRUE(w.Finish().ok());
  }
  std::ifstream in(path, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), {});
  const auto recs = Records(good);
  std::vector<std::string> originals;
  for (std::int64_t f = 0; f < id.frame_count; ++f) originals.push_back(Dump(MakeSnapshot(f, 3)));

  std::mt19937_64 rng(20261216);
  auto pick = [&](std::size_t n) {
    return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1));
  };
  const std::string bad_path = (dir_ / "bad.gsc").string();
  const int fd = ::open(bad_path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  int accepted = 0, refused = 0;
  for (int iter = 0; iter < 2000; ++iter) {
    std::string b = good;
    const int kind = static_cast<int>(rng() % 8);
    switch (kind) {
      case 0:  // a few bit flips
        for (int k = 0, n = 1 + static_cast<int>(rng() % 8); k < n; ++k) {
          b[pick(b.size())] ^= static_cast<char>(1 << (rng() % 8));
        }
        break;
      case 1: {  // a run overwritten with random bytes
        const std::size_t at = pick(b.size()), n = std::min(b.size() - at, 1 + pick(64));
        for (std::size_t k = 0; k < n; ++k) b[at + k] = static_cast<char>(rng());
        break;
      }
      case 2:  // bytes inserted
        b.insert(pick(b.size()), std::string(1 + pick(16), static_cast<char>(rng())));
        break;
      case 3:  // bytes deleted
        b.erase(pick(b.size()), 1 + pick(16));
        break;
      case 4: {  // a record repeated
        const auto& r = recs[1 + pick(recs.size() - 1)];
        b.insert(recs[1 + pick(recs.size() - 1)].first, good.substr(r.first, r.second));
        break;
      }
      case 5: {  // two records swapped (or one dropped)
        const std::size_t i = 1 + pick(recs.size() - 1), j = 1 + pick(recs.size() - 1);
        std::string out = good.substr(0, recs[1].first);
        for (std::size_t k = 1; k < recs.size(); ++k) {
          const std::size_t src = k == i ? j : k == j ? i : k;
          if (rng() % 16 == 0) continue;  // dropped
          out += good.substr(recs[src].first, recs[src].second);
        }
        b = out;
        break;
      }
      case 6:  // cut
        b.resize(pick(b.size()));
        break;
      default:  // garbage appended
        for (std::size_t k = 0, n = 1 + pick(100); k < n; ++k)
          b.push_back(static_cast<char>(rng()));
        break;
    }
    // Rewritten in place (no truncation to zero and reallocation of blocks each time).
    ASSERT_EQ(::pwrite(fd, b.data(), b.size(), 0), static_cast<ssize_t>(b.size()));
    ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(b.size())), 0);
    CacheReader r;
    const Status st = CacheReader::Open(bad_path, id, &r);
    if (!st.ok()) {
      ++refused;
      EXPECT_NE(st.message().find(bad_path), std::string::npos) << st.message();
      continue;
    }
    ++accepted;
    ASSERT_LE(r.frames(), id.frame_count);
    for (std::int64_t f = 0; f < r.frames(); ++f) {
      FrameSnapshot s;
      const Status rs = r.ReadFrame(f, &s);
      ASSERT_TRUE(rs.ok()) << rs.message();
      ASSERT_EQ(Dump(s), originals[static_cast<std::size_t>(f)])
          << "iteration " << iter << " (damage " << kind << ") altered frame " << f;
    }
    std::optional<CacheCheckpoint> cp;
    ASSERT_TRUE(r.CheckpointAtOrBefore(r.frames(), &cp).ok());
    if (cp) {
      EXPECT_EQ(cp->payload, test::FakeState(cp->next_frame));
    }
  }
  ::close(fd);
  // Both outcomes were exercised (cuts and dropped checkpoints give valid prefixes).
  EXPECT_GT(accepted, 50);
  EXPECT_GT(refused, 1000);
}

}  // namespace
}  // namespace guidesim
