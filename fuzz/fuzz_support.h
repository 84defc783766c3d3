#pragma once

// Shared by the fuzz targets: each defines LLVMFuzzerTestOneInput, feeds the
// bytes to one parser of untrusted text and lets only spatialpin::Error (a
// clear refusal) pass. Anything else — a crash, a sanitizer report, another
// exception type (an "internal error" for the user) — is a finding.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "spatialpin/util/error.h"

namespace spatialpin::fuzz {

inline std::string Text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// Calls fn(); a spatialpin::Error is the parser refusing bad input, which is fine.
template <typename Fn>
void Refusing(Fn&& fn) {
  try {
    fn();
  } catch (const Error&) {
  }
}

// A folder of this process's own for parsers that read files.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("spatialpin-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path WriteScratch(const std::string& name, std::string_view bytes) {
  const auto path = ScratchDir() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

}  // namespace spatialpin::fuzz
