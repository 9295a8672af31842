// Collision objects (boxes, cylinders, spheres in W) in the CollisionChecker: their checks
// against plain FCL on random states and at contact (the boundary found by bisection agrees
// with FCL's to 10 micrometres), no heap per check, bad objects refused with their names; the
// YAML form of every shape, meshes from STL and OBJ files beside the YAML file included.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "box_stl.hpp"
#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cluttered_scene.hpp"
#include "primitive_scene.hpp"
#include "ur5_fixture.hpp"

namespace cgrasp::motion {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomStates = 4000;  // plain FCL under ASan is ~10x slower
constexpr int kContacts = 30;
#else
constexpr int kRandomStates = 40000;
constexpr int kContacts = 150;
#endif

using test::load_ur5;
using test::Ur5;

// A tilted box, cylinder and ball, and a table under the arm, all within its reach.
std::vector<CollisionObject> scene_objects() { return test::objects_within_reach(); }

TEST(CollisionObject, AgreesWithPlainFclOnRandomStates) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  for (const CollisionObject& o : scene_objects()) ASSERT_TRUE(checker->add_object(o).ok()) << o.name;
  ASSERT_EQ(checker->static_obstacle_count(), 4u);
  std::mt19937_64 rng(31);
  int object_hits = 0;
  std::vector<int> hits_per_object(4, 0);
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = test::random_state(ur5.robot.limits(), rng);
    const CheckResult ours = checker->check(q);
    const CheckResult fcl = checker->check_plain_fcl(q);
    ASSERT_EQ(ours.free(), fcl.free()) << "state " << i << ": ours " << to_string(ours.verdict) << ", FCL "
                                       << to_string(fcl.verdict);
    if (ours.verdict == StateVerdict::kStaticObstacle) {
      ++object_hits;
      ++hits_per_object[static_cast<std::size_t>(ours.other)];
    }
  }
  // Every object is met by some states, so each shape's test was exercised.
  EXPECT_GT(object_hits, kRandomStates / 50);
  for (int k = 0; k < 4; ++k) EXPECT_GT(hits_per_object[k], 0) << checker->object(k).name;
}

// One body of the arm against one object slid along a line through the body's centre: the
// states that collide form an interval from the centre (both shapes are convex), whose end is
// found by bisection on our verdict; FCL must see contact 10 um inside it and none 10 um beyond.
TEST(CollisionObject, ContactBoundaryAgreesWithFcl) {
  const Ur5 ur5 = load_ur5();
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  constexpr double kBeyond_m = 1e-5;
  int tested = 0;
  for (int c = 0; c < kContacts; ++c) {
    const int body = 1 + static_cast<int>(rng() % (ur5.model.bodies.size() - 1));
    auto one = CollisionModel::create({ur5.model.bodies[static_cast<std::size_t>(body)]}, 2, {}, 0.0);
    ASSERT_TRUE(one.ok());
    const JointVector q = test::random_state(ur5.robot.limits(), rng);
    LinkPoses X_WL;
    ur5.robot.link_poses(q, X_WL, ur5.robot.X_WB());
    const CollisionBody& b = one->bodies[0];
    const lib::Vector3 centre_W = X_WL[b.link] * b.X_LS.translation();
    const lib::Vector3 dir = lib::Vector3(unit(rng), unit(rng), unit(rng)).normalized();
    const lib::Quaternion rotation = lib::Quaternion::UnitRandom();
    const int shape = c % 3;
    const auto object_at = [&](double s) {
      lib::Isometry3 X = lib::Isometry3::Identity();
      X.linear() = rotation.toRotationMatrix();
      X.translation() = centre_W + s * dir;
      if (shape == 0) return CollisionObject::box("box", X, {0.08, 0.15, 0.05});
      if (shape == 1) return CollisionObject::cylinder("cylinder", X, 0.04, 0.2);
      return CollisionObject::sphere("sphere", X.translation(), 0.06);
    };
    const auto hits = [&](double s, bool plain_fcl) {
      auto checker = CollisionChecker::create(ur5.robot, *one, OctreeObstacles{});
      if (!checker.ok() || !checker->add_object(object_at(s)).ok()) std::abort();
      return plain_fcl ? !checker->is_valid_plain_fcl(q) : !checker->is_valid(q);
    };
    ASSERT_TRUE(hits(0.0, false));
    ASSERT_FALSE(hits(2.0, false));
    double in = 0.0;
    double out = 2.0;
    while (out - in > 1e-7) {
      const double mid = 0.5 * (in + out);
      (hits(mid, false) ? in : out) = mid;
    }
    EXPECT_TRUE(hits(in - kBeyond_m, true)) << "shape " << shape << " body " << b.name << " s " << in;
    EXPECT_FALSE(hits(out + kBeyond_m, true)) << "shape " << shape << " body " << b.name << " s " << out;
    ++tested;
  }
  EXPECT_EQ(tested, kContacts);
}

