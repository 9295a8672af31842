// The known-object filter's meshes (KnownObject::Shape::kMesh, known_mesh_tree.hpp): the
// point-to-triangle distance against an independent reference, surface points within the
// margin filtered and farther ones not on posed meshes, the same verdicts as the box filter on
// a box given as a mesh except inside it (a mesh is a surface), a table and a wall given as
// meshes filtering what their boxes filter in whole frames, the triangle cap, bad meshes,
// the memory accounted and no allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/lib/config.hpp"
#include "cgrasp/world/world_model.hpp"
#include "known_mesh_tree.hpp"
#include "known_object_filter.hpp"
#include "synthetic_scene.hpp"
#include "table_scene.hpp"

namespace cgrasp::world {
namespace {

using test::box_mesh;
using test::cell_config;
using test::occupied_beside_box;
using test::SyntheticScene;
using test::TableScene;

constexpr double kMarginM = 0.01;

double segment_distance(const lib::Vector3& p, const lib::Vector3& a, const lib::Vector3& b) {
  const lib::Vector3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// The distance by another route: inside the triangle's prism the plane distance, else the
// nearest of its edges.
double reference_distance(const lib::Vector3& p, const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& c) {
  const lib::Vector3 n = (b - a).cross(c - a).normalized();
  const lib::Vector3 q = p - n.dot(p - a) * n;
  const bool inside =
      (b - a).cross(q - a).dot(n) >= 0.0 && (c - b).cross(q - b).dot(n) >= 0.0 && (a - c).cross(q - c).dot(n) >= 0.0;
  if (inside) return std::fabs(n.dot(p - a));
  return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

TEST(KnownMeshFilter, PointToTriangleDistanceMatchesAnIndependentReference) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int in_prism = 0;
  int beside = 0;
  double max_error = 0.0, max_sliver_error = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const lib::Vector3 a(unit(rng), unit(rng), unit(rng));
    lib::Vector3 b = a + 0.3 * lib::Vector3(unit(rng), unit(rng), unit(rng));
    lib::Vector3 c = a + 0.3 * lib::Vector3(unit(rng), unit(rng), unit(rng));
    if (k % 4 == 0) c = a + (0.5 + 0.5 * unit(rng)) * (b - a) + 1e-3 * lib::Vector3(unit(rng), unit(rng), unit(rng));
    if ((b - a).cross(c - a).norm() < 1e-6) continue;  // the float triangle must have area
    // Half the points above or below the face, the others anywhere around the triangle.
    const lib::Vector3 normal = (b - a).cross(c - a).normalized();
    const double u = 0.5 + 0.5 * unit(rng), v = (1.0 - u) * (0.5 + 0.5 * unit(rng));
    const lib::Vector3 p = k % 2 == 0
                               ? lib::Vector3(a + u * (b - a) + v * (c - a) + 0.2 * unit(rng) * normal)
                               : lib::Vector3((a + b + c) / 3.0 + 0.4 * lib::Vector3(unit(rng), unit(rng), unit(rng)));
    const detail::TriangleF t = detail::TriangleF::from(a, b, c);
    const double ours = std::sqrt(detail::squared_distance_to_triangle(p.cast<float>(), t));
    // The reference on the triangle as stored (float vertices), in double.
    const lib::Vector3 a_f = t.a.cast<double>();
    const double reference = reference_distance(p, a_f, a_f + t.ab.cast<double>(), a_f + t.ac.cast<double>());
    const double error = std::fabs(ours - reference);
    (k % 4 == 0 ? max_sliver_error : max_error) = std::max(k % 4 == 0 ? max_sliver_error : max_error, error);
    const lib::Vector3 q = p - normal.dot(p - a) * normal;
    ++((b - a).cross(q - a).dot(normal) >= 0 && (c - b).cross(q - b).dot(normal) >= 0 &&
               (a - c).cross(q - c).dot(normal) >= 0
           ? in_prism
           : beside);
  }
  // Both the face and the edge and vertex regions were met.
  EXPECT_GT(in_prism, 5000);
  // Float: a micrometre on triangles of 0.3 m edges; thin ones (1 mm across, 1:150) lose more
  // digits in the region tests, still far below the centimetre margin.
  EXPECT_LT(max_error, 1e-6);
  EXPECT_LT(max_sliver_error, 5e-5);
  EXPECT_GT(beside, 5000);
}

// A tree over one mesh posed by X_WO, as set_known_objects builds it.
struct OneMesh {
  detail::KnownMeshTree tree;
  detail::KnownObjectF filter;
  OneMesh(const KnownMesh& mesh, const lib::Isometry3& X_WO) {
    tree.reserve(mesh.triangles.size());
    const std::uint32_t root = tree.add(mesh, X_WO);
    filter = detail::KnownObjectF::mesh(tree, root, kMarginM);
  }
  [[nodiscard]] bool contains(const lib::Vector3& p_W) const { return filter.contains(p_W.cast<float>()); }
};

lib::Isometry3 tilted_pose() {
  return Eigen::Translation3d(0.4, -0.2, 0.3) * Eigen::AngleAxisd(0.7, lib::Vector3(1.0, 2.0, -0.5).normalized());
}

TEST(KnownMeshFilter, SurfacePointsWithinTheMarginAreTheMeshsAndFartherOnesAreNot) {
  // Convex meshes, so a point d out along a face's normal is d from the surface: a tetrahedron
  // and a finely gridded box (a deep tree), both tilted and moved off the origin.
  auto tetrahedron = std::make_shared<KnownMesh>();
  tetrahedron->vertices_O = {{0, 0, 0}, {0.3, 0, 0}, {0, 0.2, 0}, {0, 0, 0.25}};
  tetrahedron->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const lib::Isometry3 X_WO = tilted_pose();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& mesh : {std::shared_ptr<const KnownMesh>(tetrahedron), box_mesh({0.5, 0.3, 0.2}, 16)}) {
    const OneMesh one(*mesh, X_WO);
    int within = 0;
    int beyond = 0;
    for (int k = 0; k < 20000; ++k) {
      const auto& tri = mesh->triangles[static_cast<std::size_t>(rng() % mesh->triangles.size())];
      double u = unit(rng), v = unit(rng);
      if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
      const lib::Vector3& a = mesh->vertices_O[tri[0]];
      const lib::Vector3& b = mesh->vertices_O[tri[1]];
      const lib::Vector3& c = mesh->vertices_O[tri[2]];
      const lib::Vector3 on_O = a + u * (b - a) + v * (c - a);
      const lib::Vector3 out_O = (b - a).cross(c - a).normalized();
      if (k % 2 == 0) {
        // On the surface, or up to 9.5 mm off it either way (inside: still within the margin).
        const double d = 0.0095 * (2.0 * unit(rng) - 1.0) * (k % 4 == 0 ? 0.0 : 1.0);
        EXPECT_TRUE(one.contains(X_WO * (on_O + d * out_O))) << "offset " << d;
        ++within;
      } else {
        const double d = 0.0105 + 0.04 * unit(rng);
        EXPECT_FALSE(one.contains(X_WO * (on_O + d * out_O))) << "offset " << d;
        ++beyond;
      }
    }
    EXPECT_EQ(within, 10000);
    EXPECT_EQ(beyond, 10000);
  }
}

// The exact distance of p_O from the box's surface, and whether it lies inside.
struct BoxDistance {
  double to_surface_m;
  bool inside;
};
BoxDistance box_distance(const lib::Vector3& p_O, const lib::Vector3& half) {
  const lib::Vector3 excess = p_O.cwiseAbs() - half;
  if ((excess.array() <= 0.0).all()) return {-excess.maxCoeff(), true};
  return {excess.cwiseMax(0.0).norm(), false};
}

TEST(KnownMeshFilter, AgreesWithTheBoxFilterExceptInsideTheClosedBox) {
  const lib::Vector3 size(0.3, 0.5, 0.12);
  KnownObject box;
  box.shape = KnownObject::Shape::kBox;
  box.X_WO = tilted_pose();
  box.size_m = size;
  const detail::KnownObjectF box_filter = detail::KnownObjectF::from(box, kMarginM);
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const int grid : {1, 8}) {
    const OneMesh mesh(*box_mesh(size, grid), box.X_WO);
    int near_surface = 0, deep_inside = 0, far_outside = 0;
    for (int k = 0; k < 200000; ++k) {
      // Uniform in the box grown by 3 cm, and half of them within 2 cm of a face.
      lib::Vector3 p_O =
          (0.5 * size + lib::Vector3::Constant(0.03)).cwiseProduct(lib::Vector3(unit(rng), unit(rng), unit(rng)));
      if (k % 2 == 0) {
        const auto axis = static_cast<int>(rng() % 3);
        p_O[axis] = std::copysign(0.5 * size[axis] + 0.02 * unit(rng), unit(rng));
      }
      const BoxDistance d = box_distance(p_O, 0.5 * size);
      if (std::fabs(d.to_surface_m - kMarginM) < 2e-5) continue;  // float rounding at the margin
      const lib::Vector3 p_W = box.X_WO * p_O;
      const bool by_box = box_filter.contains(p_W.cast<float>());
      const bool by_mesh = mesh.contains(p_W);
      if (d.inside && d.to_surface_m > kMarginM) {
        EXPECT_TRUE(by_box);
        EXPECT_FALSE(by_mesh) << "a mesh is a surface: " << d.to_surface_m << " m inside is not its point";
        ++deep_inside;
      } else {
        ASSERT_EQ(by_box, by_mesh) << "grid " << grid << " point " << k << " (O) " << p_O.transpose() << " "
                                   << d.to_surface_m << " m from the surface, inside " << d.inside;
        EXPECT_EQ(by_mesh, d.to_surface_m <= kMarginM);
        ++(by_mesh ? near_surface : far_outside);
      }
    }
    EXPECT_GT(near_surface, 50000);
    EXPECT_GT(deep_inside, 20000);
    EXPECT_GT(far_outside, 20000);
  }
}

