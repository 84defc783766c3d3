// Motion plans as a model writes them (text) or as JSON.
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_support.h"
#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/plan/plan_test_scene.h"
#include "spatialpin/plan/waypoints.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace spatialpin;
  static const Scene scene = testing::TabletopScene();
  const std::string text = fuzz::Text(data, size);
  const auto use = [&](MotionPlan plan) {
    ValidateMotionPlan(plan, scene, 1, "fuzz plan");
    PlanWaypoints(plan, scene);
  };
  fuzz::Refusing([&] { use(ParseMotionPlanText(text, "fuzz plan")); });
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_discarded()) fuzz::Refusing([&] { use(MotionPlanFromJson(j, "fuzz plan")); });
  return 0;
}
