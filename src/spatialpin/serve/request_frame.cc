#include "spatialpin/serve/request_frame.h"

#include <fmt/format.h>
#include <stdlib.h>

#include <filesystem>
#include <map>
#include <set>

#include "spatialpin/serve/api_error.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/util/error.h"

namespace spatialpin::serve {
namespace {

namespace fs = std::filesystem;

bool StartsWith(const std::string& bytes, std::string_view magic) { return bytes.compare(0, magic.size(), magic) == 0; }
bool IsPng(const std::string& b) { return StartsWith(b, "\x89PNG\r\n\x1a\n"); }
bool IsJpeg(const std::string& b) { return StartsWith(b, "\xff\xd8\xff"); }
bool IsTiff(const std::string& b) {
  return StartsWith(b, std::string_view("II*\0", 4)) || StartsWith(b, std::string_view("MM\0*", 4));
}
bool IsGlb(const std::string& b) { return StartsWith(b, "glTF"); }
bool IsPly(const std::string& b) { return StartsWith(b, "ply\n") || StartsWith(b, "ply\r\n"); }
// OBJ has no magic: text with vertex lines.
bool IsObj(const std::string& b) {
  return b.find('\0') == std::string::npos && (StartsWith(b, "v ") || b.find("\nv ") != std::string::npos);
}

// "<prefix><id>" with a non-negative decimal id of at most 9 digits.
bool IsIdPart(const std::string& name, std::string_view prefix) {
  return name.starts_with(prefix) && name.size() > prefix.size() && name.size() <= prefix.size() + 9 &&
         name.find_first_not_of("0123456789", prefix.size()) == std::string::npos;
}

[[noreturn]] void BadPart(const std::string& part, const std::string& problem) {
  throw ApiError(400, "bad_part", fmt::format("part '{}': {}", part, problem));
}

// The frame-folder file a part becomes.
std::string FileFor(const RequestPart& part) {
  const std::string& b = part.content;
  if (part.name == "image") {
    if (IsPng(b)) return "rgb.png";
    if (IsJpeg(b)) return "rgb.jpg";
    BadPart(part.name, "expected a PNG or JPEG image");
  }
  if (part.name == "depth") {
    if (IsPng(b)) return "depth.png";
    if (IsTiff(b)) return "depth.tiff";
    BadPart(part.name, "expected a 16-bit PNG (depth_scale_m units) or a float32 TIFF (metres)");
  }
  if (part.name == "camera") return "camera.json";
  if (part.name == "objects") return "objects.json";
  if (part.name == "masks") {
    if (!IsPng(b)) BadPart(part.name, "expected an index PNG (pixel value = object id + 1)");
    return "masks/index.png";
  }
  if (IsIdPart(part.name, "obj_")) {
    if (!IsPng(b)) BadPart(part.name, "expected a binary PNG mask");
    return "masks/" + part.name + ".png";
  }
  if (IsIdPart(part.name, "mesh_")) {
    const std::string file = "meshes/obj_" + part.name.substr(5);
    if (IsGlb(b)) return file + ".glb";
    if (IsPly(b)) return file + ".ply";
    if (IsObj(b)) return file + ".obj";
    BadPart(part.name, "expected a mesh: GLB, PLY or OBJ");
  }
  BadPart(part.name, "unknown part (expected image, depth, camera, objects, masks, obj_<id> or mesh_<id>)");
}

}  // namespace

TempFolder::TempFolder() {
  std::string pattern = (fs::temp_directory_path() / "spatialpin-serve-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw Error(fmt::format("{}: cannot create a temporary folder", pattern));
  path_ = pattern;
}

TempFolder::~TempFolder() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

RequestFrame::RequestFrame(const std::vector<RequestPart>& parts) {
  std::set<std::string> seen;
  bool image = false;
  for (const RequestPart& p : parts) {
    if (!seen.insert(p.name).second) BadPart(p.name, "given twice");
    image |= p.name == "image";
  }
  if (!image) throw ApiError(400, "missing_part", "part 'image' is required (a PNG or JPEG)");
  if (seen.count("masks") && seen.size() > 1)
    for (const std::string& name : seen)
      if (name.starts_with("obj_")) BadPart(name, "give either 'masks' (an index PNG) or obj_<id> parts, not both");

  for (const RequestPart& p : parts) {
    const fs::path file = dir() / FileFor(p);
    fs::create_directories(file.parent_path());
    WriteFileAtomic(file, p.content);
    part_of_[file.string()] = p.name;
  }
  try {
    LoadFrame(dir());
  } catch (const Error& e) {
    throw ApiError(400, "bad_frame", Explain(e.what()));
  }
}

std::string RequestFrame::Explain(std::string message) const {
  for (const auto& [file, part] : part_of_)
    for (size_t at; (at = message.find(file)) != std::string::npos;)
      message.replace(at, file.size(), fmt::format("part '{}'", part));
  const std::string folder = dir().string();
  for (size_t at; (at = message.find(folder)) != std::string::npos;) message.replace(at, folder.size(), "request");
  return message;
}

}  // namespace spatialpin::serve
