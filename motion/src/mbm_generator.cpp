#include "cgrasp/motion/mbm_generator.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <utility>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/input_file.hpp"
#include "cgrasp/motion/mbm_benchmark.hpp"
#include "mbm_yaml.hpp"

namespace cgrasp::motion {
namespace {

using detail::guarded;
using detail::MbmSolidPrimitive;
using detail::MbmYamlDoc;
using detail::read_solid_primitive;

using lib::ErrorCode;
using lib::make_error;
using lib::Status;
namespace fs = std::filesystem;

constexpr std::string_view kPackagePrefix = "package://motion_bench_maker/configs/";
constexpr double kPi = std::numbers::pi;
// MBM's configs write quaternions with three digits ([0, 0.707, 0, 0.707] has norm 0.99985).
constexpr double kQuaternionNormTolerance = 1e-3;

lib::Result<MbmYamlDoc> load_doc(const fs::path& file) {
  CGRASP_ASSIGN_OR_RETURN(const std::string text,
                          lib::read_input_file(file, lib::kMaxYamlBytes, "MotionBenchMaker config"));
  return MbmYamlDoc::parse(text, file.string());
}

// A file a config names: package://motion_bench_maker/configs/<p> and relative <p> are
// config_dir/<p>; other packages are refused.
lib::Result<fs::path> resolve(const MbmYamlDoc& doc, const YAML::Node& node, const std::string& key,
                              const fs::path& config_dir) {
  CGRASP_ASSIGN_OR_RETURN(const std::string reference, doc.text(node, key));
  if (reference.starts_with(kPackagePrefix)) return config_dir / reference.substr(kPackagePrefix.size());
  if (reference.find("://") != std::string::npos) {
    return doc.error(node, key,
                     "only package://motion_bench_maker/configs/ paths are mapped (to the config directory), not '" +
                         reference + "'");
  }
  const fs::path path(reference);
  return path.is_absolute() ? path : config_dir / path;
}

// The header frame of a scene object in W.
lib::Result<lib::Isometry3> header_frame(const MbmYamlDoc& doc, const YAML::Node& object, const std::string& path,
                                         const lib::Isometry3& X_WB) {
  const YAML::Node header = object["header"];
  if (!header.IsDefined() || header.IsNull()) return lib::Isometry3::Identity();
  CGRASP_RETURN_IF_ERROR(doc.known_keys(header, path + ".header", {"frame_id"}));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node frame_node, doc.child(header, path + ".header", "frame_id"));
  CGRASP_ASSIGN_OR_RETURN(const std::string frame, doc.text(frame_node, path + ".header.frame_id"));
  if (frame == "base_link") return X_WB;
  if (frame == "world") return lib::Isometry3::Identity();
  return doc.error(frame_node, path + ".header.frame_id", "unknown frame '" + frame + "' (base_link, world)");
}

lib::Result<std::vector<MbmObject>> read_scene(const MbmYamlDoc& doc, const lib::Isometry3& X_WB) {
  const YAML::Node& root = doc.root();
  CGRASP_RETURN_IF_ERROR(doc.known_keys(root, "", {"world"}));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node world, doc.child(root, "", "world"));
  CGRASP_RETURN_IF_ERROR(doc.known_keys(world, "world", {"collision_objects"}));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node objects, doc.child(world, "world", "collision_objects"));
  const std::string list_path = "world.collision_objects";
  if (!objects.IsSequence() || objects.size() == 0 || objects.size() > kMaxMbmObjects) {
    return doc.error(objects, list_path, "expected a list of 1.." + std::to_string(kMaxMbmObjects) + " objects");
  }
  std::vector<MbmObject> out;
  std::set<std::string, std::less<>> ids;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node obj = objects[i];
    const std::string path = MbmYamlDoc::at(list_path, i);
    if (obj.IsMap() && obj["meshes"].IsDefined()) {
      return doc.error(obj["meshes"], path + ".meshes", "meshes are not supported (primitives only)",
                       ErrorCode::kInvalidArgument);
    }
    CGRASP_RETURN_IF_ERROR(doc.known_keys(obj, path, {"header", "id", "pose", "primitives", "primitive_poses"}));
    MbmObject o;
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node id, doc.child(obj, path, "id"));
    CGRASP_ASSIGN_OR_RETURN(o.id, doc.text(id, path + ".id"));
    if (o.id.empty() || o.id == "World") return doc.error(id, path + ".id", "an object needs a name other than World");
    if (!ids.insert(o.id).second) return doc.error(id, path + ".id", "object '" + o.id + "' given twice");
    CGRASP_ASSIGN_OR_RETURN(const lib::Isometry3 X_WF, header_frame(doc, obj, path, X_WB));
    lib::Isometry3 X_FO = lib::Isometry3::Identity();
    if (obj["pose"].IsDefined()) {
      CGRASP_RETURN_IF_ERROR(doc.known_keys(obj["pose"], path + ".pose", {"position", "orientation"}));
      CGRASP_ASSIGN_OR_RETURN(X_FO, doc.pose(obj["pose"], path + ".pose", kQuaternionNormTolerance));
    }
    o.X_WO = X_WF * X_FO;
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node prims, doc.child(obj, path, "primitives"));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node poses, doc.child(obj, path, "primitive_poses"));
    if (!prims.IsSequence() || prims.size() == 0 || prims.size() > kMaxMbmPrimitivesPerObject || !poses.IsSequence() ||
        poses.size() != prims.size()) {
      return doc.error(obj, path,
                       "primitives and primitive_poses must be lists of the same length, 1.." +
                           std::to_string(kMaxMbmPrimitivesPerObject));
    }
    for (std::size_t j = 0; j < prims.size(); ++j) {
      const std::string prim_path = MbmYamlDoc::at(path + ".primitives", j);
      const std::string pose_path = MbmYamlDoc::at(path + ".primitive_poses", j);
      CGRASP_RETURN_IF_ERROR(doc.known_keys(prims[j], prim_path, {"type", "dimensions"}));
      CGRASP_RETURN_IF_ERROR(doc.known_keys(poses[j], pose_path, {"position", "orientation"}));
      CGRASP_ASSIGN_OR_RETURN(const MbmSolidPrimitive solid, read_solid_primitive(doc, prims[j], prim_path));
      MbmObjectPrimitive p;
      p.shape = solid.shape;
      p.size_m = solid.size_m;
      CGRASP_ASSIGN_OR_RETURN(p.X_OP, doc.pose(poses[j], pose_path, kQuaternionNormTolerance));
      o.primitives.push_back(p);
    }
    out.push_back(std::move(o));
  }
  return out;
}

