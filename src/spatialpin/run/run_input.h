#pragma once

#include <filesystem>
#include <optional>
#include <vector>

namespace spatialpin {

// What `spatialpin run` was given: a frame folder, or an image file with an
// optional depth file (.png 16-bit in camera.json's depth_scale_m, default
// mm; .tif/.tiff float metres) and camera.json.
struct RunInput {
  std::filesystem::path source;
  std::optional<std::filesystem::path> depth, camera;
};

// The files whose bytes make up the input (for the input stage's digests).
// Throws spatialpin::Error naming a missing file, or --depth/--camera given
// with a frame folder (it holds its own).
std::vector<std::filesystem::path> RunInputFiles(const RunInput& input);

// Validates the input and writes it as a frame folder at `frame_dir`: a frame
// folder is loaded (every file checked) and its parts (FrameFiles) copied,
// nothing else in it; an image, depth and
// camera are each read (a corrupt or mis-sized file fails naming it) and
// copied byte for byte as rgb.png|rgb.jpg, depth.png|depth.tiff and
// camera.json, so a JPEG keeps its EXIF focal length. Other image formats
// are re-encoded as rgb.png.
void WriteRunInputFrame(const RunInput& input, const std::filesystem::path& frame_dir);

}  // namespace spatialpin
