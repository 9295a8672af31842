// UR closed-form IK against FK: YAML robots (UR5, UR10) and the MotionBenchMaker URDF chain.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "../../motion/src/sincos.hpp"
#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/motion/urdf_robot.hpp"
#include "test_data.hpp"

namespace cgrasp::motion {
namespace {

constexpr double kPi = std::numbers::pi;
const std::filesystem::path kRobots = CGRASP_MOTION_ROBOTS_DIR;

double position_error_m(const lib::Isometry3& a, const lib::Isometry3& b) {
  return (a.translation() - b.translation()).norm();
}
double rotation_error_rad(const lib::Isometry3& a, const lib::Isometry3& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}
// Largest joint difference modulo 2 pi.
double joint_distance_mod_2pi(const JointVector& a, const JointVector& b) {
  double worst = 0.0;
  for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, std::abs(std::remainder(a[j] - b[j], 2 * kPi)));
  return worst;
}

JointVector random_within(const JointLimits& l, std::mt19937_64& rng) {
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    q[j] = std::uniform_real_distribution<double>(l.position_min_rad[j], l.position_max_rad[j])(rng);
  }
  return q;
}

struct Stats {
  int configurations = 0;
  int solutions = 0;
  int original_found = 0;
  double worst_position_m = 0.0;
  double worst_rotation_rad = 0.0;
  double worst_original_rad = 0.0;
};

// Every IK solution reproduces X_BT(q); q itself (mod 2 pi) is among them; all in limits.
Stats run_fk_ik(const RobotModel& robot, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Stats s;
  IkSolutions sols;
  for (int i = 0; i < n; ++i) {
    const JointVector q = random_within(robot.limits(), rng);
    const lib::Isometry3 X_BT = robot.forward_kinematics(q);
    const int count = robot.inverse_kinematics(X_BT, sols);
    ++s.configurations;
    s.solutions += count;
    double closest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < count; ++k) {
      EXPECT_TRUE(robot.limits().contains(sols[k])) << "solution outside limits";
      const lib::Isometry3 X = robot.forward_kinematics(sols[k]);
      s.worst_position_m = std::max(s.worst_position_m, position_error_m(X, X_BT));
      s.worst_rotation_rad = std::max(s.worst_rotation_rad, rotation_error_rad(X, X_BT));
      closest = std::min(closest, joint_distance_mod_2pi(sols[k], q));
    }
    if (closest < 1e-6) ++s.original_found;
    if (count > 0) s.worst_original_rad = std::max(s.worst_original_rad, closest);
  }
  return s;
}

// The forward kinematics' own sine and cosine against libm: within 2 ulp of 1 (4.5e-16) on
// angles up to 2^20 rad, exact at the quadrant points, NaN for NaN.
TEST(Kinematics, SincosMatchesLibm) {
  std::mt19937_64 rng(40);
  double worst = 0.0;
  for (const double range : {1.0, 10.0, 1000.0, 1048576.0}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 200000; ++i) {
      const double x = u(rng);
      double s = 0.0;
      double c = 0.0;
      detail::sincos_rad(x, s, c);
      worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    }
  }
  EXPECT_LE(worst, 4.5e-16);
  for (int k = -8; k <= 8; ++k) {
    double s = 0.0;
    double c = 0.0;
    const double x = k * std::numbers::pi / 2.0;
    detail::sincos_rad(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 1e-15) << k;
    EXPECT_NEAR(c, std::cos(x), 1e-15) << k;
  }
  double s = 0.0;
  double c = 0.0;
  detail::sincos_rad(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(Kinematics, Ur5FkIkRoundTripOn20kConfigurations) {
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok()) << robot.status().to_string();
  const Stats s = run_fk_ik(*robot, 20000, 1);
  std::printf(
      "ur5: %d configurations, %.2f solutions each, worst %.3g m %.3g rad, original found "
      "%d (worst joint distance %.3g rad)\n",
      s.configurations, double(s.solutions) / s.configurations, s.worst_position_m, s.worst_rotation_rad,
      s.original_found, s.worst_original_rad);
  EXPECT_LE(s.worst_position_m, 1e-9);
  EXPECT_LE(s.worst_rotation_rad, 1e-9);
  EXPECT_EQ(s.original_found, s.configurations);
}

