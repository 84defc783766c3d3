// The `spatialpin._native` extension: the native core for Python. The
// package's __init__.py re-exports it with the logging setup.

#include <Python.h>

#include "bindings.h"
#include "spatialpin/plan/plan_task.h"
#include "spatialpin/util/error.h"

namespace spatialpin::python {

py::object ToPython(const nlohmann::json& j) {
  // Never released: a static Python object must not be freed after the interpreter is.
  static const auto* loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(j.dump());
}

nlohmann::json FromPython(const py::handle& value) {
  static const auto* dumps = new py::object(py::module_::import("json").attr("dumps"));
  return nlohmann::json::parse((*dumps)(value).cast<std::string>());
}

PythonProgress::PythonProgress()
    : info_(py::module_::import("logging").attr("getLogger")("spatialpin").attr("info")) {}

void PythonProgress::operator()(const std::string& what) const {
  py::gil_scoped_acquire acquire;
  try {
    info_("%s", what);
  } catch (py::error_already_set& e) {
    e.restore();  // raised again by Released once the C++ call has unwound
    throw Cancelled();
  }
  if (PyErr_CheckSignals() != 0) throw Cancelled();
}

}  // namespace spatialpin::python

PYBIND11_MODULE(_native, m) {
  namespace sp = spatialpin::python;
  namespace py = pybind11;
  m.doc() = "spatialpin's native core: one image to a metric 3D scene, spatial questions, motion plans.";
  static py::exception<spatialpin::Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<spatialpin::NoPathError> no_path(m, "NoPathError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const spatialpin::NoPathError& e) {
      no_path(e.what());
    } catch (const spatialpin::Error& e) {
      error(e.what());
    }
  });
  m.attr("__version__") = SPATIALPIN_VERSION;
  sp::RegisterFrame(m);
  sp::RegisterScene(m);
  sp::RegisterReason(m);
  sp::RegisterPlan(m);
  sp::RegisterData(m);
  sp::RegisterBench(m);
}
