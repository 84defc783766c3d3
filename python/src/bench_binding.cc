// The C++ side of python/benchmarks/bench_binding.py: the same calls timed without
// Python, so the benchmark can state the binding's own overhead.

#include <pybind11/stl/filesystem.h>

#include <chrono>

#include "bindings.h"
#include "spatialpin/reason/geometric_answerer.h"

namespace spatialpin::python {

void RegisterBench(py::module_& m) {
  m.def(
      "_cpp_reconstruct_seconds",
      [](const std::filesystem::path& frame_dir, const py::kwargs& kwargs) {
        const PipelineOptions options = OptionsFromKwargs(kwargs, "_cpp_reconstruct_seconds");
        return Released([&] {
          const auto start = std::chrono::steady_clock::now();
          const ScenePipeline pipeline(options);
          const SceneResult r = pipeline.Reconstruct(frame_dir);
          return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        });
      },
      py::arg("frame_dir"), "Seconds for ScenePipeline(options).Reconstruct(frame_dir) in C++ alone.");
  m.def(
      "_cpp_ask_seconds",
      [](const PyScene& scene, const std::string& question, int calls) {
        const auto start = std::chrono::steady_clock::now();
        std::size_t chars = 0;  // used, so the loop is not optimised away
        for (int i = 0; i < calls; ++i) chars += AnswerGeometric(scene.scene, question).text.size();
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return chars > 0 ? s : -1.0;
      },
      py::arg("scene"), py::arg("question"), py::arg("calls"), "Seconds for `calls` AnswerGeometric calls in C++.");
}

}  // namespace spatialpin::python