TEST(Kinematics, Ur10FromItsOwnYaml) {
  auto ur10 = RobotModel::from_yaml(kRobots / "ur10.yaml");
  ASSERT_TRUE(ur10.ok()) << ur10.status().to_string();
  EXPECT_EQ(ur10->name(), "ur10");
  EXPECT_DOUBLE_EQ(ur10->dh().a2_m, -0.612);
  // Zero pose of a UR: arm stretched along -x of the base, flange pointing along -y.
  const lib::Isometry3 X0 = ur10->flange_pose(JointVector::Zero());
  EXPECT_NEAR(X0.translation().x(), -0.612 - 0.5723, 1e-12);
  EXPECT_NEAR(X0.translation().y(), -(0.163941 + 0.0922), 1e-12);
  EXPECT_NEAR(X0.translation().z(), 0.1273 - 0.1157, 1e-12);
  const Stats s = run_fk_ik(*ur10, 10000, 2);
  EXPECT_LE(s.worst_position_m, 1e-9);
  EXPECT_LE(s.worst_rotation_rad, 1e-9);
  EXPECT_EQ(s.original_found, s.configurations);
}

TEST(Kinematics, Ur5ZeroPoseMatchesPublishedGeometry) {
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok());
  const lib::Isometry3 X = robot->flange_pose(JointVector::Zero());
  EXPECT_NEAR(X.translation().x(), -0.81725, 1e-12);
  EXPECT_NEAR(X.translation().y(), -0.19145, 1e-12);
  EXPECT_NEAR(X.translation().z(), -0.005491, 1e-12);
  // The tool frame is 0.19 m along the flange z (which points along -y here).
  const lib::Isometry3 T = robot->forward_kinematics(JointVector::Zero());
  EXPECT_NEAR(T.translation().y(), -0.19145 - 0.19, 1e-12);
}

TEST(Kinematics, WristSingularityReturnsValidSolutions) {
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok());
  std::mt19937_64 rng(3);
  IkSolutions sols;
  for (int i = 0; i < 1000; ++i) {
    JointVector q = random_within(robot->limits(), rng);
    q[4] = (i % 2 == 0) ? 0.0 : kPi;  // axes 4 and 6 parallel
    const lib::Isometry3 X_BT = robot->forward_kinematics(q);
    const int count = robot->inverse_kinematics(X_BT, sols);
    ASSERT_GT(count, 0);
    for (int k = 0; k < count; ++k) {
      const lib::Isometry3 X = robot->forward_kinematics(sols[k]);
      EXPECT_LE(position_error_m(X, X_BT), 1e-9);
      EXPECT_LE(rotation_error_rad(X, X_BT), 1e-9);
    }
  }
}

TEST(Kinematics, ShoulderAndElbowBoundariesDoNotDuplicate) {
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok());
  IkSolutions sols;
  // Elbow straight (theta3 = 0): both elbow branches coincide.
  JointVector q;
  q << 0.3, -1.0, 0.0, -0.5, 1.2, 0.4;
  int count = robot->inverse_kinematics(robot->forward_kinematics(q), sols);
  EXPECT_GT(count, 0);
  EXPECT_LE(count, 4);
  for (int a = 0; a < count; ++a) {
    for (int b = a + 1; b < count; ++b) EXPECT_GT(joint_distance_mod_2pi(sols[a], sols[b]), 1e-9);
  }
}

TEST(Kinematics, UnreachableAndNanPosesGiveNoSolution) {
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok());
  IkSolutions sols;
  lib::Isometry3 far = lib::Isometry3::Identity();
  far.translation() = lib::Vector3(2.0, 0.0, 0.3);
  EXPECT_EQ(robot->inverse_kinematics(far, sols), 0);
  lib::Isometry3 nan_pose = lib::Isometry3::Identity();
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(robot->inverse_kinematics(nan_pose, sols), 0);
  // Inside the d4 cylinder around axis 1 the wrist centre cannot be placed.
  lib::Isometry3 inside = lib::Isometry3::Identity();
  inside.translation() = lib::Vector3(0.0, 0.0, 0.5 + 0.19 + 0.0823);
  EXPECT_EQ(robot->inverse_kinematics(inside, sols), 0);
  JointVector q_nan = JointVector::Zero();
  q_nan[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(robot->limits().contains(q_nan));
  EXPECT_FALSE(check_finite(q_nan).ok());
}

TEST(Kinematics, NearestRepresentativeIsChosenWithinWideLimits) {
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok());
  JointVector q;
  q << 5.5, -1.0, 1.2, -5.0, 1.0, 6.0;  // beyond +-pi on joints that allow +-2 pi
  IkSolutions sols;
  const int count = robot->inverse_kinematics(robot->forward_kinematics(q), sols, q);
  bool exact = false;
  for (int k = 0; k < count; ++k) exact = exact || (sols[k] - q).cwiseAbs().maxCoeff() < 1e-9;
  EXPECT_TRUE(exact) << "with near = q, q itself (not q - 2 pi) is returned";
}