lib::Result<std::vector<MbmVariation>> read_variations(const MbmYamlDoc& doc, const std::vector<MbmObject>& objects) {
  const YAML::Node& root = doc.root();
  if (!root.IsSequence()) return doc.error(root, "(top level)", "expected a list of variations");
  std::vector<MbmVariation> out;
  bool world_seen = false;
  for (std::size_t i = 0; i < root.size(); ++i) {
    const std::string path = MbmYamlDoc::at("", i);
    const YAML::Node v = root[i];
    CGRASP_RETURN_IF_ERROR(doc.known_keys(v, path, {"names", "position", "orientation", "type"}));
    MbmVariation var;
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node names, doc.child(v, path, "names"));
    CGRASP_ASSIGN_OR_RETURN(var.names, doc.texts(names, path + ".names"));
    const bool world = std::find(var.names.begin(), var.names.end(), "World") != var.names.end();
    if (world && var.names.size() != 1) return doc.error(names, path + ".names", "World stands alone");
    if (world && world_seen) return doc.error(names, path + ".names", "a second World variation");
    world_seen = world_seen || world;
    for (std::size_t k = 0; k < var.names.size() && !world; ++k) {
      const std::string& name = var.names[k];
      if (std::none_of(objects.begin(), objects.end(), [&name](const MbmObject& o) { return o.id == name; })) {
        return doc.error(names[k], MbmYamlDoc::at(path + ".names", k), "the scene has no object '" + name + "'");
      }
    }
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node position, doc.child(v, path, "position"));
    CGRASP_ASSIGN_OR_RETURN(var.position_m, doc.vector3(position, path + ".position", 0.0, kMaxMbmVariationM));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node orientation, doc.child(v, path, "orientation"));
    CGRASP_ASSIGN_OR_RETURN(var.orientation_rad, doc.vector3(orientation, path + ".orientation", 0.0, kPi));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node type_node, doc.child(v, path, "type"));
    CGRASP_ASSIGN_OR_RETURN(const std::string type, doc.text(type_node, path + ".type"));
    if (type == "uniform") {
      var.type = MbmVariationType::kUniform;
    } else if (type == "gaussian") {
      var.type = MbmVariationType::kGaussian;
    } else {
      return doc.error(type_node, path + ".type", "unknown type '" + type + "' (uniform, gaussian)");
    }
    out.push_back(std::move(var));
  }
  return out;
}

