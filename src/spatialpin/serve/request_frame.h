#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace spatialpin::serve {

// One part of a multipart/form-data request.
struct RequestPart {
  std::string name;
  std::string content;
};

// A private temporary folder, removed with everything in it.
class TempFolder {
 public:
  TempFolder();  // throws spatialpin::Error when it cannot be made
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The parts of a POST /v1/scene request written out as a frame folder (in a
// temporary folder that lives as long as this), validated as LoadFrame
// validates one:
//   image     PNG or JPEG (required)
//   depth     16-bit PNG (units of camera's depth_scale_m, default mm) or float32 TIFF (metres)
//   camera    camera.json's JSON
//   objects   objects.json's JSON
//   masks     index PNG (pixel value = id + 1)  |  obj_<id>  one binary PNG per object
//   mesh_<id> the object's own model: GLB, PLY or OBJ (used by the auto and file reconstructors)
// Throws ApiError 400 naming the part for a missing image, an unknown or
// repeated part, a file of the wrong kind, and whatever LoadFrame rejects
// (corrupt images, sizes that disagree, bad JSON).
class RequestFrame {
 public:
  explicit RequestFrame(const std::vector<RequestPart>& parts);
  const std::filesystem::path& dir() const { return dir_.path(); }
  // `message` (an error from reading or reconstructing the frame) with the
  // folder's files named as the request's parts and no server path left.
  std::string Explain(std::string message) const;

 private:
  TempFolder dir_;
  std::map<std::string, std::string> part_of_;  // written path -> part name
};

}  // namespace spatialpin::serve
