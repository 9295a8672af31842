// libFuzzer target for the YAML config boundary: the input is parsed by ConfigReader and read
// with every kind of accessor (numbers with ranges, lists, vectors, sections, lists of maps),
// then handed to each real loader (world, grasp, gripper, robot description and its models,
// pick cell) as its file's text. Any input must be accepted or refused with a Status, never
// crash, throw, hang or hit undefined behaviour; an accepted value lies within its range.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/grasp/gripper_description.hpp"
#include "cgrasp/lib/config.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/pipeline/sim_cell_config.hpp"
#include "cgrasp/world/world_config.hpp"
#include "robot_yaml.hpp"

namespace {

using cgrasp::lib::ConfigReader;

// Every accessor on keys a mutation can reach; a value read within a range must lie in it.
void read_generic(ConfigReader& r) {
  double real = 0.5;
  std::int64_t integer = 0;
  std::uint64_t count = 1;
  int small = 1;
  std::uint32_t id = 0;
  float f = 0.0f;
  bool flag = false;
  std::string text;
  std::vector<double> reals;
  std::vector<std::string> names;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::array<double, 6> q{};
  r.optional_in("real", real, -1.0, 1.0)
      .optional_in("integer", integer, std::int64_t{-1000}, std::int64_t{1000})
      .optional_in("count", count, std::uint64_t{1}, std::uint64_t{1} << 22)
      .optional_in("small", small, 1, 2)
      .optional("id", id)
      .optional("f", f)
      .optional("flag", flag)
      .optional("text", text)
      .optional_in("reals", reals, -10.0, 10.0)
      .optional("names", names)
      .optional_in("xyz", xyz, -100.0, 100.0)
      .optional_in("q", q, -6.3, 6.3)
      .section(
          "section", [&](ConfigReader& s) { s.optional_in("real", real, 0.0, 1.0).optional("text", text); }, false)
      .list(
          "items",
          [&](ConfigReader& s, std::size_t) { s.required_in("count", count, std::uint64_t{1}, std::uint64_t{8}); },
          false);
  if (r.finish().ok()) {
    if (!(real >= -1.0 && real <= 1.0) || count < 1 || count > (std::uint64_t{1} << 22) || small < 1 || small > 2) {
      __builtin_trap();
    }
    for (double v : reals) {
      if (!(v >= -10.0 && v <= 10.0)) __builtin_trap();
    }
    if (!(xyz.array().abs() <= 100.0).all()) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgrasp;
  const std::string_view yaml(reinterpret_cast<const char*>(data), size);
  if (auto r = ConfigReader::from_string(yaml, "fuzz.yaml"); r.ok()) read_generic(*r);
  if (auto r = ConfigReader::from_string(yaml, "world.yaml"); r.ok()) {
    world::WorldConfig c;
    if (world::read_world_config(*r, c).ok() && !world::validate(c).ok()) __builtin_trap();
  }
  if (auto g = grasp::parse_gripper(yaml, "gripper.yaml"); g.ok() && !grasp::validate(*g).ok()) __builtin_trap();
  if (auto c = grasp::parse_grasp_config(yaml, "grasp.yaml", CGRASP_GRASP_CONFIG_DIR);
      c.ok() && !grasp::validate(*c).ok()) {
    __builtin_trap();
  }
  if (auto r = ConfigReader::from_string(yaml, "robot.yaml"); r.ok()) {
    if (auto y = motion::detail::read_robot_yaml(*r); y.ok()) {
      (void)motion::RobotModel::create(y->robot);
      (void)motion::CollisionModel::create(y->bodies, y->min_link_gap, y->allowed_pairs, y->padding_m);
    }
  }
  (void)pipeline::parse_sim_cell_config(yaml, "cell.yaml", "/nonexistent");
  return 0;
}