TEST(KnownMeshFilter, ATableGivenAsAMeshFiltersWhatItsBoxFilters) {
  const TableScene scene = TableScene::render(0.004);
  auto by_box = std::move(WorldModel::create(cell_config())).value();
  auto by_mesh = std::move(WorldModel::create(cell_config())).value();
  const KnownObject box = scene.table();
  const KnownObject mesh = scene.table_mesh();
  ASSERT_TRUE(by_box->set_known_objects(std::span<const KnownObject>(&box, 1)).ok());
  ASSERT_TRUE(by_mesh->set_known_objects(std::span<const KnownObject>(&mesh, 1)).ok());
  ASSERT_TRUE(by_box->integrate(scene.points_C, scene.X_WC).ok());
  ASSERT_TRUE(by_mesh->integrate(scene.points_C, scene.X_WC).ok());
  // The camera sees the table's top (noise +-2 mm): no point lies deeper in it than the margin,
  // so both filters take the same points.
  const std::uint64_t filtered = by_mesh->last_stats().known_object_filtered;
  EXPECT_GT(filtered, 100000u);
  EXPECT_EQ(filtered, by_box->last_stats().known_object_filtered);
  EXPECT_EQ(occupied_beside_box(*by_mesh), 0u);
  EXPECT_EQ(by_mesh->occupancy({0.465, 0.0, 0.05}), Occupancy::kOccupied);   // the box's front face
  EXPECT_EQ(by_mesh->occupancy({0.465, 0.0, 0.015}), Occupancy::kOccupied);  // its foot's voxel
  EXPECT_EQ(by_mesh->occupancy({0.3, 0.2, 0.05}), Occupancy::kFree);
}