TEST(Kinematics, IkAndFkAllocateNothing) {
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok());
  JointVector q;
  q << 0.1, -1.2, 1.0, -0.4, 0.9, 0.2;
  IkSolutions sols;
  LinkPoses poses;
  lib::AllocationProbe probe;
  const lib::Isometry3 X = robot->forward_kinematics(q);
  const int count = robot->inverse_kinematics(X, sols);
  robot->link_poses(q, poses);
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_EQ(count, 8);
  EXPECT_LE(position_error_m(poses[6] * robot->description().X_6E * robot->X_ET(), X), 1e-12);
}

TEST(Kinematics, BadYamlIsATypedError) {
  auto missing = RobotModel::from_yaml(kRobots / "no_such_robot.yaml");
  EXPECT_EQ(missing.status().code(), lib::ErrorCode::kNotFound);
  const auto tmp = std::filesystem::temp_directory_path() / "cgrasp_bad_robot.yaml";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    std::fputs(
        "name: x\ndh: {d1_m: 0.1, a2_m: 0.0, a3_m: -0.3, d4_m: 0.1, d5_m: 0.1, d6_m: 0.1}\n"
        "joints:\n  position_min_rad: [-1, -1, -1, -1, -1, -1]\n"
        "  position_max_rad: [1, 1, 1, 1, 1, 1]\n"
        "  velocity_max_rad_s: [1, 1, 1, 1, 1, 1]\n"
        "  acceleration_max_rad_s2: [1, 1, 1, 1, 1, 1]\n",
        f);
    std::fclose(f);
  }
  auto bad = RobotModel::from_yaml(tmp);
  EXPECT_EQ(bad.status().code(), lib::ErrorCode::kInvalidArgument) << bad.status().to_string();
  std::filesystem::remove(tmp);
}

// The MotionBenchMaker URDF: DH extracted from its chain, IK checked against the chain's FK.
TEST(Kinematics, UrdfChainMatchesAnalyticIk) {
  CGRASP_REQUIRE_DATA(urdf, "mbm_ur5/ur5_robotiq85.urdf");
  auto chain = UrdfChain::load(urdf, "base_link", "tool0");
  ASSERT_TRUE(chain.ok()) << chain.status().to_string();
  auto robot = RobotModel::from_urdf(urdf, "base_link", "tool0");
  ASSERT_TRUE(robot.ok()) << robot.status().to_string();
  // Same geometry as the published DH (the URDF spells pi/2 as 1.570796325, hence 1e-6).
  EXPECT_NEAR(robot->dh().d1_m, 0.089159, 1e-6);
  EXPECT_NEAR(robot->dh().a2_m, -0.425, 1e-6);
  EXPECT_NEAR(robot->dh().a3_m, -0.39225, 1e-6);
  EXPECT_NEAR(robot->dh().d4_m, 0.10915, 1e-6);
  EXPECT_NEAR(robot->dh().d5_m, 0.09465, 1e-6);
  EXPECT_NEAR(robot->dh().d6_m, 0.0823, 1e-6);
  // The base mount of MotionBenchMaker's UR5.
  EXPECT_NEAR(robot->X_WB().translation().z(), 0.9144, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(robot->X_WB().linear()).angle(), 1.57, 1e-12);

  std::mt19937_64 rng(4);
  IkSolutions sols;
  double worst_p = 0.0;
  double worst_r = 0.0;
  int found = 0;
  constexpr int kSamples = 10000;
  for (int i = 0; i < kSamples; ++i) {
    const JointVector q = random_within(chain->limits(), rng);
    const lib::Isometry3 X_BE = chain->forward_kinematics(q);  // URDF chain, not the DH model
    const int count = robot->inverse_kinematics(X_BE, sols);
    double closest = 1e9;
    for (int k = 0; k < count; ++k) {
      const lib::Isometry3 X = chain->forward_kinematics(sols[k]);
      worst_p = std::max(worst_p, position_error_m(X, X_BE));
      worst_r = std::max(worst_r, rotation_error_rad(X, X_BE));
      closest = std::min(closest, joint_distance_mod_2pi(sols[k], q));
      EXPECT_TRUE(chain->limits().contains(sols[k]));
    }
    found += closest < 1e-5 ? 1 : 0;
  }
  std::printf("urdf: worst %.3g m %.3g rad against the URDF chain, original found %d/%d\n", worst_p, worst_r, found,
              kSamples);
  EXPECT_LE(worst_p, 1e-6);
  EXPECT_LE(worst_r, 1e-6);
  EXPECT_EQ(found, kSamples);
}

