#pragma once

// Shared pieces of the `spatialpin` Python module: the objects Python holds,
// JSON <-> Python conversion, and running a long C++ call with the GIL
// released, its progress in Python's logging and Ctrl-C stopping it.

#include <pybind11/pybind11.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "spatialpin/pipeline/cancelled.h"
#include "spatialpin/pipeline/scene_pipeline.h"
#include "spatialpin/scene/frame.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin::python {

namespace py = pybind11;

// A frame as Python holds it. `keep_alive` owns the NumPy buffers the frame's
// matrices share (zero-copy input), so they live as long as the frame.
struct PyFrame {
  Frame frame;
  py::list keep_alive;
};

// A scene with what later calls need: the frame it came from (mask colours
// for compare), and the VLM conversation when it was built with one, with
// the pipeline that owns the conversation's VLM client.
struct PyScene {
  Scene scene;
  std::optional<Frame> frame;
  std::shared_ptr<VlmPipeline> conversation;
  std::shared_ptr<const ScenePipeline> pipeline;
};

py::object ToPython(const nlohmann::json& j);
nlohmann::json FromPython(const py::handle& value);

// The pipeline's options from keyword arguments named like the `scene` flags
// (shot_angle="top-down", icosphere_level=2, segmenter="grabcut", vlm=True or
// vlm={"replay": DIR, ...}, config=PATH, ...). TypeError for an unknown one,
// naming `what`.
PipelineOptions OptionsFromKwargs(const py::kwargs& kwargs, const std::string& what);

// Progress lines go to logging.getLogger("spatialpin").info. Each report also
// checks for Ctrl-C (and for an exception raised by a logging handler); then
// the C++ call stops there (pipeline/cancelled.h) and the Python exception is
// raised once the call has unwound.
class PythonProgress {
 public:
  PythonProgress();
  // Called from C++ with the GIL released; takes it for the report.
  void operator()(const std::string& what) const;
  SceneProgress Hook() const {
    return [this](const std::string& what) { (*this)(what); };
  }

 private:
  py::object info_;
};

// Runs `call` with the GIL released; a cancellation raises the pending
// Python exception (KeyboardInterrupt) once the C++ stack has unwound.
template <class F>
auto Released(F&& call) {
  try {
    py::gil_scoped_release release;
    return call();
  } catch (const Cancelled&) {
    throw py::error_already_set();
  }
}

void RegisterFrame(py::module_& m);
void RegisterScene(py::module_& m);
void RegisterReason(py::module_& m);
void RegisterPlan(py::module_& m);
void RegisterData(py::module_& m);
void RegisterBench(py::module_& m);

}  // namespace spatialpin::python
