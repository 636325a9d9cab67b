// The file helpers' promises under failure: an atomic write that cannot finish (the disk full, here
// a file-size limit; a rename that cannot happen) leaves no temporary file and the old file intact,
// and an output directory claimed by one process is refused to another until the first ends,
// however it ends.
#include "common/files.h"

#include <gtest/gtest.h>

#include "tests/scratch.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace granscale;

namespace
{
  std::string scratch(const std::string &name)
  {
    const std::string dir = granscale_test::scratch_root() + "files/" + name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
  }
  std::string contents(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Runs `body` in a child process and returns its exit code (-1 if it did not exit).
  template <class Body>
  int in_child(Body body)
  {
    const pid_t pid = fork();
    if (pid == 0)
      _exit(body());
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
} // namespace

TEST(Files, AWriteThatFailsLeavesNoTemporaryFileAndTheOldOneIntact)
{
  const std::string dir = scratch("atomic");
  const std::string path = dir + "/checkpoint.bin";
  write_file_atomically(path, "old state");
  // a process whose files may not grow beyond 100 bytes: the write of 10000 fails as on a full disk
  const int code = in_child([&] {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{100, 100};
    setrlimit(RLIMIT_FSIZE, &limit);
    try
      {
        write_file_atomically(path, std::string(10000, 'x'));
      }
    catch (const FileSystemError &)
      {
        return 0;
      }
    return 1;
  });
  EXPECT_EQ(code, 0) << "the write must fail with FileSystemError";
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_EQ(contents(path), "old state");
  // a rename onto a directory fails: no temporary file either
  std::filesystem::create_directories(dir + "/occupied");
  EXPECT_THROW(write_file_atomically(dir + "/occupied", "new"), FileSystemError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/occupied.tmp"));
}

TEST(Files, AnOutputDirectoryIsOneProcesssAtATime)
{
  const std::string dir = scratch("claimed");
  make_directories(dir + "/run/point_000");
  // another process holds it: refused here, with the directory named
  int to_parent[2], to_child[2];
  ASSERT_EQ(pipe(to_parent), 0);
  ASSERT_EQ(pipe(to_child), 0);
  const pid_t holder = fork();
  if (holder == 0)
    {
      int ok = 1;
      try
        {
          claim_output_directory(dir + "/run");
        }
      catch (...)
        {
          ok = 0;
        }
      char c = char(ok);
      (void)!write(to_parent[1], &c, 1);
      (void)!read(to_child[0], &c, 1); // hold it until told, then end without any clean-up
      _exit(0);
    }
  char claimed = 0;
  ASSERT_EQ(read(to_parent[0], &claimed, 1), 1);
  ASSERT_EQ(claimed, 1);
  try
    {
      claim_output_directory(dir + "/run");
      ADD_FAILURE() << "a directory another process holds was claimed";
    }
  catch (const FileSystemError &e)
    {
      EXPECT_NE(std::string(e.what()).find("in use by another granscale run"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(dir + "/run"), std::string::npos) << e.what();
    }
  // a directory inside it is not the one claimed (a study's points on other ranks claim their own)
  EXPECT_EQ(in_child([&] {
              claim_output_directory(dir + "/run/point_000");
              return 0;
            }),
            0);
  // the holder ends by SIGKILL: the system releases its lock; then this process claims the
  // directory, again and with its points (no second lock of its own), and a process started afresh
  // (util-linux flock, which a forked copy of this one would not be: it shares the lock) is refused
  kill(holder, SIGKILL);
  waitpid(holder, nullptr, 0);
  EXPECT_NO_THROW(claim_output_directory(dir + "/run"));
  EXPECT_NO_THROW(claim_output_directory(dir + "/run"));
  EXPECT_NO_THROW(claim_output_directory(dir + "/run/point_000"));
  const int status = std::system(("flock -n -E 75 '" + dir + "/run/.granscale.lock' true").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 75) << "another process got the lock";
}
