#include "mbm_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cgrasp/lib/config.hpp"

namespace cgrasp::motion::detail {

using lib::ErrorCode;
using lib::make_error;
using lib::Status;

lib::Result<MbmYamlDoc> MbmYamlDoc::parse(std::string_view text, const std::string& source) {
  try {
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node root, lib::load_one_yaml_document(text, source));
    CGRASP_RETURN_IF_ERROR(lib::check_unique_keys(root, source));
    return MbmYamlDoc(source, root);
  } catch (const YAML::ParserException& e) {
    return make_error(ErrorCode::kParseError, "%s:%d:%d: %s", source.c_str(), e.mark.line + 1, e.mark.column + 1,
                      e.msg.c_str());
  } catch (const YAML::Exception& e) {
    return make_error(ErrorCode::kParseError, "%s: %s", source.c_str(), e.what());
  }
}

Status MbmYamlDoc::error(const YAML::Node& at, const std::string& key, std::string_view reason, ErrorCode code) const {
  const YAML::Mark mark = at.Mark();
  if (mark.line >= 0) {
    return make_error(code, "%s:%d:%d: key '%s': %.*s", file_.c_str(), mark.line + 1, mark.column + 1, key.c_str(),
                      static_cast<int>(reason.size()), reason.data());
  }
  return make_error(code, "%s: key '%s': %.*s", file_.c_str(), key.c_str(), static_cast<int>(reason.size()),
                    reason.data());
}

std::string MbmYamlDoc::join(const std::string& path, std::string_view key) {
  std::string out = path;
  if (!out.empty()) out += '.';
  out += key;
  return out;
}

// Appended piece by piece: GCC 12 (aarch64, -O3) flags "[" + to_string(index) with -Wrestrict.
std::string MbmYamlDoc::at(std::string path, std::size_t index) {
  path += '[';
  path += std::to_string(index);
  path += ']';
  return path;
}

Status MbmYamlDoc::known_keys(const YAML::Node& map, const std::string& path,
                              std::initializer_list<std::string_view> known) const {
  if (!map.IsMap()) return error(map, path.empty() ? "(top level)" : path, "expected a map");
  for (const auto& entry : map) {
    const std::string& key = entry.first.Scalar();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string names;
    for (const std::string_view k : known) {
      if (!names.empty()) names += ", ";
      names += k;
    }
    return error(entry.first, join(path, key), "unknown key (known here: " + names + ")");
  }
  return Status::ok_status();
}

lib::Result<YAML::Node> MbmYamlDoc::child(const YAML::Node& map, const std::string& path, std::string_view key) const {
  if (!map.IsMap()) return error(map, path.empty() ? "(top level)" : path, "expected a map");
  YAML::Node c = map[std::string(key)];
  if (!c.IsDefined() || c.IsNull()) return error(map, join(path, key), "required key is missing");
  return c;
}

lib::Result<std::string> MbmYamlDoc::text(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) return error(node, path, "expected a string");
  return node.Scalar();
}

lib::Result<std::vector<std::string>> MbmYamlDoc::texts(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence() || node.size() == 0) return error(node, path, "expected a non-empty list of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    CGRASP_ASSIGN_OR_RETURN(std::string name, text(node[i], at(path, i)));
    out.push_back(std::move(name));
  }
  return out;
}

lib::Result<double> MbmYamlDoc::number(const YAML::Node& node, const std::string& path, double lo, double hi) const {
  if (!node.IsScalar()) return error(node, path, "expected a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    return error(node, path, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) return error(node, path, "not a finite number");
  if (v < lo || v > hi) {
    char range[96];
    std::snprintf(range, sizeof range, " is outside [%g, %g]", lo, hi);
    return error(node, path, node.Scalar() + range);
  }
  return v;
}

lib::Result<std::vector<double>> MbmYamlDoc::numbers(const YAML::Node& node, const std::string& path, std::size_t count,
                                                     double lo, double hi) const {
  if (!node.IsSequence()) return error(node, path, "expected a list of numbers");
  if (count != 0 && node.size() != count) {
    return error(node, path, "expected " + std::to_string(count) + " numbers, got " + std::to_string(node.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    CGRASP_ASSIGN_OR_RETURN(const double v, number(node[i], at(path, i), lo, hi));
    out.push_back(v);
  }
  return out;
}

lib::Result<lib::Vector3> MbmYamlDoc::vector3(const YAML::Node& node, const std::string& path, double lo,
                                              double hi) const {
  CGRASP_ASSIGN_OR_RETURN(const std::vector<double> v, numbers(node, path, 3, lo, hi));
  return lib::Vector3(v[0], v[1], v[2]);
}

lib::Result<std::vector<double>> MbmYamlDoc::vector_of(const YAML::Node& node, const std::string& path,
                                                       std::initializer_list<const char*> names) const {
  if (node.IsSequence()) return numbers(node, path, names.size());
  std::vector<double> out;
  for (const char* n : names) {
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node c, child(node, path, n));
    CGRASP_ASSIGN_OR_RETURN(const double v, number(c, join(path, n)));
    out.push_back(v);
  }
  return out;
}

lib::Result<lib::Isometry3> MbmYamlDoc::pose(const YAML::Node& map, const std::string& path,
                                             double quaternion_norm_tolerance) const {
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node p, child(map, path, "position"));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node o, child(map, path, "orientation"));
  const std::string position_path = join(path, "position");
  CGRASP_ASSIGN_OR_RETURN(const std::vector<double> xyz, vector_of(p, position_path, {"x", "y", "z"}));
  for (const double v : xyz) {
    if (std::abs(v) > kMaxScenePositionM) return error(p, position_path, "beyond 1000 m of the origin");
  }
  const std::string orientation_path = join(path, "orientation");
  CGRASP_ASSIGN_OR_RETURN(const std::vector<double> q, vector_of(o, orientation_path, {"x", "y", "z", "w"}));
  auto X = lib::pose_from_position_quaternion(lib::Vector3(xyz[0], xyz[1], xyz[2]), q[0], q[1], q[2], q[3],
                                              quaternion_norm_tolerance);
  if (!X.ok()) return error(o, orientation_path, X.status().message());
  return *X;
}

lib::Result<MbmSolidPrimitive> read_solid_primitive(const MbmYamlDoc& doc, const YAML::Node& primitive,
                                                    const std::string& path) {
  MbmSolidPrimitive out;
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node type_node, doc.child(primitive, path, "type"));
  CGRASP_ASSIGN_OR_RETURN(const std::string type, doc.text(type_node, path + ".type"));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node dims_node, doc.child(primitive, path, "dimensions"));
  std::size_t n = 0;
  if (type == "box") {
    out.shape = PrimitiveShape::kBox;
    n = 3;
  } else if (type == "cylinder") {
    out.shape = PrimitiveShape::kCylinder;
    n = 2;
  } else if (type == "sphere") {
    out.shape = PrimitiveShape::kSphere;
    n = 1;
  } else {
    return doc.error(type_node, path + ".type", "unknown primitive '" + type + "' (box, cylinder, sphere)");
  }
  const std::string dims_path = path + ".dimensions";
  CGRASP_ASSIGN_OR_RETURN(const std::vector<double> dims, doc.numbers(dims_node, dims_path, n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!(dims[i] > 0.0 && dims[i] <= kMaxPrimitiveSizeM)) {
      return doc.error(dims_node[i], MbmYamlDoc::at(dims_path, i), dims_node[i].Scalar() + " m is outside (0, 100] m");
    }
    out.size_m[static_cast<int>(i)] = dims[i];
  }
  return out;
}

}  // namespace cgrasp::motion::detail