TEST(CollisionObject, CheckAllocatesNothing) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  // More objects than one packet pass holds, so the chunked cull runs more than once.
  for (int k = 0; k < 20; ++k) {
    const double a = 0.3 * k;
    ASSERT_TRUE(
        checker->add_object(CollisionObject::sphere("ball", {0.6 * std::cos(a), 0.6 * std::sin(a), 0.3}, 0.05)).ok());
  }
  std::mt19937_64 rng(33);
  std::vector<JointVector> states(2000);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  int free_count = 0;
  lib::AllocationProbe probe;
  for (const auto& q : states) free_count += checker->is_valid(q) ? 1 : 0;
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_GT(free_count, 0);
  EXPECT_LT(free_count, 2000);
}

TEST(CollisionObject, BadObjectsAreRefusedByName) {
  const lib::Isometry3 I = lib::Isometry3::Identity();
  EXPECT_TRUE(CollisionObject::box("ok", I, {1, 1, 1}).validate().ok());
  const auto refused = [](const CollisionObject& o, const char* cause) {
    const lib::Status s = o.validate();
    EXPECT_EQ(s.code(), lib::ErrorCode::kInvalidArgument) << o.name;
    EXPECT_NE(s.to_string().find(o.name), std::string::npos) << s.to_string();
    EXPECT_NE(s.to_string().find(cause), std::string::npos) << s.to_string();
  };
  refused(CollisionObject::box("flat", I, {1, 0, 1}), "sizes");
  refused(CollisionObject::box("huge", I, {1, 1, 1e3}), "sizes");
  refused(CollisionObject::cylinder("thin", I, -0.1, 1), "sizes");
  refused(CollisionObject::sphere("nan ball", {0, 0, 0}, std::numeric_limits<double>::quiet_NaN()), "sizes");
  refused(CollisionObject::sphere("far ball", {0, 0, 2e3}, 0.1), "pose");
  lib::Isometry3 bad = I;
  bad.translation().x() = std::numeric_limits<double>::infinity();
  refused(CollisionObject::box("inf box", bad, {1, 1, 1}), "pose");
  lib::Isometry3 sheared = I;
  sheared.linear()(0, 1) = 0.5;
  refused(CollisionObject::box("sheared", sheared, {1, 1, 1}), "rotation");
  lib::Isometry3 mirrored = I;
  mirrored.linear()(2, 2) = -1.0;
  refused(CollisionObject::box("mirrored", mirrored, {1, 1, 1}), "rotation");

  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  EXPECT_EQ(checker->add_object(CollisionObject::box("flat", I, {1, 0, 1})).code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(checker->static_obstacle_count(), 0u);
  ASSERT_TRUE(checker->add_object(CollisionObject::sphere("ball", {1, 1, 1}, 0.1)).ok());
  EXPECT_EQ(checker->object(0).name, "ball");
  EXPECT_EQ(checker->object(0).shape, CollisionObject::Shape::kSphere);
}

namespace fs = std::filesystem;

// A folder of its own for the files of one test.
fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "cgrasp_collision_object_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_file(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
}

// Reads the file's collision_objects list as a cell file does, meshes relative to its folder.
lib::Result<std::vector<CollisionObject>> read_objects(const fs::path& yaml_file) {
  auto reader = lib::ConfigReader::from_file(yaml_file);
  if (!reader.ok()) return reader.status();
  std::vector<CollisionObject> objects;
  reader->list("collision_objects", [&](lib::ConfigReader& s, std::size_t) {
    CollisionObject o;
    read_collision_object(s, o, yaml_file.parent_path());
    if (!s.failed()) objects.push_back(std::move(o));
  });
  CGRASP_RETURN_IF_ERROR(reader->finish());
  return objects;
}

