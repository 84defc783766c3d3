// spatialpin.Frame: a frame from NumPy arrays or a frame folder (scene/frame.h).

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>

#include <opencv2/imgproc.hpp>

#include "bindings.h"
#include <pybind11/eigen.h>
#include "spatialpin/image/image_io.h"
#include "spatialpin/util/error.h"

namespace spatialpin::python {
namespace {

// The C-contiguous array's buffer as a matrix header (no copy).
template <class Array>
cv::Mat MatView(const Array& a, int type) {
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)), type,
                 const_cast<void*>(static_cast<const void*>(a.data())));
}

void CheckImageSize(const py::array& a, const cv::Size& size, const std::string& what) {
  if (a.ndim() != 2 || a.shape(0) != size.height || a.shape(1) != size.width)
    throw Error(fmt::format("Frame: {}: is {} but the rgb image is {}x{} (expected H x W = {} x {})", what,
                            a.ndim() == 2 ? fmt::format("{}x{}", a.shape(1), a.shape(0)) : fmt::format("{}-D", a.ndim()),
                            size.width, size.height, size.height, size.width));
}

cv::Mat DepthFromArray(const py::array& depth, std::optional<double> scale_m, const cv::Size& size, py::list& keep) {
  CheckImageSize(depth, size, "depth");
  cv::Mat m;
  if (py::isinstance<py::array_t<std::uint16_t>>(depth)) {
    const auto a = py::array_t<std::uint16_t, py::array::c_style | py::array::forcecast>::ensure(depth);
    MatView(a, CV_16U).convertTo(m, CV_32F, scale_m.value_or(0.001));
  } else {
    if (scale_m) throw Error("Frame: depth_scale_m: only for uint16 depth (float depth is in metres)");
    if (!py::isinstance<py::array_t<float>>(depth) && !py::isinstance<py::array_t<double>>(depth))
      throw Error("Frame: depth: expected float32 metres or uint16 with depth_scale_m");
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(depth);
    m = MatView(a, CV_32F);
    keep.append(a);
  }
  // As LoadFrame: NaN, inf and negative pixels are invalid (0); copied only when there are some.
  if (!cv::checkRange(m, /*quiet=*/true, nullptr, 0.0, std::numeric_limits<float>::max())) m = SanitizeDepth(m);
  if (cv::countNonZero(m > 0) == 0)
    throw Error("Frame: depth: has no valid depth (every pixel is 0, NaN, inf or negative)");
  return m;
}

cv::Mat MaskFromArray(const py::handle& value, const cv::Size& size, const std::string& what) {
  const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw Error(fmt::format("Frame: {}: expected an H x W bool array", what));
  CheckImageSize(a, size, what);
  return MatView(a, CV_8U) != 0;  // 0/255, a copy
}

FrameObject ObjectFromDict(const py::handle& value, int index) {
  const std::string where = fmt::format("Frame: objects[{}]", index);
  if (!py::isinstance<py::dict>(value)) throw Error(where + ": expected a dict with id, name, description, box");
  const auto d = value.cast<py::dict>();
  if (!d.contains("id")) throw Error(where + ": id: missing");
  FrameObject o;
  o.id = d["id"].cast<int>();
  if (o.id < 0) throw Error(fmt::format("{}: id: {} is negative", where, o.id));
  if (d.contains("name")) o.name = d["name"].cast<std::string>();
  if (d.contains("description")) o.description = d["description"].cast<std::string>();
  if (d.contains("box") && !d["box"].is_none()) {
    const auto box = d["box"].cast<std::vector<double>>();
    if (box.size() != 4) throw Error(where + ": box: expected [x, y, w, h] in pixels");
    o.box = cv::Rect(static_cast<int>(std::lround(box[0])), static_cast<int>(std::lround(box[1])),
                     static_cast<int>(std::lround(box[2])), static_cast<int>(std::lround(box[3])));
  }
  return o;
}

