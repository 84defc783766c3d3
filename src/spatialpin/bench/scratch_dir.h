#pragma once

#include <filesystem>
#include <string>

namespace spatialpin::bench {

// A fresh folder under the system temp folder for stages that read or write
// files; removed with everything in it when destroyed, so a stage's inputs
// live exactly as long as its timed body holds on to them.
class ScratchDir {
 public:
  // Throws spatialpin::Error when the folder cannot be created.
  explicit ScratchDir(const std::string& stage);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace spatialpin::bench
