// The one way input files are read (core/regular_file.h): only regular files, opened without
// blocking, read with a size limit; the reason alone comes back, for each caller's wording.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "core/regular_file.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

class RegularFile : public test::TempDirTest {
 protected:
  // The reason ReadRegularFile gives for `path` with `limit`; the bytes it read in *bytes.
  static std::string Why(const std::string& path, std::uint64_t limit = 1000,
                         std::string* bytes = nullptr) {
    std::string got = "untouched";
    const Status status = ReadRegularFile(path, limit, &got);
    if (!status.ok()) {
      EXPECT_EQ(got, "") << "nothing is returned with a reason";
    }
    if (bytes) *bytes = got;
    return status.message();
  }
};

TEST_F(RegularFile, ReadsARegularFileWholeUpToItsLimit) {
  std::string bytes;
  EXPECT_EQ(Why(Write("a.txt", "hello\n"), 6, &bytes), "");
  EXPECT_EQ(bytes, "hello\n");
  EXPECT_EQ(Why(Write("empty", ""), 0, &bytes), "");
  EXPECT_EQ(bytes, "");
  // Through a symbolic link.
  fs::create_symlink(dir_ / "a.txt", dir_ / "link");
  EXPECT_EQ(Why((dir_ / "link").string(), 6, &bytes), "");
  EXPECT_EQ(bytes, "hello\n");
}

TEST_F(RegularFile, MissingFilesAndFolders) {
  EXPECT_EQ(Why((dir_ / "nope").string()), "no such file");
  EXPECT_EQ(Why((dir_ / "nope" / "x").string()), "no such file");
  EXPECT_EQ(Why((Write("file", "x") + "/below")), "no such file");  // ENOTDIR
  EXPECT_EQ(Why(dir_.string()), "it is a directory");
}

TEST_F(RegularFile, SpecialFilesAreRefusedWithoutBlockingOrReading) {
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(Why(fifo.string()), "it is not a regular file but a FIFO");  // used to block
  EXPECT_EQ(Why("/dev/zero"), "it is not a regular file but a character device");  // never ends
  fs::create_symlink("/dev/zero", dir_ / "zero");
  EXPECT_EQ(Why((dir_ / "zero").string()), "it is not a regular file but a character device");
  // A socket cannot be opened at all: the system's reason, in lower case.
  const fs::path sock = dir_ / "sock";
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock.c_str());
  if (sock.string().size() < sizeof addr.sun_path &&
      ::bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) {
    EXPECT_EQ(Why(sock.string()), "no such device or address");
  }
  ::close(s);
}

TEST_F(RegularFile, PermissionDenied) {
  const std::string path = Write("secret", "x");
  fs::permissions(path, fs::perms::none);
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe) {  // root reads anything
    std::fclose(probe);
    GTEST_SKIP() << "running as root";
  }
  EXPECT_EQ(Why(path), "permission denied");
}

TEST_F(RegularFile, OverTheLimitNamesBothNumbers) {
  const std::string path = Write("big", std::string(1001, 'x'));
  EXPECT_EQ(Why(path, 1000), "it is 1001 bytes, more than the limit of 1000 bytes");
  EXPECT_EQ(Why(path, 1024), "");
  EXPECT_EQ(Why(path, 1000 - 24), "it is 1001 bytes, more than the limit of 976 bytes");
  EXPECT_EQ(Why(Write("k", std::string(2049, 'x')), 2048),
            "it is 2049 bytes, more than the limit of 2048 bytes (2 KiB)");
  // A sparse file past 64 MiB: refused from its size, without reading it.
  const fs::path sparse = dir_ / "sparse";
  Write("sparse", "x");
  fs::resize_file(sparse, (std::uint64_t{64} << 20) + 1);
  EXPECT_EQ(Why(sparse.string(), std::uint64_t{64} << 20),
            "it is 67108865 bytes, more than the limit of 67108864 bytes (64 MiB)");
  EXPECT_EQ(TooLargeReason(536870913, std::uint64_t{512} << 20),
            "it is 536870913 bytes, more than the limit of 536870912 bytes (512 MiB)");
}

// fstat's size is only where reading starts: a file that says 0 bytes (as those of /proc do)
// or that grew since is read to its end, but never past the limit.
TEST_F(RegularFile, ReadsPastTheSizeFstatGaveButNotPastTheLimit) {
  std::string bytes;
  EXPECT_EQ(Why("/proc/self/status", 1 << 20, &bytes), "");
  EXPECT_NE(bytes.find("Name:"), std::string::npos);
  EXPECT_EQ(Why("/proc/self/status", 10),
            "it grew to more than the limit of 10 bytes while being read");
}

TEST_F(RegularFile, OpenRegularFileStreamsRegularFilesOnly) {
  std::FILE* f = nullptr;
  const Status opened = OpenRegularFile(Write("a", "abc"), &f);
  ASSERT_TRUE(opened.ok()) << opened.message();
  ASSERT_NE(f, nullptr);
  char buf[4] = {};
  EXPECT_EQ(std::fread(buf, 1, 3, f), 3u);
  EXPECT_EQ(std::string(buf), "abc");
  std::fclose(f);
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(OpenRegularFile(fifo.string(), &f).message(), "it is not a regular file but a FIFO");
  EXPECT_EQ(f, nullptr);
  EXPECT_EQ(OpenRegularFile(dir_.string(), &f).message(), "it is a directory");
  EXPECT_EQ(f, nullptr);
  EXPECT_EQ(OpenRegularFile((dir_ / "nope").string(), &f).message(), "no such file");
  EXPECT_EQ(f, nullptr);
}

}  // namespace
}  // namespace guidesim
