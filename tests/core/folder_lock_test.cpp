// FolderLock (core/atomic_file.h): exclusive holders name themselves and exclude everyone;
// shared holders (a farm render's chunks) exclude only exclusive ones, and one of them leaving
// never deletes the lock file the others hold.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/atomic_file.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using Mode = FolderLock::Mode;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class FolderLockTest : public test::TempDirTest {
 protected:
  fs::path LockFile() const { return dir_ / FolderLock::kLockFileName; }
};

TEST_F(FolderLockTest, ExclusiveExcludesAllAndNamesItsProcess) {
  FolderLock a, b, c;
  ASSERT_TRUE(a.Acquire(dir_.string()).ok());
  EXPECT_EQ(Read(LockFile()), std::to_string(::getpid()) + "\n");
  // flock(2) locks belong to the open file: a second open in this process is refused as
  // another process would be.
  const Status refused = b.Acquire(dir_.string());
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.message(), "output folder '" + dir_.string() +
                                   "' is in use by another guidesim (process " +
                                   std::to_string(::getpid()) +
                                   "): wait for it to finish, or choose another -o");
  EXPECT_FALSE(c.Acquire(dir_.string(), Mode::kShared).ok());
  EXPECT_TRUE(a.Release());
  EXPECT_EQ(Read(LockFile()), "") << "a released lock names no process";
  EXPECT_TRUE(c.Acquire(dir_.string(), Mode::kShared).ok());
}

TEST_F(FolderLockTest, SharedHoldersExcludeOnlyExclusiveOnes) {
  FolderLock a, b, c;
  ASSERT_TRUE(a.Acquire(dir_.string(), Mode::kShared).ok());
  ASSERT_TRUE(b.Acquire(dir_.string(), Mode::kShared).ok());
  EXPECT_EQ(Read(LockFile()), "") << "shared holders write nothing";
  const Status refused = c.Acquire(dir_.string());
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.message(), "output folder '" + dir_.string() +
                                   "' is in use by another guidesim (a render or the chunks of "
                                   "a farm render): wait for it to finish, or choose another -o");
  // One leaves asking to delete the file: b still holds it, so it stays.
  EXPECT_FALSE(a.Release(/*remove_file=*/true));
  EXPECT_TRUE(fs::exists(LockFile()));
  EXPECT_FALSE(c.Acquire(dir_.string()).ok()) << "b still holds the folder";
  // The last one may delete it.
  EXPECT_TRUE(b.Release(/*remove_file=*/true));
  EXPECT_FALSE(fs::exists(LockFile()));
  EXPECT_TRUE(c.Acquire(dir_.string()).ok());
}

TEST_F(FolderLockTest, ANamedFileAndSubject) {
  FolderLock a, b;
  ASSERT_TRUE(a.Acquire(dir_.string(), Mode::kExclusive, ".chunk_00000-00009.lock", "frames 0:9").ok());
  EXPECT_TRUE(fs::exists(dir_ / ".chunk_00000-00009.lock"));
  EXPECT_FALSE(fs::exists(LockFile()));
  const Status refused = b.Acquire(dir_.string(), Mode::kExclusive, ".chunk_00000-00009.lock",
                                   "frames 0:9");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.message().rfind("frames 0:9 is in use by another guidesim (process ", 0), 0u)
      << refused.message();
}

}  // namespace
}  // namespace guidesim
