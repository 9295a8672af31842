// MotionBenchMaker problem files: the real UR5 families parse (poses composed as MoveIt does),
// malformed files give errors naming file, key and line, and the surface samples cover the
// primitives.
#include "cgrasp/motion/mbm_problem.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "test_data.hpp"

namespace cgrasp::motion {
namespace {

namespace fs = std::filesystem;

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "cgrasp_mbm_problem_test";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

TEST(MbmProblem, TablePickFamilyParses) {
  CGRASP_REQUIRE_DATA(folder, "mbm_ur5/table_pick_ur5");
  auto problems = load_mbm_family(folder);
  ASSERT_TRUE(problems.ok()) << problems.status().to_string();
  ASSERT_EQ(problems->size(), 100u);
  const MbmProblem& first = problems->front();
  EXPECT_EQ(first.name, "table_pick_ur5/0001");
  EXPECT_EQ(first.scene.primitives.size(), 12u);
  // request0001: start (1.57, -1.5707, 0, -1.5707, -1.57, 3.14), gripper joints ignored.
  EXPECT_DOUBLE_EQ(first.request.start_rad[0], 1.57);
  EXPECT_DOUBLE_EQ(first.request.start_rad[5], 3.14);
  EXPECT_DOUBLE_EQ(first.request.goal_rad[2], 1.43409606187095);
  EXPECT_DOUBLE_EQ(first.request.goal_rad[5], -3.14159265);
  EXPECT_EQ(first.request.planner_id, "RRTConnectkConfigDefault");
  // table_top: object pose (yaw ~171.5 deg, offset) composed with its primitive pose.
  const ScenePrimitive* table = nullptr;
  for (const auto& p : first.scene.primitives) {
    if (p.object_id == "table_top") table = &p;
  }
  ASSERT_NE(table, nullptr);
  EXPECT_EQ(table->shape, PrimitiveShape::kBox);
  EXPECT_DOUBLE_EQ(table->size_m[0], 1.2);
  const lib::Isometry3 X_WO =
      *lib::pose_from_position_quaternion({-0.08882545052091238, -0.0838528117056479, 0.08705641176758652}, 0, 0,
                                          0.9972514405491772, 0.07409159414259424, 1e-4);
  const lib::Vector3 expected = X_WO * lib::Vector3(1.05, 0, 0.7);
  EXPECT_LT((table->X_WP.translation() - expected).norm(), 1e-12);
  // The table lies on the far side of the robot's mount, below the 0.9144 m base.
  EXPECT_LT(table->X_WP.translation().x(), -1.0);
  EXPECT_LT(table->X_WP.translation().z(), 0.9144);
}

TEST(MbmProblem, BookshelfFamilyParsesWithoutObjectPoses) {
  CGRASP_REQUIRE_DATA(folder, "mbm_ur5/bookshelf_small_ur5");
  auto problems = load_mbm_family(folder);
  ASSERT_TRUE(problems.ok()) << problems.status().to_string();
  ASSERT_EQ(problems->size(), 100u);
  const auto& prims = problems->front().scene.primitives;
  ASSERT_EQ(prims.size(), 7u);  // three cans, a shelf of two boards and two sides
  EXPECT_EQ(prims[0].object_id, "Can1");
  EXPECT_EQ(prims[0].shape, PrimitiveShape::kCylinder);
  EXPECT_DOUBLE_EQ(prims[0].size_m[0], 0.14);  // height
  EXPECT_DOUBLE_EQ(prims[0].size_m[1], 0.03);  // radius
  EXPECT_NEAR(prims[0].X_WP.translation().z(), 1.619494216899385, 1e-12);
}

TEST(MbmProblem, MalformedFilesNameFileKeyAndLine) {
  const auto scene = [](const std::string& body) { return "world:\n  collision_objects:\n    - id: a\n" + body; };
  auto unknown = load_mbm_scene(write_temp(
      "unknown.yaml",
      scene("      primitives:\n        - type: cone\n          dimensions: [1, 2]\n"
            "      primitive_poses:\n        - position: [0, 0, 0]\n          orientation: [0, 0, 0, 1]\n")));
  ASSERT_EQ(unknown.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(unknown.status().message().find("unknown.yaml:5:"), std::string_view::npos) << unknown.status().message();
  EXPECT_NE(unknown.status().message().find("primitives[0].type"), std::string_view::npos);

  auto bad_number = load_mbm_scene(write_temp(
      "bad_number.yaml",
      scene("      primitives:\n        - type: box\n          dimensions: [1, wide, 2]\n"
            "      primitive_poses:\n        - position: [0, 0, 0]\n          orientation: [0, 0, 0, 1]\n")));
  ASSERT_EQ(bad_number.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(bad_number.status().message().find("dimensions[1]"), std::string_view::npos);

  auto bad_quat = load_mbm_scene(write_temp(
      "bad_quat.yaml",
      scene("      primitives:\n        - type: box\n          dimensions: [1, 1, 2]\n"
            "      primitive_poses:\n        - position: [0, 0, 0]\n          orientation: [0, 0, 0, 2]\n")));
  EXPECT_EQ(bad_quat.status().code(), lib::ErrorCode::kParseError);

  auto missing = load_mbm_scene(write_temp("missing.yaml", scene("      primitives: []\n")));
  ASSERT_EQ(missing.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(missing.status().message().find("primitive_poses"), std::string_view::npos);

  auto broken = load_mbm_scene(write_temp("broken.yaml", "world: [\n"));
  EXPECT_EQ(broken.status().code(), lib::ErrorCode::kParseError);
  EXPECT_EQ(load_mbm_scene("/nonexistent/scene0001.yaml").status().code(), lib::ErrorCode::kNotFound);

  auto no_joint = load_mbm_request(write_temp(
      "request.yaml",
      "start_state:\n  joint_state:\n    name: [shoulder_pan_joint]\n    position: [0]\n"
      "goal_constraints:\n  - joint_constraints:\n      - joint_name: shoulder_pan_joint\n        position: 1\n"));
  ASSERT_EQ(no_joint.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(no_joint.status().message().find("shoulder_lift_joint"), std::string_view::npos);
  EXPECT_EQ(load_mbm_family("/nonexistent").status().code(), lib::ErrorCode::kNotFound);
}

const char* kOneBox =
    "world:\n  collision_objects:\n    - id: a\n"
    "      primitives:\n        - type: box\n          dimensions: [1, 1, 2]\n"
    "      primitive_poses:\n        - position: [0, 0, 0]\n          orientation: [0, 0, 0, 1]\n";

TEST(MbmProblem, FixedFrameTransformThatIsNotIdentityIsRefusedNotIgnored) {
  const std::string frames =
      "fixed_frame_transforms:\n  - transform:\n      rotation: [0, 0, 0, 1]\n"
      "      translation: [0, 0, 0]\n    child_frame_id: world\n";
  auto identity = load_mbm_scene(write_temp("identity_frame.yaml", frames + kOneBox));
  ASSERT_TRUE(identity.ok()) << identity.status().to_string();  // as every MotionBenchMaker scene writes it
  EXPECT_EQ(identity->primitives.size(), 1u);
  const std::string moved =
      "fixed_frame_transforms:\n  - transform:\n      rotation: [0, 0, 0, 1]\n"
      "      translation: [0.5, 0, 0]\n    child_frame_id: world\n";
  auto refused = load_mbm_scene(write_temp("moved_frame.yaml", moved + kOneBox));
  ASSERT_EQ(refused.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(refused.status().message().find("moved_frame.yaml:2:"), std::string_view::npos)
      << refused.status().message();
  EXPECT_NE(refused.status().message().find("fixed_frame_transforms[0]': not the identity"), std::string_view::npos)
      << refused.status().message();
}

TEST(MbmProblem, DuplicateKeyInASceneNamesBothLines) {
  auto r = load_mbm_scene(write_temp("duplicate.yaml", std::string(kOneBox) + "world: {}\n"));
  ASSERT_EQ(r.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(r.status().message().find("duplicate.yaml:10:1: key 'world': given twice (lines 1 and 10)"),
            std::string_view::npos)
      << r.status().message();
}

// A case of fuzz_mbm: a key looked up in a node of another kind (world: a scalar) is a parse
// error, not a YAML::BadSubscript thrown out of the reader.
TEST(MbmProblem, FuzzWorldThatIsAScalarIsAParseError) {
  auto r = parse_mbm_scene("world: 3\n", "scene0001.yaml");
  ASSERT_EQ(r.status().code(), lib::ErrorCode::kParseError);
  EXPECT_EQ(r.status().message(), "scene0001.yaml:1:8: key 'world': expected a map");
  auto objects = parse_mbm_scene("world:\n  collision_objects:\n    - 7\n", "scene0002.yaml");
  ASSERT_EQ(objects.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(objects.status().message().find("scene0002.yaml:3:7: key 'world.collision_objects[0]'"),
            std::string_view::npos)
      << objects.status().message();
}

// A primitive of 1e300 m is refused where it is read, and a sampler asked for more points than
// it holds says so before it allocates anything.
TEST(MbmProblem, HugePrimitiveIsRefusedAndSamplingIsCapped) {
  auto huge = parse_mbm_scene(
      "world:\n  collision_objects:\n    - id: a\n      primitives:\n        - type: box\n"
      "          dimensions: [1e300, 1, 1]\n      primitive_poses:\n"
      "        - position: [0, 0, 0]\n          orientation: [0, 0, 0, 1]\n",
      "scene0001.yaml");
  ASSERT_EQ(huge.status().code(), lib::ErrorCode::kParseError);
  EXPECT_EQ(huge.status().message(),
            "scene0001.yaml:6:24: key 'world.collision_objects[0].primitives[0].dimensions[0]': 1e300 m is outside "
            "(0, 100] m");
  auto far = parse_mbm_scene(
      "world:\n  collision_objects:\n    - id: a\n      primitives:\n        - type: sphere\n"
      "          dimensions: [1]\n      primitive_poses:\n"
      "        - position: [1e9, 0, 0]\n          orientation: [0, 0, 0, 1]\n",
      "scene0001.yaml");
  ASSERT_EQ(far.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(far.status().message().find("position': beyond 1000 m of the origin"), std::string_view::npos)
      << far.status().message();

  MbmScene scene;
  ScenePrimitive box;
  box.shape = PrimitiveShape::kBox;
  box.size_m = {100.0, 100.0, 100.0};
  scene.primitives.push_back(box);
  std::vector<Eigen::Vector3f> points;
  const lib::Status capped = sample_primitive_surfaces(scene, 0.0005, points);
  EXPECT_EQ(capped.code(), lib::ErrorCode::kCapacityExceeded) << capped.to_string();
  EXPECT_TRUE(points.empty());
  EXPECT_EQ(sample_primitive_surfaces(scene, 0.0, points).code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_TRUE(sample_primitive_surfaces(scene, 1.0, points).ok());
  EXPECT_LE(points.size(), 2u * 3u * 102u * 102u);
}

// A case of tests/apps/hostile_inputs.py: a request's joint of 1e300 rad is refused where it is
// read, naming its key.
TEST(MbmProblem, RequestJointOf1e300IsRefusedWhereItIsRead) {
  const std::string goal =
      "goal_constraints:\n  - joint_constraints:\n      - joint_name: shoulder_pan_joint\n        position: ";
  auto start = parse_mbm_request(
      "start_state:\n  joint_state:\n    name: [shoulder_pan_joint]\n    position: [1e300]\n" + goal + "0\n",
      "request0001.yaml");
  ASSERT_EQ(start.status().code(), lib::ErrorCode::kParseError);
  EXPECT_EQ(
      start.status().message(),
      "request0001.yaml:4:16: key 'start_state.joint_state.position[0]': 1e+300 rad is outside [-12.5664, 12.5664]");
  auto goal_far = parse_mbm_request(
      "start_state:\n  joint_state:\n    name: [shoulder_pan_joint]\n    position: [0]\n" + goal + "-20\n",
      "request0001.yaml");
  ASSERT_EQ(goal_far.status().code(), lib::ErrorCode::kParseError);
  EXPECT_NE(goal_far.status().message().find("joint_constraints[0].position': -20 rad is outside"),
            std::string_view::npos)
      << goal_far.status().message();
}

TEST(MbmProblem, DevZeroSceneIsNotARegularFile) {
  auto r = load_mbm_scene("/dev/zero");
  ASSERT_EQ(r.status().code(), lib::ErrorCode::kIoError);
  EXPECT_EQ(r.status().message(), "/dev/zero: not a regular file (MotionBenchMaker YAML)");
}

// Distance from p to the surface of an axis-aligned box of half-extents h at the origin.
double box_surface_distance(const lib::Vector3& p, const lib::Vector3& h) {
  const lib::Vector3 q = p.cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}

TEST(MbmProblem, SurfaceSamplesLieOnAndCoverThePrimitives) {
  MbmScene scene;
  ScenePrimitive box;
  box.shape = PrimitiveShape::kBox;
  box.size_m = {0.3, 0.2, 0.05};
  box.X_WP = Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.7, lib::Vector3(1, 1, 0).normalized());
  scene.primitives.push_back(box);
  ScenePrimitive cyl;
  cyl.shape = PrimitiveShape::kCylinder;
  cyl.size_m = {0.12, 0.03, 0};
  scene.primitives.push_back(cyl);
  const double spacing = 0.01;
  std::vector<Eigen::Vector3f> points;
  ASSERT_TRUE(sample_primitive_surfaces(scene, spacing, points).ok());
  ASSERT_GT(points.size(), 100u);
  std::vector<lib::Vector3> box_pts;
  for (const auto& pf : points) {
    const lib::Vector3 p = pf.cast<double>();
    const lib::Vector3 in_box = box.X_WP.inverse() * p;
    const double d_box = box_surface_distance(in_box, 0.5 * box.size_m);
    const double d_cyl = std::max(std::abs(std::hypot(p.x(), p.y()) - 0.03) * (std::abs(p.z()) < 0.06 - 1e-6),
                                  std::abs(std::abs(p.z()) - 0.06) * (std::hypot(p.x(), p.y()) < 0.03 - 1e-6));
    EXPECT_LT(std::min(d_box, d_cyl), 1e-5) << p.transpose();
    if (d_box < 1e-5) box_pts.push_back(in_box);
  }
  // Random points on the box's faces all have a sample within spacing.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const lib::Vector3 h = 0.5 * box.size_m;
  for (int i = 0; i < 500; ++i) {
    lib::Vector3 q(u(rng) * h.x(), u(rng) * h.y(), u(rng) * h.z());
    const int axis = i % 3;
    q[axis] = (i % 2 == 0 ? 1 : -1) * h[axis];
    double best = 1e9;
    for (const auto& p : box_pts) best = std::min(best, (p - q).norm());
    EXPECT_LE(best, spacing) << q.transpose();
  }
}

// A MoveIt collision object with a mesh (shape_msgs/Mesh, as rosbag/yaml writes it): a unit
// right triangle and a second triangle (vertices as lists), at a mesh pose under an object pose.
std::string mesh_scene(const std::string& indices, const std::string& poses = "") {
  return "world:\n  collision_objects:\n    - id: bracket\n"
         "      pose:\n        position: [1, 0, 0]\n        orientation: [0, 0, 0, 1]\n"
         "      meshes:\n        - vertices:\n            - {x: 0, y: 0, z: 0}\n            - {x: 0.5, y: 0, z: 0}\n"
         "            - [0, 0.5, 0]\n            - {x: 0, y: 0, z: 0.5}\n"
         "          triangles:\n            - vertex_indices: [0, 1, 2]\n            - vertex_indices: " +
         indices + "\n" +
         (poses.empty() ? "      mesh_poses:\n        - position: [0, 0, 1]\n          orientation: [0, 0, 0, 1]\n"
                        : poses);
}

TEST(MbmProblem, MeshesParseAtTheirPosesAndSampleOnTheirTriangles) {
  auto scene = parse_mbm_scene(mesh_scene("[0, 1, 3]"), "scene0001.yaml");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->primitives.size(), 1u);
  const ScenePrimitive& p = scene->primitives[0];
  EXPECT_EQ(p.shape, PrimitiveShape::kMesh);
  EXPECT_EQ(p.object_id, "bracket");
  ASSERT_NE(p.mesh, nullptr);
  EXPECT_EQ(p.mesh->vertices_O.size(), 4u);
  EXPECT_EQ(p.mesh->triangles[1], (std::array<std::uint32_t, 3>{0, 1, 3}));
  EXPECT_LT((p.X_WP.translation() - lib::Vector3(1, 0, 1)).norm(), 1e-12);
  const CollisionObject object = to_collision_object(p);
  EXPECT_EQ(object.shape, CollisionObject::Shape::kMesh);
  EXPECT_TRUE(object.validate().ok());
  // Samples on the two triangles (z = 1 and y = 0 planes through (1, 0, 1)), every point of the
  // first within the spacing of one.
  std::vector<Eigen::Vector3f> points;
  const double spacing = 0.02;
  ASSERT_TRUE(sample_primitive_surfaces(*scene, spacing, points).ok());
  ASSERT_GT(points.size(), 100u);
  for (const auto& pf : points) {
    const lib::Vector3 q = pf.cast<double>() - lib::Vector3(1, 0, 1);
    const bool on_first = std::abs(q.z()) < 1e-6 && q.x() >= -1e-6 && q.y() >= -1e-6 && q.x() + q.y() <= 0.5 + 1e-6;
    const bool on_second = std::abs(q.y()) < 1e-6 && q.x() >= -1e-6 && q.z() >= -1e-6 && q.x() + q.z() <= 0.5 + 1e-6;
    EXPECT_TRUE(on_first || on_second) << q.transpose();
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 0.5);
  for (int i = 0; i < 300; ++i) {
    double x = u(rng), y = u(rng);
    if (x + y > 0.5) std::tie(x, y) = std::make_pair(0.5 - x, 0.5 - y);
    const lib::Vector3 q(1 + x, y, 1);
    double best = 1e9;
    for (const auto& pf : points) best = std::min(best, (pf.cast<double>() - q).norm());
    EXPECT_LE(best, spacing + 1e-6) << q.transpose();
  }
  // The cap is checked before anything is sampled.
  std::vector<Eigen::Vector3f> capped;
  EXPECT_EQ(sample_primitive_surfaces(*scene, 0.001, capped, 1000).code(), lib::ErrorCode::kCapacityExceeded);
  EXPECT_TRUE(capped.empty());
}

TEST(MbmProblem, MalformedMeshesNameKeyLineAndCause) {
  const struct {
    std::string yaml;
    const char* expected;
  } cases[] = {
      {mesh_scene("[0, 1, 4]"),
       "scene0001.yaml:15:31: key 'world.collision_objects[0].meshes[0].triangles[1]."
       "vertex_indices': indices must be integers in [0, 4)"},
      {mesh_scene("[0, 1.5, 2]"), "indices must be integers"},
      {mesh_scene("[0, 1]"), "vertex_indices': expected 3 numbers, got 2"},
      {mesh_scene("[0, 1, 3]", "      mesh_poses: []\n"), "meshes and mesh_poses must be lists of the same length"},
      {mesh_scene("[0, 1, 3]", " "), "required key is missing"},
      // Both triangles on one line: nothing but degenerate triangles.
      {mesh_scene("[0, 0, 1]").replace(mesh_scene("[0, 0, 1]").find("[0, 0.5, 0]"), 11, "[1.0, 0, 0]"),
       "collision object 'bracket': mesh has only degenerate triangles"},
      {"world:\n  collision_objects:\n    - id: empty\n", "an object needs primitives"},
  };
  for (const auto& c : cases) {
    auto scene = parse_mbm_scene(c.yaml, "scene0001.yaml");
    ASSERT_FALSE(scene.ok()) << c.yaml;
    EXPECT_EQ(scene.status().code(), lib::ErrorCode::kParseError);
    EXPECT_NE(scene.status().message().find(c.expected), std::string_view::npos) << scene.status().message();
  }
}

}  // namespace
}  // namespace cgrasp::motion
