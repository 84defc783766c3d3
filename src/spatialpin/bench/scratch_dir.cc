#include "spatialpin/bench/scratch_dir.h"

#include <random>

#include <fmt/format.h>
#include <unistd.h>

#include "spatialpin/util/error.h"

namespace spatialpin::bench {

namespace fs = std::filesystem;

ScratchDir::ScratchDir(const std::string& stage) {
  // The pid and a random tag keep concurrent bench runs apart; the name is not
  // an input of any stage, so it need not be reproducible.
  std::random_device random;
  const fs::path base = fs::temp_directory_path();
  for (int attempt = 0; attempt < 8; ++attempt) {
    path_ = base / fmt::format("spatialpin-bench-{}-{}-{:08x}", stage, ::getpid(), random());
    std::error_code ec;
    if (fs::create_directory(path_, ec)) return;
  }
  throw Error(fmt::format("bench {}: cannot create a scratch folder in {}", stage, base.string()));
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);  // best effort: a destructor must not throw
}

}  // namespace spatialpin::bench