std::shared_ptr<PyFrame> FrameFromArrays(const py::array& rgb, const std::optional<py::array>& depth,
                                         const std::optional<Eigen::Matrix3d>& K, std::optional<double> depth_scale_m,
                                         const std::optional<py::list>& objects, const std::optional<py::dict>& masks,
                                         const std::optional<py::dict>& meshes,
                                         const std::optional<py::dict>& amodal_masks) {
  auto f = std::make_shared<PyFrame>();
  Frame& frame = f->frame;
  if (rgb.ndim() != 3 || rgb.shape(2) != 3 || !py::isinstance<py::array_t<std::uint8_t>>(rgb))
    throw Error("Frame: rgb: expected an H x W x 3 uint8 array (RGB)");
  const auto pixels = py::array_t<std::uint8_t, py::array::c_style>::ensure(rgb);
  const cv::Mat rgb_view(static_cast<int>(pixels.shape(0)), static_cast<int>(pixels.shape(1)), CV_8UC3,
                         const_cast<std::uint8_t*>(pixels.data()));
  cv::cvtColor(rgb_view, frame.rgb, cv::COLOR_RGB2BGR);  // the pipeline reads OpenCV's BGR
  const cv::Size size = frame.rgb.size();
  if (K) frame.camera = PinholeCamera::FromK(*K, size.width, size.height);
  if (depth) frame.depth_m = DepthFromArray(*depth, depth_scale_m, size, f->keep_alive);
  else if (depth_scale_m) throw Error("Frame: depth_scale_m: given without depth");
  std::set<int> ids;
  if (objects) {
    int index = 0;
    for (const auto& item : *objects) {
      frame.objects.push_back(ObjectFromDict(item, index));
      if (!ids.insert(frame.objects.back().id).second)
        throw Error(fmt::format("Frame: objects[{}]: id {} is repeated", index, frame.objects.back().id));
      ++index;
    }
  }
  std::set<int> unnamed;  // as LoadFrame: a mask or mesh without an object names one
  if (masks)
    for (const auto& [key, value] : *masks) {
      const int id = key.cast<int>();
      frame.masks[id] = MaskFromArray(value, size, fmt::format("masks[{}]", id));
      unnamed.insert(id);
    }
  if (amodal_masks)
    for (const auto& [key, value] : *amodal_masks) {
      const int id = key.cast<int>();
      frame.amodal_masks[id] = MaskFromArray(value, size, fmt::format("amodal_masks[{}]", id));
    }
  if (meshes)
    for (const auto& [key, value] : *meshes) {
      const int id = key.cast<int>();
      frame.mesh_paths[id] = py::str(value).cast<std::string>();
      unnamed.insert(id);
    }
  for (const int id : unnamed)
    if (!ids.count(id)) {
      if (id < 0) throw Error(fmt::format("Frame: object id {} is negative", id));
      frame.objects.push_back({id, fmt::format("object {}", id), "", std::nullopt});
      ids.insert(id);
    }
  return f;
}

// A matrix of the frame as an array sharing its memory, alive as long as the frame.
py::object View(const cv::Mat& m, const py::object& owner) {
  if (m.empty()) return py::none();
  if (m.type() == CV_32F)
    return py::array_t<float>({m.rows, m.cols}, {m.step[0], sizeof(float)}, m.ptr<float>(), owner);
  return py::array_t<std::uint8_t>({m.rows, m.cols}, {m.step[0], sizeof(std::uint8_t)}, m.ptr<std::uint8_t>(), owner);
}

py::dict MaskDict(const std::map<int, cv::Mat>& masks, const py::object& owner) {
  py::dict out;
  for (const auto& [id, mask] : masks) out[py::int_(id)] = View(mask, owner).attr("astype")("bool");
  return out;
}

}  // namespace

