// spatialpin.synth and spatialpin.eval_vqa (synth/, eval/vqa/).

#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include "bindings.h"
#include "spatialpin/eval/vqa/pipeline_answerers.h"
#include "spatialpin/eval/vqa/vqa_runner.h"
#include "spatialpin/models/registry.h"
#include "spatialpin/synth/synth_dataset.h"
#include "spatialpin/util/error.h"

namespace spatialpin::python {
namespace {

namespace fs = std::filesystem;

py::dict QuestionToPython(const vqa::BenchQuestion& q) {
  using namespace pybind11::literals;
  py::list frames;
  for (const auto& f : q.frames) frames.append(f.string());
  return py::dict("id"_a = q.id, "frames"_a = frames, "category"_a = q.category, "kind"_a = q.kind,
                  "template"_a = q.family, "question"_a = q.question, "objects"_a = q.objects);
}

}  // namespace

void RegisterData(py::module_& m) {
  m.def(
      "synth",
      [](const fs::path& out_dir, int scenes, std::uint64_t seed, int min_objects, int max_objects, int width,
         int height, bool force) {
        synth::SynthOptions options;
        options.min_objects = min_objects;
        options.max_objects = max_objects;
        options.width = width;
        options.height = height;
        options.Validate();
        return ToPython(Released([&] { return synth::WriteSynthDataset(out_dir, scenes, seed, options, force); }));
      },
      py::arg("out_dir"), py::arg("scenes"), py::arg("seed"), py::arg("min_objects") = 1, py::arg("max_objects") = 7,
      py::arg("width") = 640, py::arg("height") = 480, py::arg("force") = false,
      R"(Writes `scenes` synthetic tabletop frame folders with exact ground truth and questions
(`spatialpin synth`): out_dir/scene_NNNN/ and index.json. Returns the index as a dict.)");

  m.def(
      "eval_vqa",
      [](const fs::path& bench, const py::object& answerer, const std::optional<fs::path>& out, int jobs,
         const py::kwargs& kwargs) {
        const auto questions = vqa::ReadBenchmark(bench);
        if (questions.empty()) throw Error(bench.string() + ": the benchmark holds no questions");
        PipelineOptions options = OptionsFromKwargs(kwargs, "eval_vqa");
        // The VLM-alone baseline asks a VLM of its own: the scenes need none.
        std::unique_ptr<Vlm> baseline;
        if (py::isinstance<py::str>(answerer) && answerer.cast<std::string>() == "vlm-only" && options.vlm) {
          baseline = MakeVlm(*options.vlm);
          options.vlm.reset();
        }
        const PythonProgress progress;
        const auto pipeline = Released([&] { return std::make_unique<ScenePipeline>(options); });
        vqa::PipelineScenes scenes(*pipeline, baseline.get());
        vqa::Answerer answer;
        std::string answerer_name = "python";
        if (py::isinstance<py::str>(answerer)) {
          answerer_name = answerer.cast<std::string>();
          answer = scenes.Named(answerer_name);
        } else if (PyCallable_Check(answerer.ptr())) {
          // Python code answers one question at a time, under the GIL.
          answer = [&answerer](const vqa::BenchQuestion& q, const std::vector<const Scene*>& scenes) {
            py::gil_scoped_acquire acquire;
            py::list py_scenes;
            for (const Scene* s : scenes) {
              auto copy = std::make_shared<PyScene>();
              copy->scene = *s;
              py_scenes.append(copy);
            }
            try {
              return answerer(QuestionToPython(q), py_scenes).cast<std::string>();
            } catch (py::error_already_set& e) {
              if (e.matches(PyExc_KeyboardInterrupt)) {
                e.restore();
                throw Cancelled();
              }
              throw Error(fmt::format("{}: the answerer raised {}", q.id, e.what()));
            } catch (const py::cast_error&) {
              throw Error(fmt::format("{}: the answerer must return the reply as a str", q.id));
            }
          };
        } else {
          throw py::type_error("eval_vqa: answerer: expected \"geometric\", \"vlm\", \"vlm-only\" or a callable");
        }
        const vqa::VqaRun run = Released([&] {
          progress(fmt::format("{} questions", questions.size()));
          vqa::VqaRun r = vqa::RunVqa(questions, std::ref(scenes), answer, {.jobs = jobs});
          if (out) {
            nlohmann::json config = pipeline->Describe();
            config["bench"] = bench.string();
            config["answerer"] = answerer_name;
            config["questions"] = questions.size();
            vqa::WriteVqaRun(r, *out, fmt::format("{} — {} answerer", bench.string(), answerer_name), config);
          }
          return r;
        });
        return ToPython(vqa::ToJson(run.summary));
      },
      py::arg("bench"), py::arg("answerer") = "geometric", py::arg("out") = py::none(), py::arg("jobs") = 1,
      R"(Answers and scores a VQA benchmark (`spatialpin eval vqa`): a questions .jsonl or a synth folder.

answerer: "geometric" (the direct-3D baseline), "vlm" (the VLM with SpatialPIN's context; give vlm=),
"vlm-only" (the VLM alone: image(s) and question; give vlm=) or a callable (question: dict, scenes: [Scene])
-> reply text, scored as the paper scores a VLM's reply. out: also write results.jsonl, summary.json, summary.md there.
Keyword options are reconstruct's. Returns the metrics: {"all": {...}, "<category>": {...}, ...}.)");
}

}  // namespace spatialpin::python
