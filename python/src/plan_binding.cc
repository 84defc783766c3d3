// spatialpin.plan and spatialpin.stack (plan/plan_task.h, plan/stack_task.h).

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include "bindings.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/plan_task.h"
#include "spatialpin/plan/stack_task.h"
#include "spatialpin/util/error.h"

namespace spatialpin::python {
namespace {

// A trajectory with its samples laid out as arrays.
struct PyTrajectory {
  Trajectory trajectory;
  nlohmann::json json;  // the trajectory's document (and for stack, stack.json beside it)
  py::array_t<double> t_s, positions, quaternions_wxyz, poses;
};

PyTrajectory ToPy(Trajectory t, nlohmann::json json) {
  PyTrajectory p;
  const auto n = static_cast<py::ssize_t>(t.samples.size());
  p.t_s = py::array_t<double>({n});
  p.positions = py::array_t<double>({n, py::ssize_t{3}});
  p.quaternions_wxyz = py::array_t<double>({n, py::ssize_t{4}});
  p.poses = py::array_t<double>({n, py::ssize_t{4}, py::ssize_t{4}});
  auto ts = p.t_s.mutable_unchecked<1>();
  auto pos = p.positions.mutable_unchecked<2>();
  auto q = p.quaternions_wxyz.mutable_unchecked<2>();
  auto poses = p.poses.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const TimedPose& s = t.samples[i];
    ts(i) = s.t_s;
    for (int k = 0; k < 3; ++k) pos(i, k) = s.world_from_object.translation[k];
    const Eigen::Quaterniond& r = s.world_from_object.rotation;
    q(i, 0) = r.w(), q(i, 1) = r.x(), q(i, 2) = r.y(), q(i, 3) = r.z();
    const Eigen::Matrix4d m = s.world_from_object.Matrix();
    for (int r4 = 0; r4 < 4; ++r4)
      for (int c = 0; c < 4; ++c) poses(i, r4, c) = m(r4, c);
  }
  p.trajectory = std::move(t);
  p.json = std::move(json);
  return p;
}

MotionPlan PlanFromPython(const py::handle& plan) {
  if (py::isinstance<py::str>(plan)) return ParseMotionPlanText(plan.cast<std::string>(), "plan");
  if (py::isinstance<py::dict>(plan)) return MotionPlanFromJson(FromPython(plan), "plan");
  throw py::type_error("plan: expected the plan's text or a dict (schema spatialpin-motion-plan/1)");
}

}  // namespace

void RegisterPlan(py::module_& m) {
  py::class_<PyTrajectory>(m, "Trajectory", "The manipulated object's poses over time, sampled at sample_rate_hz.")
      .def_readonly("t_s", &PyTrajectory::t_s, "(N,) seconds")
      .def_readonly("positions", &PyTrajectory::positions, "(N, 3) object centre in the world frame, metres")
      .def_readonly("quaternions_wxyz", &PyTrajectory::quaternions_wxyz, "(N, 4) world_from_object rotation")
      .def_readonly("poses", &PyTrajectory::poses, "(N, 4, 4) world_from_object")
      .def_property_readonly("object", [](const PyTrajectory& p) { return p.trajectory.object; })
      .def_property_readonly("duration_s", [](const PyTrajectory& p) { return p.trajectory.duration_s; })
      .def_property_readonly("planning_ms", [](const PyTrajectory& p) { return p.trajectory.planning_ms; })
      .def_property_readonly("sample_rate_hz", [](const PyTrajectory& p) { return p.trajectory.sample_rate_hz; })
      .def("to_dict", [](const PyTrajectory& p) { return ToPython(p.json); },
           "plan: {'plan': plan.json, 'trajectory': trajectory.json}; stack: {'stack': stack.json, 'trajectory': ...}")
      .def("__len__", [](const PyTrajectory& p) { return p.trajectory.samples.size(); })
      .def("__repr__", [](const PyTrajectory& p) {
        return fmt::format("<spatialpin.Trajectory object {}, {} samples, {:.2f} s>", p.trajectory.object,
                           p.trajectory.samples.size(), p.trajectory.duration_s);
      });

  m.def(
      "plan",
      [](const PyScene& scene, const py::handle& plan, int object_id, std::uint64_t seed) {
        MotionPlan parsed = PlanFromPython(plan);
        TrajectoryOptions options;
        options.seed = seed;
        PlannedTask task = Released([&] { return PlanTask(std::move(parsed), scene.scene, object_id, "plan", options); });
        nlohmann::json json = {{"plan", MotionPlanToJson(task.plan)}, {"trajectory", TrajectoryToJson(task.trajectory)}};
        return ToPy(std::move(task.trajectory), std::move(json));
      },
      py::arg("scene"), py::arg("plan"), py::arg("object_id") = -1, py::arg("seed") = 1,
      R"(A motion plan to a collision-free trajectory (`spatialpin plan`): validate, waypoints, RRT*.

plan: the plan's text as a model writes it (rotate_self / rotate_wref / translate_tar_obj /
translate_direc_axis lines) or a dict (schema spatialpin-motion-plan/1). object_id >= 0 replaces the
plan's manipulating object. spatialpin.NoPathError when no free path is found.)");

  m.def(
      "stack",
      [](const PyScene& scene, int pick, int onto, const std::string& policy, std::optional<double> drop_height_cm,
         std::optional<double> grasp_fraction, std::uint64_t seed) {
        if (policy != "direct" && policy != "vlm")
          throw Error(fmt::format("stack: policy '{}': expected direct or vlm", policy));
        if (policy == "vlm" && (drop_height_cm || grasp_fraction))
          throw Error("stack: policy vlm chooses the grasp and drop heights; leave out grasp_fraction and drop_height_cm");
        if (policy == "vlm" && !scene.conversation)
          throw Error("stack: policy vlm: the scene was built without a VLM; reconstruct it with vlm=...");
        StackOptions stack;
        stack.drop_height_m = drop_height_cm.value_or(1.0) / 100;
        stack.grasp_height_fraction = grasp_fraction.value_or(0.5);
        TrajectoryOptions options;
        options.seed = seed;
        StackedTask task = Released([&] {
          std::optional<GraspReply> reasoned;
          if (policy == "vlm") reasoned = scene.conversation->ReasonGrasp(scene.scene, pick, onto);
          return StackTask(scene.scene, pick, onto, stack, options, reasoned ? &*reasoned : nullptr);
        });
        nlohmann::json json = {{"stack", task.json}, {"trajectory", TrajectoryToJson(task.trajectory)}};
        return ToPy(std::move(task.trajectory), std::move(json));
      },
      py::arg("scene"), py::arg("pick"), py::arg("onto"), py::arg("policy") = "direct",
      py::arg("drop_height_cm") = py::none(), py::arg("grasp_fraction") = py::none(), py::arg("seed") = 1,
      R"(Picks object `pick` and stacks it on `onto` (`spatialpin stack`): the carried object's trajectory;
to_dict()["stack"] is stack.json (end-effector waypoints, the geometric success check).)");
}

}  // namespace spatialpin::python
