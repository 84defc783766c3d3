#include "spatialpin/run/run_input.h"

#include <algorithm>
#include <cctype>
#include <string>

#include <fmt/format.h>

#include "spatialpin/image/camera_json.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace fs = std::filesystem;
namespace {

std::string LowerExtension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void CopyBytes(const fs::path& from, const fs::path& to) { WriteFileAtomic(to, ReadFileBytes(from)); }

// Copies the frame's own parts (FrameFiles), not whatever else sits in the
// folder: a symlinked folder beside them once pulled 99 MB of unrelated files
// into 00_input. A part that is a link to a file is copied as its bytes.
void CopyFrameFolder(const fs::path& from, const fs::path& to) {
  for (const fs::path& rel : FrameFiles(from)) {
    fs::create_directories((to / rel).parent_path());
    CopyBytes(from / rel, to / rel);
  }
}

}  // namespace

std::vector<fs::path> RunInputFiles(const RunInput& input) {
  if (!fs::exists(input.source))
    throw Error(fmt::format("{}: no such image or frame folder", input.source.string()));
  if (fs::is_directory(input.source)) {
    if (input.depth || input.camera)
      throw Error(fmt::format("{}: --depth and --camera are for an image input; a frame folder holds its own "
                              "depth.png and camera.json",
                              input.source.string()));
    return {input.source};
  }
  std::vector<fs::path> files{input.source};
  for (const auto& extra : {input.depth, input.camera}) {
    if (!extra) continue;
    if (!fs::is_regular_file(*extra)) throw Error(fmt::format("{}: no such file", extra->string()));
    files.push_back(*extra);
  }
  return files;
}

void WriteRunInputFrame(const RunInput& input, const fs::path& frame_dir) {
  RunInputFiles(input);  // the same checks first
  if (fs::is_directory(input.source)) {
    LoadFrame(input.source);
    fs::create_directories(frame_dir);
    CopyFrameFolder(input.source, frame_dir);
    return;
  }
  const cv::Mat rgb = ReadRgb(input.source);
  std::optional<CameraFile> camera;
  if (input.camera) {
    camera = ReadCameraJson(*input.camera);
    if (camera->camera.width != rgb.cols || camera->camera.height != rgb.rows)
      throw Error(fmt::format("{}: the camera is {}x{} but the image {} is {}x{}", input.camera->string(),
                              camera->camera.width, camera->camera.height, input.source.string(), rgb.cols, rgb.rows));
  }
  std::string depth_name;
  if (input.depth) {
    const std::string ext = LowerExtension(*input.depth);
    if (ext == ".png") {
      depth_name = "depth.png";
    } else if (ext == ".tif" || ext == ".tiff") {
      depth_name = "depth.tiff";
    } else {
      throw Error(fmt::format("{}: depth must be a 16-bit .png or a float32 .tif/.tiff", input.depth->string()));
    }
    ReadDepth(*input.depth, camera && camera->depth_scale_m ? *camera->depth_scale_m : 0.001, rgb.size());
  }
  fs::create_directories(frame_dir);
  if (input.camera) CopyBytes(*input.camera, frame_dir / "camera.json");
  if (input.depth) CopyBytes(*input.depth, frame_dir / depth_name);
  // The image last: a frame cut short has no rgb and fails to load (as WriteFrame does).
  const std::string ext = LowerExtension(input.source);
  if (ext == ".png") {
    CopyBytes(input.source, frame_dir / "rgb.png");
  } else if (ext == ".jpg" || ext == ".jpeg") {
    CopyBytes(input.source, frame_dir / "rgb.jpg");
  } else {
    WriteRgb(frame_dir / "rgb.png", rgb);
  }
}

}  // namespace spatialpin