lib::Result<std::vector<MbmQuery>> read_queries(const MbmYamlDoc& doc, const YAML::Node& list, const std::string& path,
                                                const std::vector<MbmObject>& objects) {
  if (!list.IsSequence() || list.size() == 0) return doc.error(list, path, "expected a non-empty list of queries");
  std::vector<MbmQuery> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string qpath = MbmYamlDoc::at(path, i);
    const YAML::Node q = list[i];
    CGRASP_RETURN_IF_ERROR(doc.known_keys(q, qpath, {"objects", "tag", "offset", "attached"}));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node attached_node, doc.child(q, qpath, "attached"));
    CGRASP_ASSIGN_OR_RETURN(std::string attached, doc.text(attached_node, qpath + ".attached"));
    std::transform(attached.begin(), attached.end(), attached.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (attached == "true") {
      return doc.error(attached_node, qpath + ".attached", "attached objects are not supported",
                       ErrorCode::kInvalidArgument);
    }
    if (attached != "false") return doc.error(attached_node, qpath + ".attached", "expected True or False");
    MbmQuery query;
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node tag, doc.child(q, qpath, "tag"));
    CGRASP_ASSIGN_OR_RETURN(query.tag, doc.text(tag, qpath + ".tag"));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node offset, doc.child(q, qpath, "offset"));
    const std::string opath = qpath + ".offset";
    CGRASP_RETURN_IF_ERROR(
        doc.known_keys(offset, opath, {"position", "orientation", "position_tol", "orientation_tol"}));
    CGRASP_ASSIGN_OR_RETURN(query.X_SQ, doc.pose(offset, opath, kQuaternionNormTolerance));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node ptol, doc.child(offset, opath, "position_tol"));
    CGRASP_ASSIGN_OR_RETURN(query.position_tolerance_m,
                            doc.vector3(ptol, opath + ".position_tol", 0.0, kMaxMbmToleranceM));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node otol, doc.child(offset, opath, "orientation_tol"));
    CGRASP_ASSIGN_OR_RETURN(query.orientation_tolerance_rad, doc.vector3(otol, opath + ".orientation_tol", 0.0, kPi));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node names, doc.child(q, qpath, "objects"));
    CGRASP_ASSIGN_OR_RETURN(const std::vector<std::string> object_names, doc.texts(names, qpath + ".objects"));
    // A query of several objects is one query per object (MBM's reading).
    for (std::size_t k = 0; k < object_names.size(); ++k) {
      query.object = object_names[k];
      const std::string& name = query.object;
      if (std::none_of(objects.begin(), objects.end(), [&name](const MbmObject& o) { return o.id == name; })) {
        return doc.error(names[k], MbmYamlDoc::at(qpath + ".objects", k), "the scene has no object '" + name + "'");
      }
      for (const MbmQuery& other : out) {
        if (other.name() == query.name()) {
          return doc.error(names[k], MbmYamlDoc::at(qpath + ".objects", k), "query '" + query.name() + "' given twice");
        }
      }
      out.push_back(query);
    }
  }
  return out;
}