void RegisterFrame(py::module_& m) {
  using namespace pybind11::literals;
  py::class_<PyFrame, std::shared_ptr<PyFrame>>(m, "Frame", R"(One image and what came with it.

Frame(rgb, depth=None, K=None, depth_scale_m=None, objects=None, masks=None, meshes=None, amodal_masks=None)
  rgb     H x W x 3 uint8, RGB order
  depth   H x W float32 metres (shared, not copied), or uint16 in units of depth_scale_m (default 0.001)
  K       3 x 3 intrinsics; None: the intrinsics backend estimates them
  objects [{"id": int, "name": str, "description": str, "box": [x, y, w, h]}]; only id is required
  masks   {id: H x W bool}: visible masks
  meshes  {id: path}: object meshes (.ply, .obj, .glb)
  amodal_masks {id: H x W bool}: occlusion-free masks, when known (synthetic ground truth)
Frame.load(path) reads a frame folder. Bad input raises spatialpin.Error naming the part.)")
      .def(py::init(&FrameFromArrays), py::arg("rgb"), py::arg("depth") = py::none(), py::arg("K") = py::none(),
           py::arg("depth_scale_m") = py::none(), py::arg("objects") = py::none(), py::arg("masks") = py::none(),
           py::arg("meshes") = py::none(), py::arg("amodal_masks") = py::none())
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            auto f = std::make_shared<PyFrame>();
            f->frame = Released([&] { return LoadFrame(path); });
            return f;
          },
          py::arg("path"), "Reads a frame folder (rgb.png, depth.png, camera.json, objects.json, masks/, meshes/).")
      .def_property(
          "dir", [](const PyFrame& f) { return f.frame.dir.string(); },
          [](PyFrame& f, const std::string& dir) { f.frame.dir = dir; },
          "The frame folder, recorded as the scene's frame_dir (empty for a frame made from arrays).")
      .def_property_readonly(
          "rgb",
          [](const PyFrame& f) {
            py::array_t<std::uint8_t> out({f.frame.rgb.rows, f.frame.rgb.cols, 3});
            cv::Mat view(f.frame.rgb.rows, f.frame.rgb.cols, CV_8UC3, out.mutable_data());
            cv::cvtColor(f.frame.rgb, view, cv::COLOR_BGR2RGB);
            return out;
          },
          "H x W x 3 uint8 RGB (a copy: the frame holds BGR).")
      .def_property_readonly(
          "depth", [](py::object self) { return View(self.cast<const PyFrame&>().frame.depth_m, self); },
          "H x W float32 metres, 0 = invalid, sharing the frame's memory; None without depth.")
      .def_property_readonly(
          "K",
          [](const PyFrame& f) -> std::optional<Eigen::Matrix3d> {
            return f.frame.camera ? std::optional(f.frame.camera->K()) : std::nullopt;
          },
          "3 x 3 intrinsics, or None.")
      .def_property_readonly(
          "objects",
          [](const PyFrame& f) {
            py::list out;
            for (const FrameObject& o : f.frame.objects) {
              py::dict d("id"_a = o.id, "name"_a = o.name, "description"_a = o.description);
              if (o.box) d["box"] = py::make_tuple(o.box->x, o.box->y, o.box->width, o.box->height);
              out.append(d);
            }
            return out;
          },
          "The objects as dicts (id, name, description, box).")
      .def_property_readonly(
          "masks", [](py::object self) { return MaskDict(self.cast<const PyFrame&>().frame.masks, self); },
          "{id: H x W bool} visible masks (copies).")
      .def_property_readonly(
          "amodal_masks", [](py::object self) { return MaskDict(self.cast<const PyFrame&>().frame.amodal_masks, self); },
          "{id: H x W bool} occlusion-free masks (copies), when the frame has them.")
      .def_property_readonly(
          "meshes",
          [](const PyFrame& f) {
            py::dict out;
            for (const auto& [id, path] : f.frame.mesh_paths) out[py::int_(id)] = path.string();
            return out;
          },
          "{id: path} object meshes.")
      .def("__repr__", [](const PyFrame& f) {
        return fmt::format("<spatialpin.Frame {}x{}, {} objects{}>", f.frame.rgb.cols, f.frame.rgb.rows,
                           f.frame.objects.size(), f.frame.depth_m.empty() ? ", no depth" : "");
      });
}

}  // namespace spatialpin::python
