// Internal: one MotionBenchMaker YAML file as motion_bench's two readers take it (mbm_problem.cpp:
// a family's scenes and requests; mbm_generator.cpp: MBM's generator configs). Every error says
// where it is: "file:line:col: key 'a.b[2]': reason" (kParseError unless the caller says).
// MoveIt's messages (geometry_msgs/Pose, shape_msgs/SolidPrimitive) are read here once.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/mbm_problem.hpp"

namespace cgrasp::motion::detail {

class MbmYamlDoc {
 public:
  MbmYamlDoc(std::string file, const YAML::Node& root) : file_(std::move(file)), root_(root) {}

  // text as one YAML document with unique keys; kParseError naming source and the place.
  static lib::Result<MbmYamlDoc> parse(std::string_view text, const std::string& source);

  [[nodiscard]] const YAML::Node& root() const { return root_; }
  [[nodiscard]] const std::string& file() const { return file_; }

  [[nodiscard]] lib::Status error(const YAML::Node& at, const std::string& key, std::string_view reason,
                                  lib::ErrorCode code = lib::ErrorCode::kParseError) const;

  // "path.key", or key at the top level; "path[index]".
  [[nodiscard]] static std::string join(const std::string& path, std::string_view key);
  [[nodiscard]] static std::string at(std::string path, std::size_t index);

  // Every key of map is one of known (map must be a map).
  [[nodiscard]] lib::Status known_keys(const YAML::Node& map, const std::string& path,
                                       std::initializer_list<std::string_view> known) const;
  // map[key] when it is defined and not null.
  [[nodiscard]] lib::Result<YAML::Node> child(const YAML::Node& map, const std::string& path,
                                              std::string_view key) const;
  [[nodiscard]] lib::Result<std::string> text(const YAML::Node& node, const std::string& path) const;
  // A non-empty list of strings.
  [[nodiscard]] lib::Result<std::vector<std::string>> texts(const YAML::Node& node, const std::string& path) const;
  // A finite number in [lo, hi].
  [[nodiscard]] lib::Result<double> number(const YAML::Node& node, const std::string& path,
                                           double lo = -std::numeric_limits<double>::max(),
                                           double hi = std::numeric_limits<double>::max()) const;
  // A list of count numbers (any length for count 0), each as number() reads it.
  [[nodiscard]] lib::Result<std::vector<double>> numbers(const YAML::Node& node, const std::string& path,
                                                         std::size_t count,
                                                         double lo = -std::numeric_limits<double>::max(),
                                                         double hi = std::numeric_limits<double>::max()) const;
  [[nodiscard]] lib::Result<lib::Vector3> vector3(const YAML::Node& node, const std::string& path, double lo,
                                                  double hi) const;
  // geometry_msgs/Pose: position [x, y, z] within kMaxScenePositionM of the origin and
  // orientation [x, y, z, w] (lists, or maps of those keys), a quaternion whose norm is within
  // quaternion_norm_tolerance of 1, then normalised. Other keys of map are the caller's to check.
  [[nodiscard]] lib::Result<lib::Isometry3> pose(const YAML::Node& map, const std::string& path,
                                                 double quaternion_norm_tolerance) const;

 private:
  [[nodiscard]] lib::Result<std::vector<double>> vector_of(const YAML::Node& node, const std::string& path,
                                                           std::initializer_list<const char*> names) const;

  std::string file_;
  YAML::Node root_;
};

// yaml-cpp throws where a lookup meets a node of another kind than it expects; such a file is
// malformed, and the throw becomes its parse error.
template <typename Read>
auto guarded(const MbmYamlDoc& doc, Read read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    return lib::make_error(lib::ErrorCode::kParseError, "%s:%d:%d: %s", doc.file().c_str(), e.mark.line + 1,
                           e.mark.column + 1, e.msg.c_str());
  }
}

// shape_msgs/SolidPrimitive: its type (box, cylinder, sphere) and its 3, 2 or 1 dimensions,
// each in (0, kMaxPrimitiveSizeM], as ScenePrimitive::size_m holds them (box x y z; cylinder
// height radius 0; sphere radius 0 0).
struct MbmSolidPrimitive {
  PrimitiveShape shape = PrimitiveShape::kBox;
  lib::Vector3 size_m = lib::Vector3::Zero();
};
[[nodiscard]] lib::Result<MbmSolidPrimitive> read_solid_primitive(const MbmYamlDoc& doc, const YAML::Node& primitive,
                                                                  const std::string& path);

}  // namespace cgrasp::motion::detail