Status read_robot_state(const MbmYamlDoc& doc, MbmFamilyConfig& family) {
  const YAML::Node& root = doc.root();
  // The other keys name robowflex resources (xacro files) that the caller's URDF stands for.
  CGRASP_RETURN_IF_ERROR(doc.known_keys(root, "", {"urdf", "srdf", "kinematics", "limits", "robot_state"}));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node state, doc.child(root, "", "robot_state"));
  CGRASP_RETURN_IF_ERROR(doc.known_keys(state, "robot_state", {"joint_state"}));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node js, doc.child(state, "robot_state", "joint_state"));
  const std::string path = "robot_state.joint_state";
  CGRASP_RETURN_IF_ERROR(doc.known_keys(js, path, {"name", "position"}));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node names, doc.child(js, path, "name"));
  CGRASP_ASSIGN_OR_RETURN(family.state_joint_names, doc.texts(names, path + ".name"));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node positions, doc.child(js, path, "position"));
  CGRASP_ASSIGN_OR_RETURN(family.state_positions_rad,
                          doc.numbers(positions, path + ".position", family.state_joint_names.size(),
                                      -kMaxJointPositionRad, kMaxJointPositionRad));
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string& arm = kUrArmJointNames[static_cast<std::size_t>(j)];
    const auto it = std::find(family.state_joint_names.begin(), family.state_joint_names.end(), arm);
    if (it == family.state_joint_names.end()) return doc.error(names, path + ".name", "no joint '" + arm + "'");
    family.default_start_rad[j] =
        family.state_positions_rad[static_cast<std::size_t>(it - family.state_joint_names.begin())];
  }
  return {};
}

// The goal_queries and optional start_queries of a queries file.
Status read_query_file(const MbmYamlDoc& doc, MbmFamilyConfig& family) {
  const YAML::Node& q = doc.root();
  CGRASP_RETURN_IF_ERROR(doc.known_keys(q, "", {"start_queries", "goal_queries"}));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node goals, doc.child(q, "", "goal_queries"));
  CGRASP_ASSIGN_OR_RETURN(family.goal_queries, read_queries(doc, goals, "goal_queries", family.objects));
  if (!q["start_queries"].IsDefined()) return {};
  CGRASP_ASSIGN_OR_RETURN(family.start_queries, read_queries(doc, q["start_queries"], "start_queries", family.objects));
  // A start query must differ from the goal's (MBM pairs only different ones).
  const bool pair = std::any_of(family.start_queries.begin(), family.start_queries.end(), [&](const MbmQuery& s) {
    return std::any_of(family.goal_queries.begin(), family.goal_queries.end(),
                       [&](const MbmQuery& g) { return g.name() != s.name(); });
  });
  if (!pair) return doc.error(q["start_queries"], "start_queries", "no start query differs from a goal query");
  return {};
}