TEST(CollisionObjectYaml, MeshesAreReadFromStlAndObjBesideTheFile) {
  const fs::path dir = temp_dir("meshes");
  write_file(dir / "table.stl", cgrasp::test::box_stl(1000.0, 1200.0, 40.0));  // millimetres
  write_file(dir / "parts" / "bracket.OBJ",
             "# an L of two quads\nv 0 0 0\nv 0.1 0 0\nv 0.1 0.05 0\nv 0 0.05 0\nv 0 0 0.08\nv 0 0.05 0.08\n"
             "f 1 2 3 4\nf 1 4 6 5\n");
  write_file(dir / "cell.yaml",
             "collision_objects:\n"
             "  - {name: table, mesh: {file: table.stl, scale: 0.001, xyz_m: [0.5, 0, -0.02]}}\n"
             "  - name: bracket\n"
             "    mesh: {file: parts/bracket.OBJ, xyz_m: [0.3, 0.2, 0.0], rpy_rad: [0, 0, 1.5707963267948966]}\n"
             "  - {name: ball, sphere: {radius_m: 0.05, xyz_m: [0.2, 0.4, 0.05]}}\n");
  auto objects = read_objects(dir / "cell.yaml");
  ASSERT_TRUE(objects.ok()) << objects.status().to_string();
  ASSERT_EQ(objects->size(), 3u);
  const CollisionObject& table = (*objects)[0];
  EXPECT_EQ(table.shape, CollisionObject::Shape::kMesh);
  ASSERT_NE(table.mesh, nullptr);
  EXPECT_EQ(table.mesh->triangles.size(), 12u);
  // Scaled to metres and posed: the same box as {size_m: [1.0, 1.2, 0.04], xyz_m: [0.5, 0, -0.02]}.
  const Eigen::AlignedBox3d table_W = table.world_bounds_W();
  EXPECT_NEAR((table_W.min() - lib::Vector3(0.0, -0.6, -0.04)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((table_W.max() - lib::Vector3(1.0, 0.6, 0.0)).norm(), 0.0, 1e-6);
  const CollisionObject& bracket = (*objects)[1];
  EXPECT_EQ(bracket.shape, CollisionObject::Shape::kMesh);
  ASSERT_NE(bracket.mesh, nullptr);
  EXPECT_EQ(bracket.mesh->vertices_O.size(), 6u);
  EXPECT_EQ(bracket.mesh->triangles.size(), 4u);  // two quads fanned
  // Yaw 90 deg: the bracket's 0.1 m along O's x lies along W's y.
  EXPECT_NEAR((bracket.X_WO * lib::Vector3(0.1, 0, 0) - lib::Vector3(0.3, 0.3, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ((*objects)[2].shape, CollisionObject::Shape::kSphere);
  EXPECT_TRUE(table.validate().ok());
  EXPECT_TRUE(bracket.validate().ok());
}

TEST(CollisionObjectYaml, BadMeshesAreErrorsNamingTheKeyAndTheFile) {
  const fs::path dir = temp_dir("bad");
  write_file(dir / "part.stl", cgrasp::test::box_stl(0.1, 0.1, 0.1));
  write_file(dir / "part.ply", "ply\nformat ascii 1.0\n");
  write_file(dir / "broken.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  write_file(dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  struct Case {
    const char* object;
    std::vector<const char*> expected;  // in the message
  };
  const Case cases[] = {
      {"{name: a, mesh: {file: missing.stl}}", {"collision_objects[1].mesh.file", "'missing.stl'", "no such file"}},
      {"{name: a, mesh: {file: part.ply}}", {"collision_objects[1].mesh.file", "'part.ply'", "not a mesh file"}},
      {"{name: a, mesh: {file: broken.obj}}", {"collision_objects[1].mesh.file", "'broken.obj'", "broken.obj:4"}},
      {"{name: a, mesh: {file: part.stl, scale: 0}}", {"collision_objects[1].mesh.scale", "must be > 0"}},
      {"{name: a, mesh: {file: part.stl, scale: 2000}}", {"collision_objects[1].mesh.scale", "outside"}},
      {"{name: a, mesh: {file: part.stl, scale: -0.001}}", {"collision_objects[1].mesh.scale", "outside"}},
      {"{name: a, mesh: {scale: 0.001}}", {"collision_objects[1].mesh.file", "required"}},
      {"{name: a, mesh: {file: part.stl, colour: red}}", {"collision_objects[1].mesh.colour", "unknown key"}},
      {"{name: a, mesh: {file: part.stl, xyz_m: [2000, 0, 0]}}", {"collision_objects[1].mesh.xyz_m", "outside"}},
      {"{name: a, mesh: {file: flat.obj}}", {"collision_objects[1].mesh", "degenerate"}},
      {"{name: a, mesh: {file: part.stl}, box: {size_m: [1, 1, 1]}}", {"exactly one of"}},
  };
  for (const Case& c : cases) {
    write_file(dir / "cell.yaml",
               std::string("collision_objects:\n  - {name: ok, sphere: {radius_m: 0.1}}\n  - ") + c.object + "\n");
    auto objects = read_objects(dir / "cell.yaml");
    ASSERT_FALSE(objects.ok()) << c.object;
    EXPECT_EQ(objects.status().code(), lib::ErrorCode::kParseError) << c.object;
    const std::string message = objects.status().to_string();
    for (const char* part : c.expected) EXPECT_NE(message.find(part), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace cgrasp::motion
