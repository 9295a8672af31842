// Mesh files (mesh_file.hpp): binary and ASCII STL and OBJ read to the same cube; OBJ's fans,
// negative indices and v/vt/vn forms; every malformed input refused with the file, the line
// or byte and the cause; size, count and scale limits.
#include "cgrasp/motion/mesh_file.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace cgrasp::motion {
namespace {

namespace fs = std::filesystem;

fs::path write_temp(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::temp_directory_path() / "cgrasp_mesh_file_test";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file, std::ios::binary) << bytes;
  return file;
}

// One facet (0,0,0) (1,0,0) (0,1,0) as binary STL, with a header that begins with "solid"
// (as some exporters write it).
std::string binary_stl(const std::array<float, 9>& v, std::uint32_t count = 1) {
  std::string out(80, ' ');
  std::memcpy(out.data(), "solid exported", 14);
  out.append(reinterpret_cast<const char*>(&count), 4);
  for (std::uint32_t t = 0; t < count; ++t) {
    const std::array<float, 3> normal = {0, 0, 1};
    out.append(reinterpret_cast<const char*>(normal.data()), 12);
    out.append(reinterpret_cast<const char*>(v.data()), 36);
    out.append(2, '\0');
  }
  return out;
}

const char* kAsciiStl =
    "solid tri\n"
    "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 +1 0\n"
    "    endloop\n  endfacet\n"
    "endsolid tri\n";

