#include "spatialpin/scene/frame.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "spatialpin/image/camera_json.h"
#include "spatialpin/image/frame_limits.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/util/json_file.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

namespace fs = std::filesystem;

constexpr double kDefaultDepthScaleM = 0.001;
const char* const kMeshExtensions[] = {".ply", ".obj", ".glb"};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The id of a file named obj_<id><ext> (ext compared case-insensitively), if it is one.
std::optional<int> ObjectFileId(const fs::path& file, const std::string& ext) {
  const std::string name = file.filename().string();
  if (name.size() <= 4 + ext.size() || name.rfind("obj_", 0) != 0) return std::nullopt;
  if (Lower(name.substr(name.size() - ext.size())) != ext) return std::nullopt;
  const std::string digits = name.substr(4, name.size() - 4 - ext.size());
  if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return std::nullopt;
  return std::stoi(digits);  // at most 9 digits
}

// The one existing file among `names` in `dir`; nullopt when none; an error when several.
std::optional<fs::path> FindOne(const fs::path& dir, std::initializer_list<const char*> names) {
  std::optional<fs::path> found;
  for (const char* name : names) {
    const fs::path p = dir / name;
    if (!fs::exists(p)) continue;
    if (found)
      throw Error(fmt::format("{}: the folder also holds {}; keep one", found->string(), name));
    found = p;
  }
  return found;
}

std::vector<fs::directory_entry> Files(const fs::path& dir) {
  std::vector<fs::directory_entry> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e);
  std::sort(files.begin(), files.end());
  return files;
}

std::map<int, cv::Mat> ReadObjectMasks(const fs::path& dir, cv::Size size) {
  std::vector<std::pair<int, fs::path>> files;
  for (const auto& e : Files(dir))
    if (const auto id = ObjectFileId(e.path(), ".png")) files.emplace_back(*id, e.path());
  if (files.size() > kMaxFrameObjects)  // before reading: each is a full-size image
    throw Error(fmt::format("{}: holds {} object masks; at most {} objects per frame are supported", dir.string(),
                            files.size(), kMaxFrameObjects));
  std::map<int, cv::Mat> masks;
  for (const auto& [id, path] : files) masks[id] = ReadMask(path, size);
  return masks;
}

std::vector<FrameObject> ReadObjects(const fs::path& path, cv::Size image_size) {
  const nlohmann::json doc = ReadJsonFile(path);
  const JsonAt root(doc, path.string());
  std::vector<FrameObject> objects;
  std::set<int> ids;
  if (root.ArraySize() > kMaxFrameObjects)
    root.Fail(fmt::format("lists {} objects; at most {} objects per frame are supported", root.ArraySize(),
                          kMaxFrameObjects));
  for (size_t i = 0; i < root.ArraySize(); ++i) {
    const JsonAt o = root[i];
    FrameObject obj;
    obj.id = o["id"].Int();
    if (obj.id < 0) o["id"].Fail(fmt::format("must be a non-negative integer, got {}", obj.id));
    if (!ids.insert(obj.id).second) o["id"].Fail(fmt::format("repeats id {}", obj.id));
    obj.name = o.Find("name") ? o["name"].String() : fmt::format("object {}", obj.id);
    if (const auto d = o.Find("description")) obj.description = d->String();
    if (const auto b = o.Find("box")) {
      const Eigen::VectorXd v = b->Vector(4);
      // Pixels: beyond this an int would wrap (4294967296 became width 0).
      if (!(v.cwiseAbs().maxCoeff() <= 1e6))
        b->Fail(fmt::format("must be [x, y, w, h] in pixels, each within +-1e6, got [{}, {}, {}, {}]", v[0], v[1], v[2],
                            v[3]));
      const cv::Rect box(static_cast<int>(std::lround(v[0])), static_cast<int>(std::lround(v[1])),
                         static_cast<int>(std::lround(v[2])), static_cast<int>(std::lround(v[3])));
      if (box.width <= 0 || box.height <= 0) b->Fail("must be [x, y, w, h] with positive width and height");
      if ((box & cv::Rect(cv::Point(0, 0), image_size)).empty())
        b->Fail(fmt::format("[{}, {}, {}, {}] lies outside the {}x{} image", box.x, box.y, box.width, box.height,
                            image_size.width, image_size.height));
      obj.box = box;
    }
    objects.push_back(obj);
  }
  return objects;
}

void AddUnnamedObjects(Frame& frame, const std::set<int>& ids) {
  std::set<int> known;
  for (const auto& o : frame.objects) known.insert(o.id);
  for (const int id : ids)
    if (!known.count(id)) frame.objects.push_back({id, fmt::format("object {}", id), "", std::nullopt});
}

