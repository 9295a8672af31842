// MotionBenchMaker-style problems (mbm_problem.hpp) generated from MotionBenchMaker's own
// generator configs: a problems file (configs/problems/<family>.yaml: robot_description,
// scene, queries, variation, base_offset, ee_offset, samples) and the files it names. Each
// sample perturbs the nominal scene as the variation says, picks a query, samples the tip's
// target within the query's tolerances, solves our analytic IK there and keeps a solution that
// is free under the checker the MBM runner plans with (exact_checker, the open fingers).
//
// Frames, as MBM's configs read against its published UR5 datasets (docs/motion-planning.md):
//   W   the scene's planning frame, the URDF root; F an object's header frame: "base_link" is
//       the robot's base (X_WF = X_WB), "world" is W; O an object's frame (its primitives at
//       X_OP); S the object's pose for queries and variations, its first primitive (X_OS).
//   Scene of a sample: X_WO = V_W X_off X_WF X_FO (X_off the problems file's base_offset, V_W
//   a draw of the "World" variation); then a draw V of a named object's variation moves it in
//   S: X_WS <- X_WS V.
//   Goal: the query's pose X_WQ = X_WS X_SQ (offset); the tip T's target X_WT = X_WQ X_TE^-1
//   (ee_offset), sampled in a box of position_tol edges aligned with W around it and with X Y Z
//   Euler angles within +-orientation_tol of its orientation. T is the robot's tool frame.
// Variation draws: "uniform" positions within +-position per axis, "gaussian" with that
// standard deviation; orientations in both as roll, pitch, yaw within +-orientation (pitch
// with density cos(pitch), uniform on the sphere), composed Rx Ry Rz.
// Start: the robot description's default state or, when the queries file has start_queries,
// an IK solution of a start query other than the goal's.
// Not supported (refused naming the key): URDF scenes (articulated objects with mesh
// resources), meshes, attached queries, a list of ee_offsets (several tips).
// Determinism: a seed gives the same problems wherever the maths library rounds alike
// (mt19937_64 with our own conversions to reals: std's distributions differ between standard
// libraries). Init/per-sample code: allocates.
#pragma once

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/mbm_problem.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion {

struct MbmObjectPrimitive {
  PrimitiveShape shape = PrimitiveShape::kBox;  // box, cylinder or sphere
  lib::Vector3 size_m = lib::Vector3::Zero();   // as ScenePrimitive::size_m
  lib::Isometry3 X_OP = lib::Isometry3::Identity();
};

struct MbmObject {
  std::string id;
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  std::vector<MbmObjectPrimitive> primitives;  // at least one
  [[nodiscard]] lib::Isometry3 X_WS() const { return X_WO * primitives.front().X_OP; }
};

enum class MbmVariationType { kUniform, kGaussian };

struct MbmVariation {
  std::vector<std::string> names;                       // objects, or "World": the whole scene in W
  lib::Vector3 position_m = lib::Vector3::Zero();       // uniform: half-range per axis; gaussian: std dev
  lib::Vector3 orientation_rad = lib::Vector3::Zero();  // roll, pitch, yaw half-ranges
  MbmVariationType type = MbmVariationType::kUniform;
};

struct MbmQuery {
  std::string object;
  std::string tag;
  lib::Isometry3 X_SQ = lib::Isometry3::Identity();               // offset from the object's pose
  lib::Vector3 position_tolerance_m = lib::Vector3::Zero();       // edges of a box centred on it
  lib::Vector3 orientation_tolerance_rad = lib::Vector3::Zero();  // X Y Z Euler half-ranges
  [[nodiscard]] std::string name() const { return object + "_" + tag; }
};

struct MbmFamilyConfig {
  std::string name;                                   // the problems file's stem
  std::string planning_group;                         // written as the requests' group_name
  std::vector<MbmObject> objects;                     // the nominal scene in W
  lib::Isometry3 X_off = lib::Isometry3::Identity();  // base_offset
  lib::Isometry3 X_TE = lib::Isometry3::Identity();   // ee_offset
  std::vector<MbmVariation> variations;               // at most one naming "World"
  std::vector<MbmQuery> start_queries;                // empty: start at the default state
  std::vector<MbmQuery> goal_queries;                 // at least one
  // The robot description's default joint state, every joint it names (the gripper's too).
  std::vector<std::string> state_joint_names;
  std::vector<double> state_positions_rad;
  JointVector default_start_rad = JointVector::Zero();  // its arm joints (kUrArmJointNames)
  int samples = 0;
};

// Bounds on the configs' numbers (checked where they are read).
inline constexpr int kMaxMbmSamples = 100000;
inline constexpr double kMaxMbmVariationM = 10.0;  // position ranges / deviations
inline constexpr double kMaxMbmToleranceM = 1.0;   // position_tol edges
inline constexpr std::size_t kMaxMbmObjects = 10000;
inline constexpr std::size_t kMaxMbmPrimitivesPerObject = 1000;

// Reads config_dir/problems/<family>.yaml and the robot description, scene, variation and
// queries files it names: "package://motion_bench_maker/configs/<path>" and relative paths
// are config_dir/<path>. X_WB places header frame "base_link". Errors name the file, the key
// and the line: kNotFound (a file), kParseError (bad YAML; a missing, unknown or malformed
// key; a number outside its range; a non-unit quaternion; an object a variation or query
// names that the scene lacks), kInvalidArgument (what is not supported, see above).
[[nodiscard]] lib::Result<MbmFamilyConfig> load_mbm_family_config(const std::filesystem::path& config_dir,
                                                                  std::string_view family, const lib::Isometry3& X_WB);

struct MbmGeneratedProblem {
  std::vector<MbmObject> objects;  // the sample's scene
  MbmScene scene;                  // the same objects as primitives in W
  JointVector start_rad = JointVector::Zero();
  JointVector goal_rad = JointVector::Zero();
  std::string start_query;  // empty: the default state
  std::string goal_query;
  lib::Isometry3 X_WT_goal = lib::Isometry3::Identity();  // the sampled target the goal reaches
  int scenes_sampled = 0;                                 // scenes drawn until this one had a free start and goal
};

struct MbmGeneratorOptions {
  std::uint64_t seed = 1;
  int targets_per_scene = 20;  // tip targets sampled for a query in one scene
  int max_scenes = 1000;       // scenes drawn for one problem before kNoSolution
  bool open_fingers = true;    // as MbmRunConfig::open_fingers
};

class MbmGenerator {
 public:
  // robot's tool frame is the tip the queries place. kInvalidArgument for options out of
  // range (targets_per_scene and max_scenes in 1..1000000).
  static lib::Result<MbmGenerator> create(const RobotModel& robot, const CollisionModel& model, MbmFamilyConfig family,
                                          const MbmGeneratorOptions& options);

  // The next problem of the seed's sequence. kNoSolution when max_scenes scenes in a row gave
  // no free start and goal; errors of building a scene's checker otherwise.
  [[nodiscard]] lib::Result<MbmGeneratedProblem> next();

  [[nodiscard]] const MbmFamilyConfig& family() const noexcept { return family_; }
  [[nodiscard]] const CollisionModel& model() const noexcept { return model_; }

 private:
  MbmGenerator(const RobotModel& robot, CollisionModel model, MbmFamilyConfig family,
               const MbmGeneratorOptions& options)
      : robot_(robot), model_(std::move(model)), family_(std::move(family)), options_(options), rng_(options.seed) {}
  [[nodiscard]] std::vector<MbmObject> sample_scene();
  // A free IK solution at a target sampled for query, or false after targets_per_scene draws.
  bool solve_query(const MbmQuery& query, const std::vector<MbmObject>& objects, const CollisionChecker& checker,
                   JointVector& q, lib::Isometry3& X_WT);

  RobotModel robot_;
  CollisionModel model_;
  MbmFamilyConfig family_;
  MbmGeneratorOptions options_;
  std::mt19937_64 rng_;
};

// Writes folder/sceneNNNN.yaml and folder/requestNNNN.yaml (NNNN = index, 1..9999) as MBM's
// UR5 datasets hold them: the scene's objects with their pose and primitives, and a request
// from the start state (every joint of the default state, the arm's replaced) to the goal's
// six arm joints. robot_model_name is written as the scene's. kIoError naming the file.
[[nodiscard]] lib::Status write_mbm_problem(const std::filesystem::path& folder, int index,
                                            const MbmGeneratedProblem& problem, const MbmFamilyConfig& family,
                                            std::string_view robot_model_name);

}  // namespace cgrasp::motion
