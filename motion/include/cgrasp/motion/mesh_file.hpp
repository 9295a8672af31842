// Triangle meshes from files, for collision objects (collision_object.hpp): STL, binary and
// ASCII, and Wavefront OBJ.
//
// STL: binary when the size is 84 + 50 n bytes for the n triangles its header counts, else
// ASCII when the text starts with "solid": facets of "facet normal nx ny nz / outer loop /
// vertex x y z (three) / endloop / endfacet" inside "solid ... endsolid" (several solids
// allowed); the normals are read and not used. Each facet gives three vertices of its own.
// OBJ: "v x y z" (a w or an r g b colour after them allowed and not used) and "f" with three or
// more vertex references (i, i/t, i//n, i/t/n; a negative i counts back from the last vertex
// read), a face of k > 3 vertices fanned into k - 2 triangles (v1 vi vi+1); vt, vn, vp, g, o,
// s, usemtl, mtllib, l and p lines and # comments are skipped; any other statement is refused.
// A face may only name vertices read before it.
//
// Limits: files at most kMaxMeshFileBytes; at most kMaxMeshVertices vertices and
// kMaxMeshTriangles triangles; coordinates finite. Every refusal names the source and where:
// "part.obj:12: face vertex 0 (OBJ counts from 1)", "part.stl: byte 184: vertex coordinate is
// not finite". Degenerate triangles are kept (CollisionObject::validate() refuses a mesh of
// nothing else). Units: the file's, times scale (e.g. 0.001 for millimetres). Init time
// (allocates).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_object.hpp"

namespace cgrasp::motion {

// A binary STL of kMaxMeshTriangles is 50 MiB; an OBJ with as many faces about twice that.
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{128} << 20;
inline constexpr double kMaxMeshScale = 1000.0;

// By the extension (.stl or .obj, any case); vertices times scale, in (0, kMaxMeshScale].
// kNotFound, kIoError, kCapacityExceeded (file size, counts) as lib::read_input_file and the
// parsers; kInvalidArgument for another extension or a bad scale, or a scaled coordinate
// beyond kMaxObjectPositionM; kParseError for a malformed file.
[[nodiscard]] lib::Result<TriangleMesh> load_mesh_file(const std::filesystem::path& file, double scale = 1.0);
// The same from a file's bytes; source_name stands in for the file in messages.
[[nodiscard]] lib::Result<TriangleMesh> parse_stl(std::string_view bytes, std::string_view source_name);
[[nodiscard]] lib::Result<TriangleMesh> parse_obj(std::string_view text, std::string_view source_name);

}  // namespace cgrasp::motion