void LoadMasks(const fs::path& dir, Frame& frame) {
  const cv::Size size = frame.rgb.size();
  const fs::path index = dir / "masks" / "index.png";
  frame.masks = ReadObjectMasks(dir / "masks", size);
  if (fs::exists(index)) {
    if (!frame.masks.empty())
      throw Error(fmt::format("{}: masks/ holds both index.png and obj_<id>.png files; keep one kind",
                              (dir / "masks").string()));
    frame.masks = ReadIndexMasks(index, size);
  }
  frame.amodal_masks = ReadObjectMasks(dir / "masks_amodal", size);
}

void LoadMeshPaths(const fs::path& dir, Frame& frame) {
  for (const auto& e : Files(dir / "meshes"))
    for (const char* ext : kMeshExtensions)
      if (const auto id = ObjectFileId(e.path(), ext)) {
        const auto [it, inserted] = frame.mesh_paths.emplace(*id, e.path());
        if (!inserted)
          throw Error(fmt::format("{}: holds both {} and {} for object {}; keep one", (dir / "meshes").string(),
                                  it->second.filename().string(), e.path().filename().string(), *id));
      }
}

void CheckSize(const cv::Mat& m, cv::Size size, const std::string& what) {
  if (m.size() != size)
    throw Error(fmt::format("{}: is {}x{} but the rgb image is {}x{}", what, m.cols, m.rows, size.width, size.height));
}

// Refuses a folder holding frame files (by their layout names) that this
// write would not replace: loading would then mix two frames.
void CheckNoForeignFrameFiles(const fs::path& dir, const std::set<fs::path>& planned) {
  if (!fs::exists(dir)) return;
  std::vector<fs::path> candidates;
  for (const auto& e : Files(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("rgb.", 0) == 0 || name.rfind("depth.", 0) == 0 || name == "camera.json" || name == "objects.json")
      candidates.push_back(e.path().filename());
  }
  for (const char* sub : {"masks", "masks_amodal", "meshes"})
    for (const auto& e : Files(dir / sub)) candidates.push_back(fs::path(sub) / e.path().filename());
  for (const auto& rel : candidates) {
    if (rel.filename().string().find(".tmp-") != std::string::npos) continue;  // a killed writer's leftovers
    if (!planned.count(rel))
      throw Error(fmt::format("{}: belongs to no part of the frame being written; writing here would mix two "
                              "frames. Write into an empty folder or remove it",
                              (dir / rel).string()));
  }
}

}  // namespace

fs::path FindFrameImage(const fs::path& dir) {
  return FindOne(dir, {"rgb.png", "rgb.jpg", "rgb.jpeg"}).value_or(fs::path());
}

Frame LoadFrame(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw Error(fmt::format("{}: frame folder does not exist", dir.string()));
  Frame frame;
  frame.dir = dir;
  const fs::path rgb = FindFrameImage(dir);
  if (rgb.empty())
    throw Error(fmt::format("{}: missing; every frame folder needs its image (rgb.jpg or rgb.jpeg also accepted)",
                            (dir / "rgb.png").string()));
  frame.rgb = ReadRgb(rgb);
  const cv::Size size = frame.rgb.size();

  double depth_scale_m = kDefaultDepthScaleM;
  if (const fs::path camera = dir / "camera.json"; fs::exists(camera)) {
    const CameraFile file = ReadCameraJson(camera);
    if (file.camera.width != size.width || file.camera.height != size.height)
      throw Error(fmt::format("{}: says {}x{} but {} is {}x{}", camera.string(), file.camera.width,
                              file.camera.height, rgb.filename().string(), size.width, size.height));
    frame.camera = file.camera;
    depth_scale_m = file.depth_scale_m.value_or(kDefaultDepthScaleM);
  }

  if (const auto depth = FindOne(dir, {"depth.png", "depth.tiff", "depth.tif"})) {
    frame.depth_m = ReadDepth(*depth, depth_scale_m, size);
    if (cv::countNonZero(frame.depth_m) == 0)
      throw Error(fmt::format("{}: has no valid depth (every pixel is 0, NaN, inf or negative)", depth->string()));
  }

  if (const fs::path objects = dir / "objects.json"; fs::exists(objects)) frame.objects = ReadObjects(objects, size);
  LoadMasks(dir, frame);
  LoadMeshPaths(dir, frame);

  std::set<int> ids;
  for (const auto* m : {&frame.masks, &frame.amodal_masks})
    for (const auto& [id, mask] : *m) ids.insert(id);
  for (const auto& [id, path] : frame.mesh_paths) ids.insert(id);
  AddUnnamedObjects(frame, ids);
  return frame;
}

