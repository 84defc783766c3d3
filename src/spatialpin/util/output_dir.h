#pragma once

#include <filesystem>
#include <string>

namespace spatialpin {

// Makes `out` ready for a command's outputs without touching a user's files:
// a missing or empty folder is fine; a folder holding `marker` (a file this
// command wrote before) is reused; anything else is refused unless `force`.
// The input folder itself is always refused.
void PrepareOutputDir(const std::filesystem::path& out, const std::string& marker, bool force,
                      const std::filesystem::path& input = {});

}  // namespace spatialpin