// A UR5 chain from the published DH (as tests/fuzz/motion/corpus/urdf/ur5_chain.urdf), with
// every revolute joint's limits given as lower/upper and the wrist_2 joint's parent link.
std::string ur5_urdf(const std::string& lower, const std::string& upper,
                     const std::string& wrist_2_parent = "wrist_1_link") {
  struct J {
    const char *name, *parent, *child, *xyz, *rpy, *axis;
  };
  const J joints[] = {
      {"shoulder_pan_joint", "base_link", "shoulder_link", "0 0 0.089159", "0 0 0", "0 0 1"},
      {"shoulder_lift_joint", "shoulder_link", "upper_arm_link", "0 0.13585 0", "0 1.570796 0", "0 1 0"},
      {"elbow_joint", "upper_arm_link", "forearm_link", "0 -0.1197 0.425", "0 0 0", "0 1 0"},
      {"wrist_1_joint", "forearm_link", "wrist_1_link", "0 0 0.39225", "0 1.570796 0", "0 1 0"},
      {"wrist_2_joint", wrist_2_parent.c_str(), "wrist_2_link", "0 0.093 0", "0 0 0", "0 0 1"},
      {"wrist_3_joint", "wrist_2_link", "wrist_3_link", "0 0 0.09465", "0 0 0", "0 1 0"}};
  std::string x = "<robot name=\"ur5\">\n";
  for (const char* link : {"base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
                           "wrist_2_link", "wrist_3_link", "tool0"}) {
    x += std::string("<link name=\"") + link + "\"/>\n";
  }
  for (const J& j : joints) {
    x += std::string("<joint name=\"") + j.name + "\" type=\"revolute\"><parent link=\"" + j.parent +
         "\"/><child link=\"" + j.child + "\"/><origin xyz=\"" + j.xyz + "\" rpy=\"" + j.rpy + "\"/><axis xyz=\"" +
         j.axis + "\"/><limit lower=\"" + lower + "\" upper=\"" + upper +
         "\" effort=\"150\" velocity=\"3.15\"/></joint>\n";
  }
  x += "<joint name=\"tool0_joint\" type=\"fixed\"><parent link=\"wrist_3_link\"/><child link=\"tool0\"/>"
       "<origin xyz=\"0 0.0823 0\" rpy=\"-1.570796 0 0\"/></joint>\n</robot>\n";
  return x;
}

TEST(Kinematics, UrdfChainFromTextGivesTheUrDescription) {
  auto chain = UrdfChain::parse(ur5_urdf("-6.28", "6.28"), "ur5.urdf", "base_link", "tool0");
  ASSERT_TRUE(chain.ok()) << chain.status().to_string();
  auto d = chain->to_ur_description();
  ASSERT_TRUE(d.ok()) << d.status().to_string();
  EXPECT_NEAR(d->dh.d1_m, 0.089159, 1e-6);
  EXPECT_NEAR(d->dh.a2_m, -0.425, 1e-6);
  EXPECT_NEAR(d->dh.d6_m, 0.0823, 1e-6);
}

// Issue 16: limits of +-1e300 are named by the URDF's own check (file, joint, range), not by a
// planner setting such as "segment_length_rad".
TEST(Kinematics, UrdfJointLimitsOf1e300AreNamedWithTheUrdf) {
  auto chain = UrdfChain::parse(ur5_urdf("-1e300", "1e300"), "ur5.urdf", "base_link", "tool0");
  ASSERT_EQ(chain.status().code(), lib::ErrorCode::kInvalidArgument);
  const std::string message(chain.status().message());
  EXPECT_EQ(
      message.rfind("URDF ur5.urdf: joint 0: position range [-1e+300, 1e+300] rad is empty or outside [-12.56", 0), 0u)
      << message;
  EXPECT_EQ(message.find("segment_length_rad"), std::string::npos) << message;
}

// A case of fuzz_urdf: a joint whose parent is its own child (liburdfdom accepts the loop beside
// the root) ends the walk up from tool0 with an error, and the loop's links are freed (the ASan
// build's leak check covers that).
TEST(Kinematics, FuzzUrdfLoopAboveTheTipIsRefusedNotWalkedForever) {
  auto chain = UrdfChain::parse(ur5_urdf("-6.28", "6.28", "wrist_2_link"), "loop.urdf", "base_link", "tool0");
  ASSERT_EQ(chain.status().code(), lib::ErrorCode::kInvalidArgument) << chain.status().to_string();
  EXPECT_EQ(chain.status().message(), "URDF loop.urdf: the links above 'tool0' form a loop");
}

TEST(Kinematics, UrdfBadInputIsATypedError) {
  CGRASP_REQUIRE_DATA(urdf, "mbm_ur5/ur5_robotiq85.urdf");
  EXPECT_EQ(RobotModel::from_urdf(urdf, "base_link", "no_link").status().code(), lib::ErrorCode::kNotFound);
  EXPECT_EQ(RobotModel::from_urdf(urdf, "base_link", "forearm_link").status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(RobotModel::from_urdf("/nonexistent.urdf", "a", "b").status().code(), lib::ErrorCode::kNotFound);
}

}  // namespace
}  // namespace cgrasp::motion