std::vector<fs::path> FrameFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  if (const fs::path rgb = FindFrameImage(dir); !rgb.empty()) files.push_back(rgb.filename());
  if (const auto depth = FindOne(dir, {"depth.png", "depth.tiff", "depth.tif"})) files.push_back(depth->filename());
  for (const char* name : {"camera.json", "objects.json"})
    if (fs::is_regular_file(dir / name)) files.push_back(name);
  for (const auto& [sub, extensions] : {std::pair<const char*, std::vector<std::string>>{"masks", {".png"}},
                                        {"masks_amodal", {".png"}},
                                        {"meshes", {std::begin(kMeshExtensions), std::end(kMeshExtensions)}}})
    for (const auto& e : Files(dir / sub)) {
      const bool part = std::any_of(extensions.begin(), extensions.end(),
                                    [&](const std::string& ext) { return ObjectFileId(e.path(), ext).has_value(); }) ||
                        (std::string(sub) == "masks" && e.path().filename() == "index.png");
      if (part) files.push_back(fs::path(sub) / e.path().filename());
    }
  std::sort(files.begin(), files.end());
  return files;
}

void WriteFrame(const Frame& frame, const fs::path& dir, double depth_scale_m) {
  if (frame.rgb.empty() || frame.rgb.type() != CV_8UC3)
    throw Error(fmt::format("{}: frame to write needs an 8-bit BGR rgb image", (dir / "rgb.png").string()));
  const cv::Size size = frame.rgb.size();
  if (frame.camera && (frame.camera->width != size.width || frame.camera->height != size.height))
    throw Error(fmt::format("{}: camera is {}x{} but the rgb image is {}x{}", (dir / "camera.json").string(),
                            frame.camera->width, frame.camera->height, size.width, size.height));
  if (!frame.depth_m.empty()) {
    CheckSize(frame.depth_m, size, (dir / "depth.png").string());
    if (!frame.camera && depth_scale_m != kDefaultDepthScaleM)
      throw Error(fmt::format("{}: a depth scale of {} m needs a camera to record it in camera.json; without one "
                              "the reader assumes {} m",
                              (dir / "depth.png").string(), depth_scale_m, kDefaultDepthScaleM));
  }
  std::set<int> object_ids;
  for (const auto& o : frame.objects)
    if (o.id < 0 || !object_ids.insert(o.id).second)
      throw Error(fmt::format("{}: object id {} is negative or repeated", (dir / "objects.json").string(), o.id));

  std::set<fs::path> planned = {"rgb.png", "objects.json"};
  if (!frame.depth_m.empty()) planned.insert("depth.png");
  if (frame.camera) planned.insert("camera.json");
  for (const auto& [sub, masks] : {std::pair{"masks", &frame.masks}, std::pair{"masks_amodal", &frame.amodal_masks}})
    for (const auto& [id, mask] : *masks) {
      const fs::path rel = fs::path(sub) / fmt::format("obj_{}.png", id);
      if (id < 0) throw Error(fmt::format("{}: object id must be non-negative", (dir / rel).string()));
      CheckSize(mask, size, (dir / rel).string());
      planned.insert(rel);
    }
  std::map<int, fs::path> mesh_destinations;
  for (const auto& [id, source] : frame.mesh_paths) {
    const std::string ext = Lower(source.extension().string());
    if (std::find(std::begin(kMeshExtensions), std::end(kMeshExtensions), ext) == std::end(kMeshExtensions))
      throw Error(fmt::format("{}: mesh of object {} must be .ply, .obj or .glb", source.string(), id));
    const fs::path rel = fs::path("meshes") / fmt::format("obj_{}{}", id, ext);
    mesh_destinations[id] = rel;
    planned.insert(rel);
  }
  CheckNoForeignFrameFiles(dir, planned);

  for (const char* sub : {"", "masks", "masks_amodal", "meshes"}) {
    std::error_code ec;
    fs::create_directories(dir / sub, ec);
    if (ec) throw Error(fmt::format("{}: cannot create folder: {}", (dir / sub).string(), ec.message()));
  }
  if (!frame.depth_m.empty()) WriteDepthPng16(dir / "depth.png", frame.depth_m, depth_scale_m);
  if (frame.camera) WriteCameraJson(dir / "camera.json", {*frame.camera, depth_scale_m});

  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : frame.objects) {
    nlohmann::json j = {{"id", o.id}, {"name", o.name}, {"description", o.description}};
    if (o.box) j["box"] = {o.box->x, o.box->y, o.box->width, o.box->height};
    objects.push_back(j);
  }
  WriteJsonFileAtomic(dir / "objects.json", objects);

  for (const auto& [id, mask] : frame.masks) WriteMask(dir / "masks" / fmt::format("obj_{}.png", id), mask);
  for (const auto& [id, mask] : frame.amodal_masks)
    WriteMask(dir / "masks_amodal" / fmt::format("obj_{}.png", id), mask);
  for (const auto& [id, rel] : mesh_destinations) {
    const fs::path& source = frame.mesh_paths.at(id);
    const fs::path dest = dir / rel;
    if (fs::absolute(source).lexically_normal() == fs::absolute(dest).lexically_normal()) continue;  // caller writes it
    WriteFileAtomic(dest, ReadFileBytes(source));
  }
  // Last: a folder without its image fails to load, so a cut-short write is never read as a frame.
  WriteRgb(dir / "rgb.png", frame.rgb);
}

}  // namespace spatialpin
