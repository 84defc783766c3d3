// spatialpin.ask and spatialpin.compare (reason/).

#include <pybind11/stl.h>

#include <fmt/format.h>

#include "bindings.h"
#include "spatialpin/reason/answer.h"
#include "spatialpin/reason/answer_parse.h"
#include "spatialpin/reason/change_answers.h"
#include "spatialpin/reason/geometric_answerer.h"
#include "spatialpin/reason/object_association.h"
#include "spatialpin/reason/scene_compare.h"
#include "spatialpin/util/error.h"

namespace spatialpin::python {
namespace {

// The VLM's reply as an Answer: its text, its reasoning as the evidence, and
// the length or angle it states.
Answer FromVlm(const VlmAnswer& v) {
  Answer a;
  a.text = v.answer;
  a.evidence = v.reasoning;
  if (auto length = ParseQuantity(v.answer, Dimension::kLength, "cm")) {
    a.value_si = length->value_si;
    a.unit_si = "m";
  } else if (auto angle = ParseQuantity(v.answer, Dimension::kAngle)) {
    a.value_si = angle->value_si;
    a.unit_si = "rad";
  }
  a.template_family = "vlm";
  return a;
}

}  // namespace

void RegisterReason(py::module_& m) {
  py::class_<Answer>(m, "Answer", "One answer: .text for a person, .value_si (metres or radians) for numbers, .evidence.")
      .def_readonly("text", &Answer::text)
      .def_readonly("value_si", &Answer::value_si, "metres or radians (counts as numbers); None when not a number")
      .def_readonly("unit_si", &Answer::unit_si)
      .def_readonly("yes", &Answer::yes, "True/False for yes-no questions, else None")
      .def_readonly("object_ids", &Answer::object_ids)
      .def_readonly("axis", &Answer::axis)
      .def_readonly("template", &Answer::template_family)
      .def_readonly("evidence", &Answer::evidence, "the numbers the answer rests on, in cm and degrees")
      .def_property_readonly("type", [](const Answer& a) { return ToString(a.type); })
      .def("to_dict", [](const Answer& a, const std::string& question) { return ToPython(AnswerToJson(question, a)); },
           py::arg("question") = "", "The answer as `spatialpin ask --json` prints it.")
      .def("__repr__", [](const Answer& a) { return fmt::format("<spatialpin.Answer '{}'>", a.text); });

  m.def(
      "ask",
      [](const PyScene& scene, const std::string& question, const std::string& answerer) {
        if (answerer == "geometric") return AnswerGeometric(scene.scene, question);
        if (answerer != "vlm") throw Error(fmt::format("ask: answerer '{}': expected geometric or vlm", answerer));
        if (!scene.conversation)
          throw Error("ask: answerer vlm: the scene was built without a VLM; reconstruct it with vlm=...");
        return FromVlm(Released([&] { return scene.conversation->Ask(question); }));
      },
      py::arg("scene"), py::arg("question"), py::arg("answerer") = "geometric",
      R"(Answers a spatial question about the scene.

answerer="geometric": template questions from the 3D scene alone (no VLM); others get type "not_template".
answerer="vlm": the scene's VLM conversation (the scene must come from reconstruct(..., vlm=...)).)");

  m.def(
      "compare",
      [](const PyScene& a, const PyScene& b, const std::vector<std::string>& questions, bool color) {
        return ToPython(Released([&] {
          std::map<int, Eigen::Vector3d> colors_a, colors_b;
          if (color && a.frame && b.frame) {
            colors_a = MeanMaskColors(*a.frame);
            colors_b = MeanMaskColors(*b.frame);
          }
          const SceneChange change = CompareScenes(a.scene, b.scene, colors_a, colors_b);
          nlohmann::json j = SceneChangeToJson(change);
          nlohmann::json answers = nlohmann::json::array();
          for (const auto& q : questions) {
            nlohmann::json answer = ChangeAnswerToJson(AnswerChangeQuestion(change, q));
            answer["question"] = q;
            answers.push_back(answer);
          }
          j["answers"] = answers;
          return j;
        }));
      },
      py::arg("scene_a"), py::arg("scene_b"), py::arg("questions") = std::vector<std::string>{},
      py::arg("color") = true,
      R"(How the objects and the camera changed from scene A to scene B (`spatialpin compare`'s change.json,
schema spatialpin-change/1, as a dict), with "answers" to the change questions given.)");
}

}  // namespace spatialpin::python
