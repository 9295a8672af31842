// One JointLimits for the robot description and the arm's guard: validate() names the joint of
// an empty, non-finite or out-of-bounds limit, and check_same_limits names the first joint and
// quantity in which two sets differ, with both values.
#include "cgrasp/lib/joint_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace cgrasp::lib {
namespace {

bool mentions(const Status& s, const char* text) { return s.message().find(text) != std::string_view::npos; }

TEST(JointLimits, TheUr5DefaultsAreValid) { EXPECT_TRUE(validate(JointLimits::ur5()).ok()); }

TEST(JointLimits, ValidateNamesTheJointOfABadLimit) {
  JointLimits l;
  l.position_min_rad[3] = l.position_max_rad[3];
  Status s = validate(l);
  EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument);
  EXPECT_TRUE(mentions(s, "joint 3: position range")) << s.to_string();

  l = JointLimits{};
  l.velocity_max_rad_s[5] = std::nan("");
  s = validate(l);
  EXPECT_TRUE(mentions(s, "joint 5: velocity limit nan")) << s.to_string();

  l = JointLimits{};
  l.acceleration_max_rad_s2[0] = 2.0 * kMaxJointAccelerationRadS2;
  s = validate(l);
  EXPECT_TRUE(mentions(s, "joint 0: acceleration limit 20000")) << s.to_string();

  l = JointLimits{};
  l.position_max_rad[1] = INFINITY;
  EXPECT_TRUE(mentions(validate(l), "joint 1: position range")) << validate(l).to_string();
}

TEST(JointLimits, CheckSameLimitsNamesTheFirstDifference) {
  JointLimits description;
  description.acceleration_max_rad_s2 = Vector6::Constant(3.14);
  description.position_min_rad[2] = -3.14;
  description.position_max_rad[2] = 3.14;
  EXPECT_TRUE(check_same_limits(description, description).ok());

  JointLimits guard = description;
  guard.velocity_max_rad_s[4] *= 1.001;
  Status s = check_same_limits(guard, description);
  ASSERT_EQ(s.code(), ErrorCode::kInvalidArgument);
  EXPECT_TRUE(mentions(s, "joint 4 velocity max")) << s.to_string();

  guard = description;
  guard.acceleration_max_rad_s2[1] = 15.0;
  s = check_same_limits(guard, description);
  EXPECT_TRUE(mentions(s, "joint 1 acceleration max 15 vs 3.14 rad/s^2")) << s.to_string();

  // The generic UR5 differs from this description first in the elbow's range.
  s = check_same_limits(JointLimits::ur5(), description);
  EXPECT_TRUE(mentions(s, "joint 2 position min")) << s.to_string();
}

}  // namespace
}  // namespace cgrasp::lib
