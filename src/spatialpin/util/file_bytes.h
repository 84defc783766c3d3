#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace spatialpin {

// The whole file as bytes. Throws spatialpin::Error naming the file when it
// is missing, not a regular file, or cannot be read.
std::string ReadFileBytes(const std::filesystem::path& path);

// Writes `bytes` to a temporary name beside `path` and renames it into place,
// so a run killed mid-write never leaves a half-written `path`. Throws
// spatialpin::Error naming the file when it cannot be written.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace spatialpin