TEST(KnownMeshFilter, ARotatedWallMeshFiltersWhatItsBoxFilters) {
  // The synthetic scene's wall (the plane x = wall_x_W) as a fixture 5 cm thick behind its face:
  // a box mesh of edges (2 half, 0.05, 2 half), yawed 90 deg so that its 0.05 m edge lies along W's x.
  const SyntheticScene scene = SyntheticScene::render(640, 480, 0.004, 3);
  WorldConfig c;
  c.memory_cap_bytes = 256u << 20;
  KnownObject wall_box;
  wall_box.shape = KnownObject::Shape::kBox;
  wall_box.X_WO.translation() = lib::Vector3(scene.wall_x_W + 0.025, 0.0, 0.6);
  wall_box.size_m = lib::Vector3(0.05, 2.0 * scene.wall_half_m, 2.0 * scene.wall_half_m);
  KnownObject wall_mesh;
  wall_mesh.name = "wall";
  wall_mesh.shape = KnownObject::Shape::kMesh;
  wall_mesh.X_WO =
      Eigen::Translation3d(wall_box.X_WO.translation()) * Eigen::AngleAxisd(M_PI / 2, lib::Vector3::UnitZ());
  wall_mesh.mesh = box_mesh(lib::Vector3(2.0 * scene.wall_half_m, 0.05, 2.0 * scene.wall_half_m), 4);
  auto by_box = std::move(WorldModel::create(c)).value();
  auto by_mesh = std::move(WorldModel::create(c)).value();
  ASSERT_TRUE(by_box->set_known_objects(std::span<const KnownObject>(&wall_box, 1)).ok());
  ASSERT_TRUE(by_mesh->set_known_objects(std::span<const KnownObject>(&wall_mesh, 1)).ok());
  ASSERT_TRUE(by_box->integrate(scene.points_C, scene.X_WC).ok());
  ASSERT_TRUE(by_mesh->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_GT(by_mesh->last_stats().known_object_filtered, 50000u);
  EXPECT_EQ(by_mesh->last_stats().known_object_filtered, by_box->last_stats().known_object_filtered);
  const Eigen::AlignedBox3d around_wall(lib::Vector3(scene.wall_x_W - 0.04, -0.8, -0.1),
                                        lib::Vector3(scene.wall_x_W + 0.06, 0.8, 1.4));
  EXPECT_EQ(by_mesh->occupancy_in_box(around_wall).occupied, 0u);
  EXPECT_EQ(by_mesh->occupancy({0.055, 0.0, 0.6}), Occupancy::kOccupied);  // the sphere's front
}

TEST(KnownMeshFilter, TheTriangleCapAndBadMeshesAreRefusedByName) {
  WorldConfig c = cell_config();
  c.max_known_triangles = 20;
  auto model = std::move(WorldModel::create(c)).value();
  const TableScene scene = TableScene::render(0.004);
  std::vector<KnownObject> objects(2, scene.table_mesh());
  objects[1].name = "second table";
  ASSERT_TRUE(model->set_known_objects(std::span<const KnownObject>(objects.data(), 1)).ok());
  const lib::Status over = model->set_known_objects(objects);
  EXPECT_EQ(over.code(), lib::ErrorCode::kCapacityExceeded);
  EXPECT_NE(over.message().find("known object 1 ('second table')"), std::string_view::npos) << over.message();
  EXPECT_NE(over.message().find("max_known_triangles 20"), std::string_view::npos) << over.message();
  // Refused, the first table stays the known object.
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_GT(model->last_stats().known_object_filtered, 100000u);

  // No mesh at all with a cap of 0; primitives still.
  c.max_known_triangles = 0;
  auto primitives_only = std::move(WorldModel::create(c)).value();
  EXPECT_EQ(primitives_only->set_known_objects(std::span<const KnownObject>(objects.data(), 1)).code(),
            lib::ErrorCode::kCapacityExceeded);
  const KnownObject box = scene.table();
  EXPECT_TRUE(primitives_only->set_known_objects(std::span<const KnownObject>(&box, 1)).ok());

  const auto refused = [&](const std::shared_ptr<const KnownMesh>& mesh, const char* cause) {
    KnownObject o = scene.table_mesh();
    o.name = "bracket";
    o.mesh = mesh;
    const lib::Status s = model->set_known_objects(std::span<const KnownObject>(&o, 1));
    EXPECT_EQ(s.code(), lib::ErrorCode::kInvalidArgument) << cause;
    EXPECT_NE(s.message().find("'bracket'"), std::string_view::npos) << s.message();
    EXPECT_NE(s.message().find(cause), std::string_view::npos) << s.message();
  };
  refused(nullptr, "missing");
  refused(std::make_shared<KnownMesh>(), "without triangles");
  auto mesh = std::make_shared<KnownMesh>(*box_mesh({0.1, 0.1, 0.1}));
  mesh->triangles[3][1] = 99;
  refused(mesh, "names vertex 99");
  mesh = std::make_shared<KnownMesh>(*box_mesh({0.1, 0.1, 0.1}));
  mesh->vertices_O[2].y() = std::numeric_limits<double>::quiet_NaN();
  refused(mesh, "vertex 2");
  mesh = std::make_shared<KnownMesh>(*box_mesh({0.1, 0.1, 0.1}));
  mesh->vertices_O[5].x() = 2000.0;
  refused(mesh, "vertex 5");
  mesh = std::make_shared<KnownMesh>();
  mesh->vertices_O = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  mesh->triangles = {{0, 1, 2}};
  refused(mesh, "no triangle of area");

  // The config's range.
  c.max_known_triangles = kMaxKnownTriangles + 1;
  EXPECT_NE(validate(c).message().find("max_known_triangles"), std::string_view::npos);
  auto reader = lib::ConfigReader::from_string("max_known_triangles: 5000000\n", "world.yaml");
  ASSERT_TRUE(reader.ok());
  WorldConfig read;
  const lib::Status out_of_range = read_world_config(*reader, read);
  EXPECT_NE(out_of_range.message().find("max_known_triangles"), std::string_view::npos) << out_of_range.message();
  reader = lib::ConfigReader::from_string("max_known_triangles: 1000\n", "world.yaml");
  ASSERT_TRUE(reader.ok());
  ASSERT_TRUE(read_world_config(*reader, read).ok());
  EXPECT_EQ(read.max_known_triangles, 1000u);
}

TEST(KnownMeshFilter, TheTrianglesStorageIsReservedAndCounted) {
  WorldConfig c = cell_config();
  c.max_known_triangles = 0;
  const std::size_t without = std::move(WorldModel::create(c)).value()->buffer_bytes();
  c.max_known_triangles = 100000;
  const std::size_t with = std::move(WorldModel::create(c)).value()->buffer_bytes();
  EXPECT_EQ(with - without, detail::KnownMeshTree::bytes_for(100000));
  EXPECT_EQ(detail::KnownMeshTree::bytes_for(100000), 100000u * 80u);
  // A cap whose storage passes the memory cap is refused at create().
  c.memory_cap_bytes = 16u << 20;
  c.max_known_triangles = kMaxKnownTriangles;
  EXPECT_EQ(WorldModel::create(c).status().code(), lib::ErrorCode::kCapacityExceeded);
}

TEST(KnownMeshFilter, SettingMeshesAndIntegratingAllocateNothing) {
  const TableScene scene = TableScene::render(0.004);
  auto model = std::move(WorldModel::create(cell_config())).value();
  const std::vector<KnownObject> objects = {scene.table_mesh(), scene.table()};
  {
    lib::AllocationProbe probe(lib::AllocationProbe::Scope::kAllThreads);
    ASSERT_TRUE(model->set_known_objects(objects).ok());
    EXPECT_EQ(probe.allocations(), 0u);
  }
  // Once every voxel is saturated a frame changes no structure: no allocation at all.
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  lib::AllocationProbe probe(lib::AllocationProbe::Scope::kAllThreads);
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_GT(model->last_stats().known_object_filtered, 100000u);
}

}  // namespace
}  // namespace cgrasp::world
