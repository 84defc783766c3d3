#pragma once

// An exclusive advisory lock (flock) on a file, held for the object's
// lifetime: two runs writing one output folder would otherwise take each
// other's half-written frames for failures. The kernel drops the lock when
// the process dies, so a killed run never leaves a stale lock behind.

#include <filesystem>
#include <string>

namespace spatialpin {

class FileLock {
 public:
  // Creates `path` if needed and locks it; writes `holder` (e.g. "pid 123,
  // batch shard 0/1") into it. Throws spatialpin::Error naming the file and
  // the holder written there when another process holds it.
  FileLock(const std::filesystem::path& path, const std::string& holder);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace spatialpin