lib::Result<MbmFamilyConfig> read_family(const fs::path& config_dir, std::string_view family_name,
                                         const lib::Isometry3& X_WB) {
  if (family_name.empty() || family_name.find('/') != std::string_view::npos || family_name.starts_with('.')) {
    return make_error(ErrorCode::kInvalidArgument, "family '%.*s': expected the stem of a problems file",
                      static_cast<int>(family_name.size()), family_name.data());
  }
  const fs::path problems_file = config_dir / "problems" / (std::string(family_name) + ".yaml");
  CGRASP_ASSIGN_OR_RETURN(const MbmYamlDoc doc, load_doc(problems_file));
  MbmFamilyConfig family;
  family.name = std::string(family_name);
  const YAML::Node& root = doc.root();
  return guarded(doc, [&]() -> lib::Result<MbmFamilyConfig> {
    CGRASP_RETURN_IF_ERROR(doc.known_keys(root, "",
                                          {"robot_description", "ompl_config", "scene", "queries", "variation",
                                           "sensors", "planning_group", "samples", "base_offset", "ee_offset"}));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node samples, doc.child(root, "", "samples"));
    CGRASP_ASSIGN_OR_RETURN(const double n, doc.number(samples, "samples", 1, kMaxMbmSamples));
    if (n != std::floor(n)) return doc.error(samples, "samples", "expected a whole number");
    family.samples = static_cast<int>(n);
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node group, doc.child(root, "", "planning_group"));
    CGRASP_ASSIGN_OR_RETURN(family.planning_group, doc.text(group, "planning_group"));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node base, doc.child(root, "", "base_offset"));
    CGRASP_RETURN_IF_ERROR(doc.known_keys(base, "base_offset", {"position", "orientation"}));
    CGRASP_ASSIGN_OR_RETURN(family.X_off, doc.pose(base, "base_offset", kQuaternionNormTolerance));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node ee, doc.child(root, "", "ee_offset"));
    if (ee.IsSequence()) {
      return doc.error(ee, "ee_offset", "a list of ee_offsets (several tips) is not supported",
                       ErrorCode::kInvalidArgument);
    }
    CGRASP_RETURN_IF_ERROR(doc.known_keys(ee, "ee_offset", {"position", "orientation"}));
    CGRASP_ASSIGN_OR_RETURN(family.X_TE, doc.pose(ee, "ee_offset", kQuaternionNormTolerance));

    CGRASP_ASSIGN_OR_RETURN(const YAML::Node scene_node, doc.child(root, "", "scene"));
    CGRASP_ASSIGN_OR_RETURN(const fs::path scene_file, resolve(doc, scene_node, "scene", config_dir));
    if (scene_file.extension() != ".yaml") {
      return doc.error(scene_node, "scene",
                       "only YAML scenes of primitives are supported; '" + scene_file.filename().string() +
                           "' is not one (URDF scenes hold articulated objects and mesh resources)",
                       ErrorCode::kInvalidArgument);
    }
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node robot_node, doc.child(root, "", "robot_description"));
    CGRASP_ASSIGN_OR_RETURN(const fs::path robot_file, resolve(doc, robot_node, "robot_description", config_dir));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node variation_node, doc.child(root, "", "variation"));
    CGRASP_ASSIGN_OR_RETURN(const fs::path variation_file, resolve(doc, variation_node, "variation", config_dir));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node queries_node, doc.child(root, "", "queries"));
    CGRASP_ASSIGN_OR_RETURN(const fs::path queries_file, resolve(doc, queries_node, "queries", config_dir));
    for (const char* informative : {"ompl_config", "sensors"}) {
      CGRASP_ASSIGN_OR_RETURN(const YAML::Node node, doc.child(root, "", informative));
      CGRASP_RETURN_IF_ERROR(doc.text(node, informative).status());
    }

    CGRASP_ASSIGN_OR_RETURN(const MbmYamlDoc robot_doc, load_doc(robot_file));
    CGRASP_RETURN_IF_ERROR(guarded(robot_doc, [&] { return read_robot_state(robot_doc, family); }));
    CGRASP_ASSIGN_OR_RETURN(const MbmYamlDoc scene_doc, load_doc(scene_file));
    CGRASP_ASSIGN_OR_RETURN(family.objects, guarded(scene_doc, [&] { return read_scene(scene_doc, X_WB); }));
    CGRASP_ASSIGN_OR_RETURN(const MbmYamlDoc variation_doc, load_doc(variation_file));
    CGRASP_ASSIGN_OR_RETURN(family.variations,
                            guarded(variation_doc, [&] { return read_variations(variation_doc, family.objects); }));
    CGRASP_ASSIGN_OR_RETURN(const MbmYamlDoc queries_doc, load_doc(queries_file));
    CGRASP_RETURN_IF_ERROR(guarded(queries_doc, [&] { return read_query_file(queries_doc, family); }));
    return family;
  });
}

