// Hostile motion plans (issue 16): refused with the plan's name and line,
// never a stack overflow in std::regex or an internal std::stoi error.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "spatialpin/plan/motion_plan.h"
#include "spatialpin/util/expect_error_test.h"

namespace spatialpin {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;

TEST(MotionPlanHostile, A50KbLineIsRefusedNotACrash) {
  const std::string line = "rotate_self(3, z, " + std::string(50000, '5') + ")";
  EXPECT_THAT(ErrorOf([&] { ParseMotionPlanText("Task name: spin\n" + line + "\n", "plan.txt"); }),
              HasSubstr("plan.txt: the plan line 2 is 50019 bytes long (limit 4096)"));
  const std::string spaces = "translate_tar_obj(obj" + std::string(60000, ' ') + "1)";
  EXPECT_THAT(ErrorOf([&] { ParseMotionPlanText(spaces, "request plan"); }), HasSubstr("request plan: the plan line 1"));
}

TEST(MotionPlanHostile, HugeNumbersNameTheLine) {
  const std::string digits(400, '9');
  EXPECT_THAT(ErrorOf([&] { ParseMotionPlanText("rotate_self(3, z, " + digits + ")", "plan.txt"); }),
              HasSubstr("plan.txt line 1: number: '9999"));
  EXPECT_THAT(ErrorOf([&] { ParseMotionPlanText("rotate_self(Obj [99999999999999999999], z, 30)", "plan.txt"); }),
              HasSubstr("plan.txt line 1: object id: '99999999999999999999' is not a number in range"));
  EXPECT_THAT(ErrorOf([&] { ParseMotionPlanText("Manipulating obj idx: 4294967296\n", "plan.txt"); }),
              HasSubstr("plan.txt line 1: object id: '4294967296' is not a number in range"));
}

}  // namespace
}  // namespace spatialpin
