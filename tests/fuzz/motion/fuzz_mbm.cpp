// libFuzzer target for the MotionBenchMaker reader: any text is read as a scene and as a
// request (the readers the file paths also use); an accepted scene's primitives and meshes are
// sampled into surface points as a planning scene samples them. Accepted or refused with a Status,
// never a crash, hang or undefined behaviour; an accepted request's joints are finite.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "cgrasp/motion/mbm_problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgrasp::motion;
  const std::string_view yaml(reinterpret_cast<const char*>(data), size);
  if (auto scene = parse_mbm_scene(yaml, "scene0001.yaml"); scene.ok()) {
    std::vector<Eigen::Vector3f> points_W;
    // A small cap keeps each run fast; the bound is computed before anything is sampled.
    (void)sample_primitive_surfaces(*scene, 0.01, points_W, std::size_t{1} << 16);
  }
  if (auto request = parse_mbm_request(yaml, "request0001.yaml"); request.ok()) {
    if (!request->start_rad.allFinite() || !request->goal_rad.allFinite()) __builtin_trap();
  }
  return 0;
}