// A real in [0, 1) from the top 53 bits (std::uniform_real_distribution is not the same
// function on every standard library).
double unit_real(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform_in(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * unit_real(rng); }
// Box-Muller; one normal per call (the second is dropped, so a draw's count never depends on state).
double standard_normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - unit_real(rng);  // (0, 1]
  const double u2 = unit_real(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}
std::size_t index_below(std::mt19937_64& rng, std::size_t n) {
  return std::min(n - 1, static_cast<std::size_t>(unit_real(rng) * static_cast<double>(n)));
}

lib::Matrix3 rotation_xyz(const lib::Vector3& angles_rad) {
  return (Eigen::AngleAxisd(angles_rad.x(), lib::Vector3::UnitX()) *
          Eigen::AngleAxisd(angles_rad.y(), lib::Vector3::UnitY()) *
          Eigen::AngleAxisd(angles_rad.z(), lib::Vector3::UnitZ()))
      .toRotationMatrix();
}

// Roll and yaw uniform within +-bounds (at most pi), pitch within +-bounds (at most pi/2) with
// density cos(pitch): rotations spread evenly over the sphere's directions.
lib::Vector3 sample_rpy(std::mt19937_64& rng, const lib::Vector3& bounds_rad) {
  const double roll = std::min(bounds_rad.x(), kPi);
  const double pitch = std::min(bounds_rad.y(), kPi / 2.0);
  const double yaw = std::min(bounds_rad.z(), kPi);
  const double s = std::sin(pitch);
  return {uniform_in(rng, -roll, roll), std::asin(uniform_in(rng, -s, s)), uniform_in(rng, -yaw, yaw)};
}

lib::Isometry3 sample_variation(std::mt19937_64& rng, const MbmVariation& v) {
  lib::Isometry3 X = lib::Isometry3::Identity();
  for (int i = 0; i < 3; ++i) {
    X.translation()[i] = v.type == MbmVariationType::kUniform ? uniform_in(rng, -v.position_m[i], v.position_m[i])
                                                              : v.position_m[i] * standard_normal(rng);
  }
  X.linear() = rotation_xyz(sample_rpy(rng, v.orientation_rad));
  return X;
}

const MbmObject* find_object(const std::vector<MbmObject>& objects, const std::string& id) {
  for (const MbmObject& o : objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

MbmScene to_scene(const std::vector<MbmObject>& objects) {
  MbmScene scene;
  for (const MbmObject& o : objects) {
    for (const MbmObjectPrimitive& p : o.primitives) {
      ScenePrimitive s;
      s.object_id = o.id;
      s.shape = p.shape;
      s.size_m = p.size_m;
      s.X_WP = o.X_WO * p.X_OP;
      scene.primitives.push_back(std::move(s));
    }
  }
  return scene;
}

// Shortest text that reads back as the same double ("0.85", "-1.5707", "1e-05").
std::string real(double v) {
  if (v == 0.0) return "0";  // also -0
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return ec == std::errc() ? std::string(text, end) : std::string("nan");
}

std::string list(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i == 0 ? "" : ", ") + real(values[i]);
  return out + "]";
}

std::string name_list(const std::vector<std::string>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i == 0 ? "" : ", ") + values[i];
  return out + "]";
}

std::string position(const lib::Isometry3& X) {
  return list({X.translation().x(), X.translation().y(), X.translation().z()});
}
std::string orientation(const lib::Isometry3& X) {
  const lib::Quaternion q(X.linear());
  return list({q.x(), q.y(), q.z(), q.w()});
}

const char* shape_name(PrimitiveShape shape) {
  switch (shape) {
    case PrimitiveShape::kBox: return "box";
    case PrimitiveShape::kCylinder: return "cylinder";
    case PrimitiveShape::kSphere: return "sphere";
    case PrimitiveShape::kMesh: break;
  }
  return "mesh";
}

std::vector<double> dimensions(const MbmObjectPrimitive& p) {
  switch (p.shape) {
    case PrimitiveShape::kBox: return {p.size_m.x(), p.size_m.y(), p.size_m.z()};
    case PrimitiveShape::kCylinder: return {p.size_m.x(), p.size_m.y()};
    case PrimitiveShape::kSphere:
    case PrimitiveShape::kMesh: break;
  }
  return {p.size_m.x()};
}

std::string scene_text(const MbmGeneratedProblem& problem, const MbmFamilyConfig& family,
                       std::string_view robot_model_name) {
  std::ostringstream out;
  out << "name: \"\"\nrobot_state:\n  joint_state:\n    name: " << name_list(family.state_joint_names)
      << "\n    position: " << list(std::vector<double>(family.state_joint_names.size(), 0.0))
      << "\nrobot_model_name: " << robot_model_name
      << "\nfixed_frame_transforms:\n  - child_frame_id: world\n    transform:\n      translation: [0, 0, 0]\n"
         "      rotation: [0, 0, 0, 1]\nworld:\n  collision_objects:\n";
  for (const MbmObject& o : problem.objects) {
    out << "    - id: " << o.id << "\n      pose:\n        position: " << position(o.X_WO)
        << "\n        orientation: " << orientation(o.X_WO) << "\n      primitives:\n";
    for (const MbmObjectPrimitive& p : o.primitives) {
      out << "        - type: " << shape_name(p.shape) << "\n          dimensions: " << list(dimensions(p)) << "\n";
    }
    out << "      primitive_poses:\n";
    for (const MbmObjectPrimitive& p : o.primitives) {
      out << "        - position: " << position(p.X_OP) << "\n          orientation: " << orientation(p.X_OP) << "\n";
    }
  }
  return out.str();
}

std::string request_text(const MbmGeneratedProblem& problem, const MbmFamilyConfig& family) {
  std::vector<double> start = family.state_positions_rad;
  for (std::size_t i = 0; i < family.state_joint_names.size(); ++i) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (family.state_joint_names[i] == kUrArmJointNames[static_cast<std::size_t>(j)]) start[i] = problem.start_rad[j];
    }
  }
  std::ostringstream out;
  out << "workspace_parameters:\n  header:\n    frame_id: \"\"\n  min_corner: [-1, -1, -1]\n  max_corner: [1, 1, 1]\n"
         "start_state:\n  joint_state:\n    name: "
      << name_list(family.state_joint_names) << "\n    position: " << list(start) << "\ngoal_constraints:\n"
      << "  - joint_constraints:\n";
  for (int j = 0; j < kNumJoints; ++j) {
    out << "      - joint_name: " << kUrArmJointNames[static_cast<std::size_t>(j)]
        << "\n        position: " << real(problem.goal_rad[j]) << "\n";
  }
  out << "planner_id: RRTConnectkConfigDefault\ngroup_name: " << family.planning_group
      << "\nnum_planning_attempts: 2\nallowed_planning_time: 60\nmax_velocity_scaling_factor: 0\n"
         "max_acceleration_scaling_factor: 0\n";
  return out.str();
}

