#include "spatialpin/util/file_lock.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

FileLock::FileLock(const std::filesystem::path& path, const std::string& holder) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(fmt::format("{}: cannot create the lock file: {}", path.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[256] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw Error(fmt::format("{}: another run is writing this folder ({}); wait for it to finish or choose another -o",
                              path.string(), n > 0 ? std::string(buf, static_cast<size_t>(n)) : "holder unknown"));
    throw Error(fmt::format("{}: cannot lock: {}", path.string(), std::strerror(err)));
  }
  if (::ftruncate(fd_, 0) == 0) {
    const std::string text = fmt::format("pid {}, {}", ::getpid(), holder);
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, text.data(), text.size(), 0);
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace spatialpin
