// MotionBenchMaker problems (Chamzas et al., "MotionBenchMaker: A Tool to Generate and
// Benchmark Motion Planning Datasets", RA-L 2022): a MoveIt planning scene of box, cylinder and
// sphere primitives and triangle meshes (sceneNNNN.yaml) and a MoveIt motion-plan request with a start joint state
// and a joint-space goal (requestNNNN.yaml), numbered in pairs inside one family folder.
//
// Frames: W is the scene's planning frame (the URDF root; MBM's fixed_frame_transforms give
// world = identity). A collision object's pose X_WO (optional, identity when absent, as in
// MoveIt's CollisionObject.pose) carries its primitives at X_OP (primitive_poses), so
// X_WP = X_WO X_OP. Dimensions follow moveit_msgs/SolidPrimitive: box (x, y, z), cylinder
// (height, radius) along the primitive's z axis, sphere (radius). Meshes follow
// shape_msgs/Mesh at mesh_poses as primitives at primitive_poses:
//   meshes: [{vertices: [{x: 0, y: 0, z: 0}, ...], triangles: [{vertex_indices: [0, 1, 2]}, ...]}]
// (a vertex may also be a list [x, y, z]); vertices within kMaxScenePositionM of the mesh's
// frame, indices in range, counts capped as collision_object.hpp's. An object may have
// primitives, meshes or both. Units: metres, radians.
// Loading allocates (init time, not real-time).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/motion/joint_types.hpp"

namespace cgrasp::motion {

enum class PrimitiveShape { kBox, kCylinder, kSphere, kMesh };

struct ScenePrimitive {
  std::string object_id;
  PrimitiveShape shape = PrimitiveShape::kBox;
  lib::Vector3 size_m = lib::Vector3::Zero();  // box: x y z; cylinder: height radius 0; sphere: r 0 0
  lib::Isometry3 X_WP = lib::Isometry3::Identity();
  std::shared_ptr<const TriangleMesh> mesh;  // kMesh: vertices in P
};

// The primitive as a collision object of the same shape, pose and name (its object_id).
[[nodiscard]] CollisionObject to_collision_object(const ScenePrimitive& primitive);

struct MbmScene {
  std::vector<ScenePrimitive> primitives;
};

struct MbmRequest {
  JointVector start_rad = JointVector::Zero();
  JointVector goal_rad = JointVector::Zero();
  std::string planner_id;  // what the request asked MoveIt for (informative)
  double allowed_planning_time_s = 0.0;
};

struct MbmProblem {
  std::string name;  // "<family>/<NNNN>"
  MbmScene scene;
  MbmRequest request;
};

// The UR arm joints that plan, in order; other joints in a request (the gripper's) are ignored.
inline const std::array<std::string, kNumJoints> kUrArmJointNames = {
    "shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"};

// A primitive's dimensions lie in (0, kMaxPrimitiveSizeM], every position within
// kMaxScenePositionM of the origin of its frame; a request's joint angles within
// +-kMaxJointPositionRad (joint_types.hpp).
inline constexpr double kMaxPrimitiveSizeM = 100.0;
inline constexpr double kMaxScenePositionM = 1000.0;

// Errors name the file, the key path and the line: kNotFound (no file), kParseError (bad YAML,
// missing or malformed key, unknown primitive type, non-unit quaternion, a dimension, a
// position or a joint angle out of its range), kInvalidArgument (an arm joint missing from the start state or
// the goal).
[[nodiscard]] lib::Result<MbmScene> load_mbm_scene(const std::filesystem::path& file);
[[nodiscard]] lib::Result<MbmRequest> load_mbm_request(
    const std::filesystem::path& file, const std::array<std::string, kNumJoints>& arm_joints = kUrArmJointNames);
// The same from a file's text (at most kMaxYamlBytes when read from a file); source_name
// stands in for the file in messages.
[[nodiscard]] lib::Result<MbmScene> parse_mbm_scene(std::string_view yaml, std::string_view source_name);
[[nodiscard]] lib::Result<MbmRequest> parse_mbm_request(
    std::string_view yaml, std::string_view source_name,
    const std::array<std::string, kNumJoints>& arm_joints = kUrArmJointNames);

// Every sceneNNNN.yaml / requestNNNN.yaml pair in folder, by number. kNotFound when the folder
// has none or a scene lacks its request; the first bad file's error otherwise.
[[nodiscard]] lib::Result<std::vector<MbmProblem>> load_mbm_family(
    const std::filesystem::path& folder, const std::array<std::string, kNumJoints>& arm_joints = kUrArmJointNames);

// Surface samples a planning scene holds at most (12 bytes each): 8 Mi, a 10 m table at 5 mm.
inline constexpr std::size_t kMaxSurfacePoints = std::size_t{1} << 23;

// Points on the surfaces of the scene's primitives in W, appended to points_W: grids and rings
// no more than spacing_m apart (on a mesh, a grid on each triangle of n + 1 points per edge,
// n = ceil(longest edge / spacing_m)), so every surface point lies within spacing_m of a sample (for an
// occupancy octree, spacing of half a voxel marks the voxels a surface passes through).
// kInvalidArgument for a spacing that is not finite and > 0; kCapacityExceeded, before any
// point is added, when the samples would number more than max_points.
[[nodiscard]] lib::Status sample_primitive_surfaces(const MbmScene& scene, double spacing_m,
                                                    std::vector<Eigen::Vector3f>& points_W,
                                                    std::size_t max_points = kMaxSurfacePoints);

}  // namespace cgrasp::motion
