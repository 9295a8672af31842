// The cell's known solids (sim_cell.yaml's collision_objects): read with their ranges, and
// checked exactly by the checkers the plan stage builds, beside the map, whose known-object
// filter takes them too, meshes included (the table as an STL picks as the box does).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "box_stl.hpp"
#include "cgrasp/lib/config.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "cgrasp/pipeline/sim_cell_config.hpp"

namespace cgrasp::pipeline {
namespace {

std::filesystem::path cell_file() { return std::filesystem::path(CGRASP_SOURCE_DIR) / "pipeline/config/sim_cell.yaml"; }

// A cell file with only the required keys and the given collision_objects block.
lib::Result<SimCellConfig> parse_with_objects(const std::string& objects_yaml) {
  const std::string yaml =
      "robot_file: r.yaml\ngrasp_config_file: g.yaml\ngripper_file: h.yaml\n"
      "home_q_rad: [0, -1.5, 1.5, -1.5, -1.5, 0]\nworld: {}\npick: {}\n" +
      objects_yaml;
  return parse_sim_cell_config(yaml, "cell.yaml", "/nonexistent");
}

TEST(CellObjects, TheCellFileListsTheSimulatedTableAsABox) {
  auto config = load_sim_cell_config(cell_file());
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  ASSERT_EQ(config->collision_objects.size(), 1u);
  const motion::CollisionObject& table = config->collision_objects[0];
  EXPECT_EQ(table.name, "table");
  EXPECT_EQ(table.shape, motion::CollisionObject::Shape::kBox);
  // The simulated scenes' table (hal::sim::TableSpec): top face z = 0, 1.0 x 1.2 x 0.04 m at x 0.5.
  const hal::sim::TableSpec spec;
  EXPECT_NEAR(table.X_WO.translation().z() + 0.5 * table.size_m.z(), spec.top_centre_W.z(), 1e-12);
  EXPECT_NEAR(table.X_WO.translation().x(), spec.top_centre_W.x(), 1e-12);
  EXPECT_NEAR(table.size_m.x(), spec.length_x_m, 1e-12);
  EXPECT_NEAR(table.size_m.y(), spec.width_y_m, 1e-12);
  EXPECT_NEAR(table.size_m.z(), spec.thickness_m, 1e-12);
}

TEST(CellObjects, EveryShapeIsReadWithItsPose) {
  auto config = parse_with_objects(
      "collision_objects:\n"
      "  - {name: shelf, box: {size_m: [0.3, 0.2, 0.02], xyz_m: [0.6, 0.1, 0.4], rpy_rad: [0, 0, "
      "1.5707963267948966]}}\n"
      "  - {name: post, cylinder: {radius_m: 0.03, length_m: 0.5, xyz_m: [0.8, -0.3, 0.25]}}\n"
      "  - {name: ball, sphere: {radius_m: 0.05, xyz_m: [0.2, 0.4, 0.05]}}\n");
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  ASSERT_EQ(config->collision_objects.size(), 3u);
  const motion::CollisionObject& shelf = config->collision_objects[0];
  EXPECT_EQ(shelf.shape, motion::CollisionObject::Shape::kBox);
  // Yaw 90 deg: the box's x axis along W's y.
  EXPECT_NEAR((shelf.X_WO.linear() * lib::Vector3::UnitX() - lib::Vector3::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((shelf.X_WO.translation() - lib::Vector3(0.6, 0.1, 0.4)).norm(), 0.0, 1e-12);
  EXPECT_EQ(config->collision_objects[1].shape, motion::CollisionObject::Shape::kCylinder);
  EXPECT_DOUBLE_EQ(config->collision_objects[1].length_m, 0.5);
  EXPECT_EQ(config->collision_objects[2].shape, motion::CollisionObject::Shape::kSphere);
  EXPECT_DOUBLE_EQ(config->collision_objects[2].radius_m, 0.05);
}

TEST(CellObjects, BadObjectsAreErrorsNamingTheKey) {
  struct Case {
    const char* yaml;
    const char* expected;  // in the message
  };
  const Case cases[] = {
      {"collision_objects:\n  - {name: a, box: {size_m: [1, 1, 1]}, sphere: {radius_m: 1}}\n", "exactly one of"},
      {"collision_objects:\n  - {name: a}\n", "exactly one of"},
      {"collision_objects:\n  - {name: a, box: {size_m: [1, -1, 1]}}\n", "size_m"},
      {"collision_objects:\n  - {name: a, box: {size_m: [1, 1, 1e9]}}\n", "size_m"},
      {"collision_objects:\n  - {name: a, sphere: {radius_m: 0.1, xyz_m: [1e6, 0, 0]}}\n", "xyz_m"},
      {"collision_objects:\n  - {name: a, cylinder: {radius_m: 0.1}}\n", "length_m"},
      {"collision_objects:\n  - {name: a, box: {size_m: [1, 1, 1], rpy_rad: [0, 0, 99]}}\n", "rpy_rad"},
      {"collision_objects:\n  - {name: a, sphere: {radius_m: 0.1, rpy_rad: [0, 0, 0]}}\n", "rpy_rad"},
      {"collision_objects:\n  - {name: a, cone: {radius_m: 0.1}}\n", "exactly one of"},
      {"collision_objects:\n  - {name: a, sphere: {radius_m: 0.1}}\n  - {name: a, sphere: {radius_m: 0.2}}\n",
       "names another"},
      {"collision_objects: {name: a}\n", "expected a list"},
  };
  for (const Case& c : cases) {
    auto config = parse_with_objects(c.yaml);
    ASSERT_FALSE(config.ok()) << c.yaml;
    EXPECT_EQ(config.status().code(), lib::ErrorCode::kParseError) << c.yaml;
    const std::string message = config.status().to_string();
    EXPECT_NE(message.find("collision_objects"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

namespace fs = std::filesystem;

// The shipped cell with its table read from the YAML form {name: table, mesh: {file: table.stl,
// xyz_m: the box's}}, the STL (the same box as 12 triangles) written beside it.
lib::Result<SimCellConfig> cell_with_mesh_table() {
  auto config = load_sim_cell_config(cell_file());
  if (!config.ok()) return config;
  const motion::CollisionObject box = config->collision_objects.at(0);
  const fs::path dir = fs::temp_directory_path() / "cgrasp_cell_objects_test";
  fs::create_directories(dir);
  std::ofstream(dir / "table.stl", std::ios::binary) << test::box_stl(box.size_m.x(), box.size_m.y(), box.size_m.z());
  const lib::Vector3 p = box.X_WO.translation();
  const std::string yaml = "{name: table, mesh: {file: table.stl, xyz_m: [" + std::to_string(p.x()) + ", " +
                           std::to_string(p.y()) + ", " + std::to_string(p.z()) + "]}}";
  auto reader = lib::ConfigReader::from_string(yaml, "table.yaml");
  if (!reader.ok()) return reader.status();
  motion::CollisionObject table;
  motion::read_collision_object(*reader, table, dir);
  CGRASP_RETURN_IF_ERROR(reader->finish());
  config->collision_objects[0] = table;
  return config;
}

// A cell file names a mesh file relative to its own folder; a missing one is an error naming
// the key and the file.
TEST(CellObjects, AMeshFileIsReadRelativeToTheCellFile) {
  const fs::path dir = fs::temp_directory_path() / "cgrasp_cell_objects_test" / "cell";
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "crate.stl", std::ios::binary) << test::box_stl(300.0, 200.0, 150.0);
  const std::string head =
      "robot_file: r.yaml\ngrasp_config_file: g.yaml\ngripper_file: h.yaml\n"
      "home_q_rad: [0, -1.5, 1.5, -1.5, -1.5, 0]\nworld: {}\npick: {}\ncollision_objects:\n";
  std::ofstream(dir / "cell.yaml")
      << head << "  - {name: crate, mesh: {file: meshes/crate.stl, scale: 0.001, xyz_m: [0.6, 0.2, 0.075]}}\n";
  auto config = load_sim_cell_config(dir / "cell.yaml");
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  ASSERT_EQ(config->collision_objects.size(), 1u);
  const motion::CollisionObject& crate = config->collision_objects[0];
  EXPECT_EQ(crate.shape, motion::CollisionObject::Shape::kMesh);
  const Eigen::AlignedBox3d box_W = crate.world_bounds_W();
  EXPECT_NEAR((box_W.min() - lib::Vector3(0.45, 0.1, 0.0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((box_W.max() - lib::Vector3(0.75, 0.3, 0.15)).norm(), 0.0, 1e-6);

  std::ofstream(dir / "cell.yaml") << head << "  - {name: crate, mesh: {file: crate.stl}}\n";
  const auto missing = load_sim_cell_config(dir / "cell.yaml");
  ASSERT_FALSE(missing.ok());
  const std::string message = missing.status().to_string();
  EXPECT_NE(message.find("collision_objects[0].mesh.file"), std::string::npos) << message;
  EXPECT_NE(message.find((dir / "crate.stl").string()), std::string::npos) << message;
}

// A mesh among the cell's objects is a known object of the map too; its triangles count
// against world.max_known_triangles, and a cell past the cap is refused naming the object.
TEST(CellObjects, AMeshObjectIsAKnownObjectOfTheMapWithinTheTriangleCap) {
  auto config = cell_with_mesh_table();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  ASSERT_EQ(config->collision_objects[0].shape, motion::CollisionObject::Shape::kMesh);
  ASSERT_EQ(config->collision_objects[0].mesh->triangles.size(), 12u);
  auto mesh = std::make_shared<motion::TriangleMesh>();
  mesh->vertices_O = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  mesh->triangles = {{0, 1, 2}};
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  X_WO.translation() = lib::Vector3(0.3, 0.4, 0.2);
  config->collision_objects.push_back(motion::CollisionObject::triangle_mesh("bracket", X_WO, mesh));
  config->world.max_known_triangles = 13;
  {
    auto cell = SimCell::create(*config, CellInput{});
    ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  }
  config->world.max_known_triangles = 12;
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_FALSE(cell.ok());
  EXPECT_EQ(cell.status().code(), lib::ErrorCode::kCapacityExceeded);
  EXPECT_NE(cell.status().message().find("'bracket'"), std::string_view::npos) << cell.status().message();
  EXPECT_NE(cell.status().message().find("max_known_triangles 12"), std::string_view::npos) << cell.status().message();
}

// Compute budgets and the RTDE timeout relaxed: these tests check behaviour on a shared machine
// (tests/pipeline/pick_pipeline_test.cpp says why).
void relax_for_tests(SimCellConfig& config) {
  StageBudgetsMs& b = config.pick.budgets_ms;
  for (double* budget : {&b.perceive, &b.integrate, &b.grasp, &b.plan, &b.parameterise}) *budget *= 20.0;
  config.rtde_timeout_cycles = 25;
}

// The tool pointing straight down over (x, y), the fingers' x along W's x: the fingers box
// (robot YAML: 0.05 m high, its bottom face 0.01 m beyond the tool point along z_T) has its
// bottom face at z_T - 0.01 m.
lib::Isometry3 tool_down_at(double x_m, double y_m, double z_m) {
  lib::Isometry3 X_WT = lib::Isometry3::Identity();
  X_WT.linear() = lib::Vector3(1.0, -1.0, -1.0).asDiagonal();
  X_WT.translation() = lib::Vector3(x_m, y_m, z_m);
  return X_WT;
}
constexpr double kFingersBelowToolM = 0.01;

// The checkers the plan stage built for the default scene's pick, asked about the fingers 5 mm
// above the table top and 5 mm into it, beside the table where the map holds no voxel (y -0.52,
// outside the workspace box): only the table object can tell the two apart.
TEST(CellObjects, ThePlanStagesCheckersTestTheTableExactly) {
  auto config = load_sim_cell_config(cell_file());
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  relax_for_tests(*config);
  ASSERT_LT(-0.52 + 0.035, config->world.workspace_min_W.y());  // the gripper body stays outside the box
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  PickPipeline& pipeline = (*cell)->pipeline();

  int probes[2] = {0, 0};  // transit, approach
  const auto probe = [&](PickContext& c, const lib::Budget&) -> lib::Status {
    const motion::RobotModel& robot = *c.parts.robot;
    const lib::Isometry3 X_BW = robot.X_WB().inverse();
    constexpr double kTableTopM = 0.0;
    motion::IkSolutions above, below;
    const int n_above =
        robot.inverse_kinematics(X_BW * tool_down_at(0.5, -0.52, kTableTopM + kFingersBelowToolM + 0.005), above);
    const motion::CollisionChecker* checkers[2] = {&*c.planning.checker, &*c.planning.approach_checker};
    for (int v = 0; v < 2; ++v) {
      for (int i = 0; i < n_above; ++i) {
        const motion::JointVector& q = above[static_cast<std::size_t>(i)];
        if (!checkers[v]->check(q).free()) continue;
        const int n_below = robot.inverse_kinematics(
            X_BW * tool_down_at(0.5, -0.52, kTableTopM + kFingersBelowToolM - 0.005), below, q);
        for (int k = 0; k < n_below; ++k) {
          const motion::JointVector& q_below = below[static_cast<std::size_t>(k)];
          if ((q_below - q).cwiseAbs().maxCoeff() > 0.2) continue;  // the same branch, 1 cm lower
          const motion::CheckResult why = checkers[v]->check(q_below);
          EXPECT_EQ(why.verdict, motion::StateVerdict::kStaticObstacle);
          if (why.other < 0 || why.body < 0) {
            ADD_FAILURE() << "no body or object named";
            continue;
          }
          EXPECT_EQ(checkers[v]->object(static_cast<std::size_t>(why.other)).name, "table");
          EXPECT_EQ(c.parts.collision_model->bodies[static_cast<std::size_t>(why.body)].name, "fingers");
          ++probes[v];
        }
      }
    }
    return lib::Status::ok_status();
  };
  ASSERT_TRUE(pipeline.insert_stage("parameterise", {make_stage("probe_table", probe), 50.0}).ok());
  const PickReport report = pipeline.run({}, {}, RunMode::kPlanOnly);
  ASSERT_TRUE(report.outcome.ok()) << report.outcome.to_string();
  // At least one IK branch free above with its neighbour below, in the transit and the
  // approach checker.
  EXPECT_GE(probes[0], 1);
  EXPECT_GE(probes[1], 1);
}

// The default scene picked with the shipped cell's table as its box and as the same box in 12
// triangles from an STL file: both picks lift the object, and the map leaves out as many of the
// table's points (the camera sees the table's top; no point lies deeper in it than the margin).
TEST(CellObjects, TheShippedCellPicksTheSameWithItsTableAsAMesh) {
  auto box_cell = load_sim_cell_config(cell_file());
  ASSERT_TRUE(box_cell.ok()) << box_cell.status().to_string();
  auto mesh_cell = cell_with_mesh_table();
  ASSERT_TRUE(mesh_cell.ok()) << mesh_cell.status().to_string();
  std::uint64_t filtered[2] = {0, 0};
  std::uint64_t endpoints[2] = {0, 0};
  int k = 0;
  for (SimCellConfig* config : {&*box_cell, &*mesh_cell}) {
    relax_for_tests(*config);
    auto cell = SimCell::create(*config, CellInput{});
    ASSERT_TRUE(cell.ok()) << cell.status().to_string();
    const PickReport r = (*cell)->pipeline().run();
    const char* table = k == 0 ? "box" : "mesh";
    EXPECT_TRUE(r.outcome.ok()) << table << ": " << r.outcome.to_string();
    EXPECT_TRUE(r.gripper.object_detected) << table;
    EXPECT_NEAR(r.gripper.width_m, (*cell)->simulated_object_width_m(), 0.005) << table;
    filtered[k] = r.integration.known_object_filtered;
    endpoints[k] = r.integration.endpoints;
    ++k;
  }
  // Measured: 161972 of the frame's 307200 points left out and 3175 endpoints kept, by both.
  // Equal but for a point the two float tests could round apart at the margin.
  EXPECT_GT(filtered[0], 100000u);
  EXPECT_NEAR(static_cast<double>(filtered[1]), static_cast<double>(filtered[0]), 1e-3 * filtered[0]);
  EXPECT_NEAR(static_cast<double>(endpoints[1]), static_cast<double>(endpoints[0]), 1e-2 * endpoints[0]);
}

}  // namespace
}  // namespace cgrasp::pipeline
