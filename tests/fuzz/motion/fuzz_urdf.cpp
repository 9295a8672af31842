// libFuzzer target for the URDF reader: any text is read as a URDF chain from base_link to
// tool0 (the reader the file path also uses); an accepted chain gives its UR description and
// a robot model from it, and forward kinematics at zero. Every step accepts or refuses with a
// Status, never a crash, hang or undefined behaviour; accepted joint limits are valid.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cgrasp/lib/joint_limits.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/motion/urdf_robot.hpp"

// liburdfdom (Debian 12, 3.0) builds the link tree before it looks for the root; when a loop
// of links leaves two roots it returns no model and the loop's links, which own each other,
// leak inside parseURDF. Nothing outside the library can free them. A model it returns is
// freed by UrdfChain::parse (loops included): tests/motion/kinematics_test under the ASan
// preset checks that without this suppression.
extern "C" const char* __lsan_default_suppressions() { return "leak:urdf::parseURDF\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgrasp::motion;
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  auto chain = UrdfChain::parse(xml, "fuzz.urdf", "base_link", "tool0");
  if (!chain.ok()) return 0;
  if (!cgrasp::lib::validate(chain->limits()).ok()) __builtin_trap();
  volatile double sink = chain->forward_kinematics(JointVector::Zero()).translation().sum();
  (void)sink;
  auto description = chain->to_ur_description();
  if (description.ok()) (void)RobotModel::create(*description);
  return 0;
}
