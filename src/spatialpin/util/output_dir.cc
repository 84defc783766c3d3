#include "spatialpin/util/output_dir.h"

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

void PrepareOutputDir(const std::filesystem::path& out, const std::string& marker, bool force,
                      const std::filesystem::path& input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!input.empty() && fs::exists(out) && fs::equivalent(out, input, ec))
    throw Error(fmt::format("{}: the output folder is the input folder; choose another -o", out.string()));
  if (fs::exists(out)) {
    if (!fs::is_directory(out)) throw Error(fmt::format("{}: exists and is not a folder", out.string()));
    const bool empty = fs::is_empty(out);
    if (!empty && !fs::exists(out / marker) && !force)
      throw Error(fmt::format("{}: folder is not empty and holds no {} from an earlier run; "
                              "choose another -o or pass --force",
                              out.string(), marker));
  }
  fs::create_directories(out, ec);
  if (ec) throw Error(fmt::format("{}: cannot create the output folder: {}", out.string(), ec.message()));
}

}  // namespace spatialpin
