#include "spatialpin/util/file_lock.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using FileLockTest = testing::TempDirTest;

TEST_F(FileLockTest, ASecondHolderIsRefusedNamingTheFirstAndTheLockEndsWithIt) {
  const auto path = dir_ / ".lock";
  {
    const FileLock first(path, "batch shard 0/1");
    // flock locks belong to open file descriptions: a second open in this process conflicts too.
    const std::string e = testing::ErrorOf([&] { FileLock second(path, "other"); });
    EXPECT_THAT(e, HasSubstr(path.string()));
    EXPECT_THAT(e, HasSubstr("another run is writing this folder (pid "));
    EXPECT_THAT(e, HasSubstr("batch shard 0/1"));
  }
  const FileLock again(path, "after");  // released
}

TEST_F(FileLockTest, AKilledHolderLeavesNoStaleLock) {
  const auto path = dir_ / ".lock";
  const pid_t child = ::fork();
  if (child == 0) {
    const FileLock held(path, "child");
    ::_exit(0);  // no destructor: the kernel releases it
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_NO_THROW(FileLock(path, "parent"));
}

}  // namespace
}  // namespace spatialpin
