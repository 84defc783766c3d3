// spatialpin.Scene, its objects, Pipeline and reconstruct (pipeline/scene_pipeline.h).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include "bindings.h"
#include "spatialpin/reason/context_text.h"
#include "spatialpin/scene/scene_folder.h"
#include "spatialpin/scene/scene_json.h"
#include "spatialpin/util/error.h"

namespace spatialpin::python {
namespace {

namespace fs = std::filesystem;

// A scene built by `pipeline`, the frame and conversation kept.
std::shared_ptr<PyScene> ReconstructFrame(const std::shared_ptr<const ScenePipeline>& pipeline, const PyFrame& frame) {
  const PythonProgress progress;
  SceneResult r = Released([&] { return pipeline->Reconstruct(frame.frame, progress.Hook()); });
  auto s = std::make_shared<PyScene>();
  s->scene = std::move(r.scene);
  s->frame = std::move(r.frame);
  s->conversation = std::move(r.conversation);
  if (s->conversation) s->pipeline = pipeline;
  return s;
}

std::shared_ptr<PyScene> LoadScene(const fs::path& path) {
  auto s = std::make_shared<PyScene>();
  Released([&] {
    s->scene = ReadSceneFolder(path);
    if (!s->scene.frame_dir.empty() && fs::is_directory(s->scene.frame_dir)) {
      try {
        s->frame = LoadFrame(s->scene.frame_dir);
      } catch (const Error&) {
        // The frame only adds mask colours for compare; a scene stands without it.
      }
    }
    return 0;
  });
  return s;
}

}  // namespace

void RegisterScene(py::module_& m) {
  py::class_<SceneObject>(m, "SceneObject", "One reconstructed object; lengths in metres, world frame x right, y away, z up.")
      .def_readonly("id", &SceneObject::id)
      .def_readonly("name", &SceneObject::name)
      .def_readonly("description", &SceneObject::description)
      .def_readonly("ok", &SceneObject::ok)
      .def_readonly("failure_reason", &SceneObject::failure_reason)
      .def_property_readonly(
          "center_m", [](const SceneObject& o) -> const Eigen::Vector3d& { return o.world_from_object.translation; },
          py::return_value_policy::reference_internal, "(3,) centre in the world frame (shares the scene's memory)")
      .def_property_readonly(
          "world_from_object", [](const SceneObject& o) { return o.world_from_object.Matrix(); },
          "(4, 4) pose: object frame to world")
      .def_property_readonly(
          "axes", [](const SceneObject& o) { return o.world_from_object.RotationMatrix(); },
          "(3, 3) the object's local x, y, z axes as columns (world unit vectors)")
      .def_readonly("size_m", &SceneObject::size_m, "(3,) W, D, H along local x, y, z (shares the scene's memory)")
      .def_property_readonly("tilt_deg", [](const SceneObject& o) { return o.tilt_rad * 180 / M_PI; })
      .def_readonly("tilt_rad", &SceneObject::tilt_rad)
      .def_readonly("mesh_source", &SceneObject::mesh_source)
      .def("__repr__", [](const SceneObject& o) {
        return fmt::format("<spatialpin.SceneObject {} '{}' {}>", o.id, o.name, o.ok ? "ok" : "failed: " + o.failure_reason);
      });

  py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene", "A metric 3D scene (scene.json's content, meshes in memory).")
      .def_property_readonly(
          "objects",
          [](py::object self) {
            py::list out;
            for (SceneObject& o : self.cast<PyScene&>().scene.objects)
              out.append(py::cast(&o, py::return_value_policy::reference_internal, self));
            return out;
          },
          "The objects, in scene.json's order; each shares the scene's memory.")
      .def("object",
           [](py::object self, int id) {
             const SceneObject* o = self.cast<PyScene&>().scene.Find(id);
             if (!o) throw Error(fmt::format("the scene has no object {}", id));
             return py::cast(o, py::return_value_policy::reference_internal, self);
           },
           py::arg("id"), "The object with this id (spatialpin.Error when there is none).")
      .def_property_readonly("frame_dir", [](const PyScene& s) { return s.scene.frame_dir; })
      .def_property_readonly("frame_source", [](const PyScene& s) { return s.scene.frame_source; })
      .def_property_readonly("K", [](const PyScene& s) { return s.scene.camera.K(); })
      .def_property_readonly("world_from_camera", [](const PyScene& s) { return s.scene.world_from_camera.Matrix(); })
      .def_property_readonly("size_m", [](const PyScene& s) -> Eigen::Vector3d { return s.scene.SceneSize(); })
      .def("context", [](const PyScene& s) { return SpatialContextText(s.scene); },
           "The spatial-context text the VLM reads (objects, sizes, directions, relations).")
      .def("to_json", [](const PyScene& s) { return ToPython(SceneToJson(s.scene)); }, "scene.json as a dict.")
      .def(
          "save",
          [](const PyScene& s, const fs::path& path) {
            Released([&] {
              // A copy: writing records the mesh paths in the scene, and the Python object stays as it was.
              Scene written = s.scene;
              WriteSceneFolder(written, path);
              return 0;
            });
          },
          py::arg("path"), "Writes the scene folder: scene.json, meshes/obj_<id>.ply, scene.glb.")
      .def_static("load", &LoadScene, py::arg("path"), "Reads a scene folder (from Scene.save or `spatialpin scene`).")
      .def(
          "to_glb",
          [](const PyScene& s, const fs::path& path) {
            const bool wrote = Released([&] { return WriteSceneGlb(s.scene, path); });
            if (!wrote) throw Error(fmt::format("{}: the scene has no object with a mesh to write", path.string()));
          },
          py::arg("path"), "Writes every placed mesh as one GLB (glTF's y-up convention).")
      .def("__repr__", [](const PyScene& s) {
        int ok = 0;
        for (const auto& o : s.scene.objects) ok += o.ok;
        return fmt::format("<spatialpin.Scene {} objects ({} ok), {}>", s.scene.objects.size(), ok, s.scene.frame_source);
      });

  py::class_<ScenePipeline, std::shared_ptr<ScenePipeline>>(m, "Pipeline", R"(The pipeline with its backends built once, for many frames.

Pipeline(**options) takes the options of spatialpin.reconstruct.)")
      .def(py::init([](const py::kwargs& kwargs) {
             const PipelineOptions options = OptionsFromKwargs(kwargs, "Pipeline");
             return Released([&] { return std::make_shared<ScenePipeline>(options); });
           }))
      .def(
          "reconstruct",
          [](const std::shared_ptr<ScenePipeline>& pipeline, const PyFrame& frame) {
            return ReconstructFrame(pipeline, frame);
          },
          py::arg("frame"), "The frame to a scene (see spatialpin.reconstruct).")
      .def("describe", [](const ScenePipeline& p) { return ToPython(p.Describe()); }, "The effective configuration.");

  m.def(
      "reconstruct",
      [](const PyFrame& frame, const py::kwargs& kwargs) {
        const PipelineOptions options = OptionsFromKwargs(kwargs, "reconstruct");
        const std::shared_ptr<const ScenePipeline> pipeline =
            Released([&] { return std::make_shared<ScenePipeline>(options); });
        return ReconstructFrame(pipeline, frame);
      },
      py::arg("frame"), R"(One frame to a metric 3D scene: what `spatialpin scene` does.

Options (keyword arguments, as the `scene` flags with underscores):
  shot_angle="horizontal"|"top-down"|"bottom-up", depth_lift=bool, icosphere_level=0..4,
  template_alpha, template_beta, template_gamma, threads, seed,
  config=PATH (models config), depth, intrinsics, model_card, segmenter, detector, inpainter,
  reconstructor (backend specs), one_step=bool, ablation="none"|"no-2d"|"no-coarse"|"no-fine"|"no-3d",
  vlm=True | {"base_url", "model", "temperature", "max_tokens", "timeout", "max_image_side", "record", "replay"}.
Progress goes to logging.getLogger("spatialpin") at INFO. Ctrl-C stops it between stages and objects
(KeyboardInterrupt). Errors raise spatialpin.Error with the command's messages.)");
}

}  // namespace spatialpin::python
