#pragma once

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "spatialpin/plan/trajectory.h"
#include "spatialpin/plan/waypoints.h"
#include "spatialpin/reason/task_replies.h"
#include "spatialpin/scene/scene.h"

namespace spatialpin {

// Pick and stack from the scene alone (the paper's "direct 3D information"
// policy): the grasp and drop heights come from the objects' sizes, not
// from a VLM's reading of their materials.
struct StackOptions {
  double grasp_height_fraction = 0.5;  // grasp point above the object's bottom, × its height
  double approach_clearance_m = 0.08;  // the gripper comes down from this far above the grasp
  double lift_m = 0.05;                // lift above the tallest object before moving
  double drop_height_m = 0.01;         // release this far above the target's top
};

struct StackPlan {
  int pick = -1, onto = -1;
  // Object waypoints: start, lifted, above the target's top face, lowered to the release height.
  std::vector<SemanticWaypoint> object_waypoints;
  // End-effector positions: approach, grasp, lift, above target, release, retreat.
  std::vector<Eigen::Vector3d> end_effector;
  Eigen::Vector3d grasp_offset = Eigen::Vector3d::Zero();  // end effector − object centre while held
  Rigid3 placed;  // the object's pose after it drops onto the target
};

// Throws spatialpin::Error when either id is not an ok object or they are equal.
StackPlan PlanStack(const Scene& scene, int pick, int onto, const StackOptions& options);

// Whether an object of `size` resting at `placed` is stacked on the target:
// its bottom within `tolerance_m` of the target's top face, and its centre of
// mass (the OBB centre) over that face: the vertical line through it meets
// the face (the OBB face turned most up, tilted or not).
struct StackCheck {
  bool success = false;
  bool com_over_top = false;
  bool resting_on_top = false;
  double height_gap_m = 0;     // placed bottom − target top
  double com_margin_m = 0;     // from where that line meets the face to its nearest edge (negative outside)
};
StackCheck CheckStack(const Rigid3& placed, const Eigen::Vector3d& size, const Rigid3& target_pose,
                      const Eigen::Vector3d& target_size, double tolerance_m = 0.01);

// End-effector poses over time for a planned object trajectory (the object
// carried from grasp to release), with approach and retreat added.
std::vector<TimedPose> EndEffectorTrajectory(const StackPlan& plan, const Trajectory& carried, double speed_m_s);

// "policy" is "direct-3d", or "vlm" with the model's "grasp_reasoning" when
// `reasoned` (the grasp stage's reply the plan was made with) is given.
nlohmann::json StackToJson(const StackPlan& plan, const StackCheck& check, const std::vector<TimedPose>& end_effector,
                           const GraspReply* reasoned = nullptr);

}  // namespace spatialpin
