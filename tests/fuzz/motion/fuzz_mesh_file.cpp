// libFuzzer target for the mesh readers (mesh_file.hpp): any bytes are read as STL and as OBJ;
// a mesh read is validated as a collision object and, when valid, built into the checkers'
// triangle tree and queried with a capsule and a box through it. Accepted or refused with a
// Status, never a crash, hang or undefined behaviour; a valid mesh's indices are in range.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/motion/mesh_file.hpp"
#include "mesh_tree.hpp"

namespace {

void exercise(const cgrasp::lib::Result<cgrasp::motion::TriangleMesh>& read) {
  using namespace cgrasp::motion;
  if (!read.ok()) return;
  auto mesh = std::make_shared<const TriangleMesh>(*read);
  const CollisionObject object = CollisionObject::triangle_mesh("fuzz", cgrasp::lib::Isometry3::Identity(), mesh);
  if (!object.validate().ok()) return;
  for (const auto& t : mesh->triangles) {
    for (std::uint32_t i : t) {
      if (i >= mesh->vertices_O.size()) __builtin_trap();
    }
  }
  const detail::MeshTree tree = detail::MeshTree::build(*mesh);
  const Eigen::AlignedBox3d box = mesh->bounds_O();
  const cgrasp::lib::Vector3 c = box.center();
  // Rounding allowance for coordinates up to 1000 m.
  const double slack = 1e-9 * (1.0 + c.norm() + box.sizes().norm());
  // The box of the vertices holds every triangle; the ball about its centre reaching its
  // corners holds every vertex.
  const cgrasp::lib::Vector3 half = 0.5 * box.sizes().array() + slack;
  if (!tree.obb_overlap({c, cgrasp::lib::Matrix3::Identity(), half})) __builtin_trap();
  if (!tree.capsule_overlap({c, c, 0.5 * box.sizes().norm() + slack})) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  exercise(cgrasp::motion::parse_stl(bytes, "fuzz.stl"));
  exercise(cgrasp::motion::parse_obj(bytes, "fuzz.obj"));
  return 0;
}