Status write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) return make_error(ErrorCode::kIoError, "%s: could not be written", file.c_str());
  return {};
}

}  // namespace

lib::Result<MbmFamilyConfig> load_mbm_family_config(const fs::path& config_dir, std::string_view family,
                                                    const lib::Isometry3& X_WB) {
  return read_family(config_dir, family, X_WB);
}

lib::Result<MbmGenerator> MbmGenerator::create(const RobotModel& robot, const CollisionModel& model,
                                               MbmFamilyConfig family, const MbmGeneratorOptions& options) {
  constexpr int kMaxAttempts = 1000000;
  if (options.targets_per_scene < 1 || options.targets_per_scene > kMaxAttempts || options.max_scenes < 1 ||
      options.max_scenes > kMaxAttempts) {
    return make_error(ErrorCode::kInvalidArgument, "targets_per_scene %d and max_scenes %d must lie in 1..%d",
                      options.targets_per_scene, options.max_scenes, kMaxAttempts);
  }
  if (family.goal_queries.empty() || family.objects.empty()) {
    return make_error(ErrorCode::kInvalidArgument, "family %s: no goal queries or no objects", family.name.c_str());
  }
  return MbmGenerator(robot, options.open_fingers ? with_open_fingers(model) : model, std::move(family), options);
}

std::vector<MbmObject> MbmGenerator::sample_scene() {
  std::vector<MbmObject> objects = family_.objects;
  lib::Isometry3 V_W = lib::Isometry3::Identity();
  for (const MbmVariation& v : family_.variations) {
    if (v.names.front() == "World") V_W = sample_variation(rng_, v);
  }
  for (MbmObject& o : objects) o.X_WO = V_W * family_.X_off * o.X_WO;
  // Named variations in file order, each object of a list with its own draw.
  for (const MbmVariation& v : family_.variations) {
    if (v.names.front() == "World") continue;
    for (const std::string& name : v.names) {
      for (MbmObject& o : objects) {
        if (o.id != name) continue;
        const lib::Isometry3 X_OS = o.primitives.front().X_OP;
        o.X_WO = o.X_WO * X_OS * sample_variation(rng_, v) * X_OS.inverse();
      }
    }
  }
  return objects;
}