TEST(MeshFile, BinaryAndAsciiStlGiveTheSameTriangle) {
  auto binary = parse_stl(binary_stl({0, 0, 0, 1, 0, 0, 0, 1, 0}), "tri.stl");
  ASSERT_TRUE(binary.ok()) << binary.status().message();
  auto ascii = parse_stl(kAsciiStl, "tri.stl");
  ASSERT_TRUE(ascii.ok()) << ascii.status().message();
  ASSERT_EQ(binary->triangles.size(), 1u);
  ASSERT_EQ(ascii->triangles.size(), 1u);
  ASSERT_EQ(ascii->vertices_O.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(binary->vertices_O[i], ascii->vertices_O[i]);
  EXPECT_EQ(ascii->vertices_O[2], lib::Vector3(0, 1, 0));
  // Two solids in one file.
  auto two = parse_stl(std::string(kAsciiStl) + kAsciiStl, "two.stl");
  ASSERT_TRUE(two.ok()) << two.status().message();
  EXPECT_EQ(two->triangles.size(), 2u);
}

TEST(MeshFile, ObjFansPolygonsAndTakesNegativeAndSlashedIndices) {
  const char* obj =
      "# a unit square and a triangle\n"
      "mtllib parts.mtl\no square\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\n"
      "vt 0 0\nvn 0 0 1\ns off\nusemtl grey\n"
      "f 1/1/1 2/1/1 3//1 4\n"
      "v 0 0 1 0.5 0.5 0.5\n"
      "f -1 -4 -3   # the last vertex, the second and the third\n";
  auto mesh = parse_obj(obj, "square.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  ASSERT_EQ(mesh->vertices_O.size(), 5u);
  ASSERT_EQ(mesh->triangles.size(), 3u);
  EXPECT_EQ(mesh->triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(mesh->triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(mesh->triangles[2], (std::array<std::uint32_t, 3>{4, 1, 2}));
}

// The message of a refused parse.
std::string refusal(const lib::Result<TriangleMesh>& r) {
  EXPECT_FALSE(r.ok());
  return r.ok() ? std::string() : std::string(r.status().message());
}

TEST(MeshFile, MalformedObjNamesFileLineAndCause) {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"v 0 0 0\nv 1 0\n", "bad.obj:2: 'v' takes x y z"},
      {"v 0 0 nan\n", "bad.obj:1: vertex coordinate 'nan' is not a finite number"},
      {"v 0 0 1e999\n", "is not a finite number"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "bad.obj:4: a face needs three or more vertices"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "bad.obj:4: face vertex 0 (OBJ counts from 1)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "bad.obj:4: face vertex 4 names no vertex read so far (3)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "face vertex -4 names no vertex"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n", "bad.obj:4: face vertex 'x/1' is not an index"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.5\n", "face vertex '3.5' is not an index"},
      {"v 0 0 0\ncurv 0 1 1 2\n", "bad.obj:2: unsupported statement 'curv'"},
      {"v 0 0 0 \\\n 1\n", "bad.obj:1: vertex coordinate '\\' is not a finite number"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(parse_obj(c.text, "bad.obj"));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.text << " -> " << message;
  }
}

TEST(MeshFile, MalformedStlNamesFileLineOrByteAndCause) {
  const std::string facet = "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 endloop endfacet\n";
  const struct {
    std::string bytes;
    const char* expected;
  } cases[] = {
      {"", "bad.stl: byte 0: neither ASCII STL"},
      {"hello", "bad.stl: byte 0: neither ASCII STL"},
      {"solid x\n" + facet, "bad.stl:3: expected 'facet' or 'endsolid', got the end of the file"},
      {"solid x\nfacet normal 0 0\nouter loop\n", "bad.stl:3: facet normal: expected a finite number"},
      {"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
       "bad.stl:6: expected 'vertex' (a facet has three)"},
      {"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 inf\n",
       "bad.stl:6: vertex: expected a finite number"},
      {"solid x\n" + facet + "endsolid x\ntrailing\n", "bad.stl:4: expected 'solid' or the end after 'endsolid'"},
      {"solid x\nfacet outer loop\n", "bad.stl:2: expected 'normal' after 'facet'"},
      {binary_stl({0, 0, 0, 1, 0, 0, 0, 1, 0}, 2).substr(0, 84 + 60), "bad.stl: byte 80: binary STL header counts 2"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(parse_stl(c.bytes, "bad.stl"));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.bytes.substr(0, 40) << " -> " << message;
  }
  // A binary vertex that is not finite, by its byte.
  const std::string nan = binary_stl({0, 0, 0, 1, 0, std::numeric_limits<float>::quiet_NaN(), 0, 1, 0});
  EXPECT_NE(refusal(parse_stl(nan, "nan.stl")).find("nan.stl: byte 116: vertex coordinate is not finite"),
            std::string::npos);
  // A header counting more triangles than a mesh holds.
  std::string huge(84, '\0');
  const std::uint32_t count = static_cast<std::uint32_t>(kMaxMeshTriangles + 1);
  std::memcpy(huge.data() + 80, &count, 4);
  huge.resize(84 + std::size_t{50} * count);
  const auto too_many = parse_stl(huge, "huge.stl");
  EXPECT_EQ(too_many.status().code(), lib::ErrorCode::kCapacityExceeded);
}

TEST(MeshFile, LoadsByExtensionWithScaleAndChecksLimits) {
  const fs::path stl = write_temp("Tri.STL", kAsciiStl);
  auto scaled = load_mesh_file(stl, 0.001);
  ASSERT_TRUE(scaled.ok()) << scaled.status().message();
  EXPECT_EQ(scaled->vertices_O[1], lib::Vector3(0.001, 0, 0));
  const fs::path obj = write_temp("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  auto read = load_mesh_file(obj);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->triangles.size(), 1u);
  EXPECT_EQ(load_mesh_file(obj, 0.0).status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(load_mesh_file(obj, std::numeric_limits<double>::quiet_NaN()).status().code(),
            lib::ErrorCode::kInvalidArgument);
  const auto far = load_mesh_file(write_temp("far.obj", "v 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n"), 600.0);
  EXPECT_NE(refusal(far).find("vertex 1 scaled by 600 lies beyond 1000 m"), std::string::npos);
  const auto other = load_mesh_file(write_temp("part.ply", "ply\n"));
  EXPECT_NE(refusal(other).find("not a mesh file (.stl or .obj)"), std::string::npos);
  EXPECT_EQ(load_mesh_file("/nonexistent/part.stl").status().code(), lib::ErrorCode::kNotFound);
  EXPECT_EQ(load_mesh_file("/dev/zero.stl").status().code(), lib::ErrorCode::kNotFound);
  // Larger than the cap: refused before it is read.
  const fs::path big = fs::temp_directory_path() / "cgrasp_mesh_file_test" / "big.stl";
  { std::ofstream(big, std::ios::binary).put('s'); }
  fs::resize_file(big, kMaxMeshFileBytes + 1);
  EXPECT_EQ(load_mesh_file(big).status().code(), lib::ErrorCode::kCapacityExceeded);
  fs::remove(big);
}

}  // namespace
}  // namespace cgrasp::motion