bool MbmGenerator::solve_query(const MbmQuery& query, const std::vector<MbmObject>& objects,
                               const CollisionChecker& checker, JointVector& q, lib::Isometry3& X_WT) {
  const MbmObject* object = find_object(objects, query.object);
  if (object == nullptr) return false;  // the loader checked every query's object
  const lib::Isometry3 X_WT_nominal = object->X_WS() * query.X_SQ * family_.X_TE.inverse();
  const lib::Isometry3 X_BW = robot_.X_WB().inverse();
  IkSolutions solutions;
  std::vector<JointVector> free;
  for (int attempt = 0; attempt < options_.targets_per_scene; ++attempt) {
    lib::Isometry3 target = X_WT_nominal;
    for (int i = 0; i < 3; ++i) {
      const double half = 0.5 * query.position_tolerance_m[i];
      target.translation()[i] += uniform_in(rng_, -half, half);
    }
    lib::Vector3 angles;
    for (int i = 0; i < 3; ++i) {
      angles[i] = uniform_in(rng_, -query.orientation_tolerance_rad[i], query.orientation_tolerance_rad[i]);
    }
    target.linear() = X_WT_nominal.linear() * rotation_xyz(angles);
    const int n = robot_.inverse_kinematics(X_BW * target, solutions);
    free.clear();
    for (int k = 0; k < n; ++k) {
      if (checker.check(solutions[static_cast<std::size_t>(k)]).free())
        free.push_back(solutions[static_cast<std::size_t>(k)]);
    }
    if (free.empty()) continue;
    q = free[index_below(rng_, free.size())];
    X_WT = target;
    return true;
  }
  return false;
}

lib::Result<MbmGeneratedProblem> MbmGenerator::next() {
  MbmGeneratedProblem out;
  for (int scene_index = 1; scene_index <= options_.max_scenes; ++scene_index) {
    std::vector<MbmObject> objects = sample_scene();
    MbmScene scene = to_scene(objects);
    CGRASP_ASSIGN_OR_RETURN(const CollisionChecker checker, exact_checker(robot_, model_, scene));
    const MbmQuery* start_query = nullptr;
    const MbmQuery* goal_query = nullptr;
    if (family_.start_queries.empty()) {
      goal_query = &family_.goal_queries[index_below(rng_, family_.goal_queries.size())];
    } else {
      // A pair of different queries, uniform over the pairs.
      std::vector<std::pair<const MbmQuery*, const MbmQuery*>> pairs;
      for (const MbmQuery& s : family_.start_queries) {
        for (const MbmQuery& g : family_.goal_queries) {
          if (s.name() != g.name()) pairs.emplace_back(&s, &g);
        }
      }
      std::tie(start_query, goal_query) = pairs[index_below(rng_, pairs.size())];
    }
    lib::Isometry3 X_WT_start = lib::Isometry3::Identity();
    if (start_query == nullptr) {
      out.start_rad = family_.default_start_rad;
      if (!checker.check(out.start_rad).free()) continue;
    } else if (!solve_query(*start_query, objects, checker, out.start_rad, X_WT_start)) {
      continue;
    }
    if (!solve_query(*goal_query, objects, checker, out.goal_rad, out.X_WT_goal)) continue;
    out.objects = std::move(objects);
    out.scene = std::move(scene);
    out.start_query = start_query == nullptr ? std::string() : start_query->name();
    out.goal_query = goal_query->name();
    out.scenes_sampled = scene_index;
    return out;
  }
  return make_error(ErrorCode::kNoSolution, "family %s: %d scenes in a row without a free start and goal",
                    family_.name.c_str(), options_.max_scenes);
}

lib::Status write_mbm_problem(const fs::path& folder, int index, const MbmGeneratedProblem& problem,
                              const MbmFamilyConfig& family, std::string_view robot_model_name) {
  if (index < 1 || index > 9999)
    return make_error(ErrorCode::kInvalidArgument, "problem index %d is not in 1..9999", index);
  char number[8];
  std::snprintf(number, sizeof number, "%04d", index);
  CGRASP_RETURN_IF_ERROR(
      write_file(folder / (std::string("scene") + number + ".yaml"), scene_text(problem, family, robot_model_name)));
  return write_file(folder / (std::string("request") + number + ".yaml"), request_text(problem, family));
}

}  // namespace cgrasp::motion
