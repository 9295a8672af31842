#include "cgrasp/motion/mbm_problem.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/input_file.hpp"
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

// MoveIt writes quaternions with a few digits; a norm off by 1e-4 is accepted, then normalised.
constexpr double kQuaternionNormTolerance = 1e-4;

lib::Result<ScenePrimitive> parse_primitive(const MbmYamlDoc& doc, const YAML::Node& prim, const std::string& path,
                                            const YAML::Node& prim_pose, const std::string& pose_path) {
  CGRASP_ASSIGN_OR_RETURN(const MbmSolidPrimitive solid, read_solid_primitive(doc, prim, path));
  ScenePrimitive out;
  out.shape = solid.shape;
  out.size_m = solid.size_m;
  CGRASP_ASSIGN_OR_RETURN(out.X_WP, doc.pose(prim_pose, pose_path, kQuaternionNormTolerance));
  return out;
}

// before, count and after appended (see MbmYamlDoc::at).
std::string count_range(const char* before, std::size_t count, const char* after) {
  std::string text = before;
  text += std::to_string(count);
  text += after;
  return text;
}

// shape_msgs/Mesh: vertices ({x, y, z} maps or [x, y, z] lists) and triangles
// ({vertex_indices: [a, b, c]}), checked as read (counts before anything is stored).
lib::Result<std::shared_ptr<const TriangleMesh>> parse_mesh(const MbmYamlDoc& doc, const YAML::Node& node,
                                                            const std::string& path) {
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node vertices, doc.child(node, path, "vertices"));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node triangles, doc.child(node, path, "triangles"));
  const std::string vpath = path + ".vertices";
  const std::string tpath = path + ".triangles";
  if (!vertices.IsSequence() || vertices.size() == 0 || vertices.size() > kMaxMeshVertices) {
    return doc.error(vertices, vpath, count_range("expected a list of 1..", kMaxMeshVertices, " points"));
  }
  if (!triangles.IsSequence() || triangles.size() == 0 || triangles.size() > kMaxMeshTriangles) {
    return doc.error(triangles, tpath, count_range("expected a list of 1..", kMaxMeshTriangles, " triangles"));
  }
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->vertices_O.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const std::string at = MbmYamlDoc::at(vpath, i);
    const YAML::Node v = vertices[i];
    lib::Vector3 p;
    if (v.IsSequence()) {
      CGRASP_ASSIGN_OR_RETURN(const std::vector<double> xyz, doc.numbers(v, at, 3));
      p = {xyz[0], xyz[1], xyz[2]};
    } else {
      int k = 0;
      for (const char* axis : {"x", "y", "z"}) {
        CGRASP_ASSIGN_OR_RETURN(const YAML::Node c, doc.child(v, at, axis));
        CGRASP_ASSIGN_OR_RETURN(p[k++], doc.number(c, MbmYamlDoc::join(at, axis)));
      }
    }
    if (!(p.cwiseAbs().maxCoeff() <= kMaxScenePositionM)) return doc.error(v, at, "beyond 1000 m of the mesh's origin");
    mesh->vertices_O.push_back(p);
  }
  mesh->triangles.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const std::string triangle = MbmYamlDoc::at(tpath, t);
    const std::string at = triangle + ".vertex_indices";
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node indices, doc.child(triangles[t], triangle, "vertex_indices"));
    CGRASP_ASSIGN_OR_RETURN(const std::vector<double> abc, doc.numbers(indices, at, 3));
    std::array<std::uint32_t, 3> tri{};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!(abc[k] >= 0.0 && abc[k] < static_cast<double>(vertices.size()) && abc[k] == std::floor(abc[k]))) {
        return doc.error(indices, at,
                         count_range("indices must be integers in [0, ", vertices.size(), ") (the vertices)"));
      }
      tri[k] = static_cast<std::uint32_t>(abc[k]);
    }
    mesh->triangles.push_back(tri);
  }
  return std::shared_ptr<const TriangleMesh>(std::move(mesh));
}

// "<value> rad is outside [-4 pi, 4 pi]": a joint angle no UR joint (two turns) reaches.
std::string joint_outside(double value_rad) {
  char text[96];
  std::snprintf(text, sizeof text, "%g rad is outside [%g, %g]", value_rad, -kMaxJointPositionRad,
                kMaxJointPositionRad);
  return text;
}

lib::Result<MbmScene> read_scene(const MbmYamlDoc& doc, const YAML::Node& root) {
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node world, doc.child(root, "", "world"));
  // Objects are read in the planning frame; a fixed frame other than it (a non-identity
  // transform) would move them, and is refused rather than ignored.
  const YAML::Node fixed = root["fixed_frame_transforms"];
  if (fixed.IsDefined() && !fixed.IsNull()) {
    if (!fixed.IsSequence()) return doc.error(fixed, "fixed_frame_transforms", "expected a list");
    for (std::size_t i = 0; i < fixed.size(); ++i) {
      const std::string path = "fixed_frame_transforms[" + std::to_string(i) + "]";
      CGRASP_ASSIGN_OR_RETURN(const YAML::Node transform, doc.child(fixed[i], path, "transform"));
      CGRASP_ASSIGN_OR_RETURN(const YAML::Node translation, doc.child(transform, path + ".transform", "translation"));
      CGRASP_ASSIGN_OR_RETURN(const YAML::Node rotation, doc.child(transform, path + ".transform", "rotation"));
      CGRASP_ASSIGN_OR_RETURN(const std::vector<double> t,
                              doc.numbers(translation, path + ".transform.translation", 3));
      CGRASP_ASSIGN_OR_RETURN(const std::vector<double> r, doc.numbers(rotation, path + ".transform.rotation", 4));
      constexpr double kTolerance = 1e-9;
      const bool identity = std::abs(t[0]) < kTolerance && std::abs(t[1]) < kTolerance && std::abs(t[2]) < kTolerance &&
                            std::abs(r[0]) < kTolerance && std::abs(r[1]) < kTolerance && std::abs(r[2]) < kTolerance &&
                            std::abs(std::abs(r[3]) - 1.0) < kTolerance;
      if (!identity) {
        return doc.error(fixed[i], path, "not the identity; only scenes in the planning frame are supported");
      }
    }
  }
  if (!world.IsMap()) return doc.error(world, "world", "expected a map");
  MbmScene scene;
  const YAML::Node objects = world["collision_objects"];
  if (!objects.IsDefined() || objects.IsNull()) return scene;  // an empty world is a valid scene
  if (!objects.IsSequence()) return doc.error(objects, "world.collision_objects", "expected a list");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node obj = objects[i];
    const std::string path = "world.collision_objects[" + std::to_string(i) + "]";
    std::string id;
    if (obj.IsMap() && obj["id"].IsDefined()) {
      CGRASP_ASSIGN_OR_RETURN(id, doc.text(obj["id"], path + ".id"));
    }
    lib::Isometry3 X_WO = lib::Isometry3::Identity();
    if (obj.IsMap() && obj["pose"].IsDefined()) {
      CGRASP_ASSIGN_OR_RETURN(X_WO, doc.pose(obj["pose"], path + ".pose", kQuaternionNormTolerance));
    }
    if (!obj.IsMap()) return doc.error(obj, path, "expected a map");
    const auto present = [&obj](const char* key) { return obj[key].IsDefined() && !obj[key].IsNull(); };
    if (!present("primitives") && !present("meshes")) {
      return doc.error(obj, path, "an object needs primitives (with primitive_poses) or meshes (with mesh_poses)");
    }
    if (present("meshes")) {
      CGRASP_ASSIGN_OR_RETURN(const YAML::Node meshes, doc.child(obj, path, "meshes"));
      CGRASP_ASSIGN_OR_RETURN(const YAML::Node mesh_poses, doc.child(obj, path, "mesh_poses"));
      if (!meshes.IsSequence() || !mesh_poses.IsSequence() || meshes.size() != mesh_poses.size()) {
        return doc.error(obj, path, "meshes and mesh_poses must be lists of the same length");
      }
      for (std::size_t j = 0; j < meshes.size(); ++j) {
        const std::string mesh_path = MbmYamlDoc::at(path + ".meshes", j);
        ScenePrimitive p;
        p.object_id = id;
        p.shape = PrimitiveShape::kMesh;
        CGRASP_ASSIGN_OR_RETURN(p.mesh, parse_mesh(doc, meshes[j], mesh_path));
        CGRASP_ASSIGN_OR_RETURN(
            const lib::Isometry3 X_OP,
            doc.pose(mesh_poses[j], MbmYamlDoc::at(path + ".mesh_poses", j), kQuaternionNormTolerance));
        p.X_WP = X_WO * X_OP;
        const lib::Status valid = to_collision_object(p).validate();
        if (!valid.ok()) return doc.error(meshes[j], mesh_path, valid.message());
        scene.primitives.push_back(std::move(p));
      }
    }
    if (!present("primitives")) continue;
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node prims, doc.child(obj, path, "primitives"));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node poses, doc.child(obj, path, "primitive_poses"));
    if (!prims.IsSequence() || !poses.IsSequence() || prims.size() != poses.size()) {
      return doc.error(obj, path, "primitives and primitive_poses must be lists of the same length");
    }
    for (std::size_t j = 0; j < prims.size(); ++j) {
      CGRASP_ASSIGN_OR_RETURN(ScenePrimitive p,
                              parse_primitive(doc, prims[j], MbmYamlDoc::at(path + ".primitives", j), poses[j],
                                              MbmYamlDoc::at(path + ".primitive_poses", j)));
      p.object_id = id;
      p.X_WP = X_WO * p.X_WP;
      scene.primitives.push_back(std::move(p));
    }
  }
  return scene;
}

lib::Result<MbmRequest> read_request(const MbmYamlDoc& doc, const YAML::Node& root,
                                     const std::array<std::string, kNumJoints>& arm_joints) {
  MbmRequest out;
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node start, doc.child(root, "", "start_state"));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node js, doc.child(start, "start_state", "joint_state"));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node names, doc.child(js, "start_state.joint_state", "name"));
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node positions, doc.child(js, "start_state.joint_state", "position"));
  CGRASP_ASSIGN_OR_RETURN(const std::vector<double> values,
                          doc.numbers(positions, "start_state.joint_state.position", 0));
  if (!names.IsSequence() || names.size() != values.size()) {
    return doc.error(names, "start_state.joint_state.name", "names and positions differ in length");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::abs(values[i]) > kMaxJointPositionRad) {
      return doc.error(positions[i], "start_state.joint_state.position[" + std::to_string(i) + "]",
                       joint_outside(values[i]));
    }
  }
  std::map<std::string, double, std::less<>> start_by_name;
  for (std::size_t i = 0; i < names.size(); ++i) start_by_name[names[i].Scalar()] = values[i];

  CGRASP_ASSIGN_OR_RETURN(const YAML::Node goals, doc.child(root, "", "goal_constraints"));
  if (!goals.IsSequence() || goals.size() == 0) {
    return doc.error(goals, "goal_constraints", "expected a non-empty list");
  }
  // MoveIt treats several goal constraints as alternatives; MBM writes one: the first is used.
  CGRASP_ASSIGN_OR_RETURN(const YAML::Node jc, doc.child(goals[0], "goal_constraints[0]", "joint_constraints"));
  if (!jc.IsSequence()) return doc.error(jc, "goal_constraints[0].joint_constraints", "expected a list");
  std::map<std::string, double, std::less<>> goal_by_name;
  for (std::size_t i = 0; i < jc.size(); ++i) {
    const std::string path = "goal_constraints[0].joint_constraints[" + std::to_string(i) + "]";
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node n, doc.child(jc[i], path, "joint_name"));
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node p, doc.child(jc[i], path, "position"));
    CGRASP_ASSIGN_OR_RETURN(const double v, doc.number(p, path + ".position"));
    if (std::abs(v) > kMaxJointPositionRad) return doc.error(p, path + ".position", joint_outside(v));
    goal_by_name[n.Scalar()] = v;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const auto s = start_by_name.find(arm_joints[static_cast<std::size_t>(j)]);
    if (s == start_by_name.end()) {
      return make_error(ErrorCode::kInvalidArgument, "%s: start state has no joint '%s'", doc.file().c_str(),
                        arm_joints[static_cast<std::size_t>(j)].c_str());
    }
    const auto g = goal_by_name.find(arm_joints[static_cast<std::size_t>(j)]);
    if (g == goal_by_name.end()) {
      return make_error(ErrorCode::kInvalidArgument, "%s: goal has no constraint on joint '%s'", doc.file().c_str(),
                        arm_joints[static_cast<std::size_t>(j)].c_str());
    }
    out.start_rad[j] = s->second;
    out.goal_rad[j] = g->second;
  }
  if (root["planner_id"].IsDefined()) out.planner_id = root["planner_id"].Scalar();
  if (root["allowed_planning_time"].IsDefined()) {
    CGRASP_ASSIGN_OR_RETURN(out.allowed_planning_time_s,
                            doc.number(root["allowed_planning_time"], "allowed_planning_time"));
  }
  return out;
}

}  // namespace

lib::Result<MbmScene> load_mbm_scene(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(const std::string text,
                          lib::read_input_file(file, lib::kMaxYamlBytes, "MotionBenchMaker YAML"));
  return parse_mbm_scene(text, file.string());
}

lib::Result<MbmScene> parse_mbm_scene(std::string_view yaml, std::string_view source_name) {
  const std::string source(source_name);
  CGRASP_ASSIGN_OR_RETURN(const MbmYamlDoc doc, MbmYamlDoc::parse(yaml, source));
  return guarded(doc, [&] { return read_scene(doc, doc.root()); });
}

lib::Result<MbmRequest> load_mbm_request(const std::filesystem::path& file,
                                         const std::array<std::string, kNumJoints>& arm_joints) {
  CGRASP_ASSIGN_OR_RETURN(const std::string text,
                          lib::read_input_file(file, lib::kMaxYamlBytes, "MotionBenchMaker YAML"));
  return parse_mbm_request(text, file.string(), arm_joints);
}

lib::Result<MbmRequest> parse_mbm_request(std::string_view yaml, std::string_view source_name,
                                          const std::array<std::string, kNumJoints>& arm_joints) {
  const std::string source(source_name);
  CGRASP_ASSIGN_OR_RETURN(const MbmYamlDoc doc, MbmYamlDoc::parse(yaml, source));
  return guarded(doc, [&] { return read_request(doc, doc.root(), arm_joints); });
}

lib::Result<std::vector<MbmProblem>> load_mbm_family(const std::filesystem::path& folder,
                                                     const std::array<std::string, kNumJoints>& arm_joints) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    return make_error(ErrorCode::kNotFound, "%s: no such folder", folder.c_str());
  }
  std::vector<std::string> numbers;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 10 && name.rfind("scene", 0) == 0 && name.ends_with(".yaml")) {
      numbers.push_back(name.substr(5, name.size() - 10));
    }
  }
  if (ec) return make_error(ErrorCode::kIoError, "%s: %s", folder.c_str(), ec.message().c_str());
  if (numbers.empty()) return make_error(ErrorCode::kNotFound, "%s: no sceneNNNN.yaml files", folder.c_str());
  std::sort(numbers.begin(), numbers.end());
  const std::string family =
      folder.filename().empty() ? folder.parent_path().filename().string() : folder.filename().string();
  std::vector<MbmProblem> problems;
  problems.reserve(numbers.size());
  for (const std::string& n : numbers) {
    MbmProblem p;
    p.name.append(family).append("/").append(n);
    const std::filesystem::path request = folder / ("request" + n + ".yaml");
    if (!std::filesystem::exists(request, ec)) {
      return make_error(ErrorCode::kNotFound, "%s: scene%s.yaml has no request%s.yaml", folder.c_str(), n.c_str(),
                        n.c_str());
    }
    CGRASP_ASSIGN_OR_RETURN(p.scene, load_mbm_scene(folder / ("scene" + n + ".yaml")));
    CGRASP_ASSIGN_OR_RETURN(p.request, load_mbm_request(request, arm_joints));
    problems.push_back(std::move(p));
  }
  return problems;
}

namespace {

// Points of a rectangle centred at c spanned by half-extents u and v (vectors), spacing <= s.
// Steps per edge of a triangle's sample grid: every point of the triangle lies within its
// longest edge over the steps (at least 1) of a grid point.
double mesh_triangle_steps(const TriangleMesh& mesh, const std::array<std::uint32_t, 3>& t, double s) {
  const lib::Vector3& a = mesh.vertices_O[t[0]];
  const lib::Vector3& b = mesh.vertices_O[t[1]];
  const lib::Vector3& c = mesh.vertices_O[t[2]];
  return std::max(1.0, std::ceil(std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / s));
}

void sample_rectangle(const lib::Vector3& c, const lib::Vector3& u, const lib::Vector3& v, double s,
                      std::vector<Eigen::Vector3f>& out) {
  const int nu = std::max(1, static_cast<int>(std::ceil(2.0 * u.norm() / s)));
  const int nv = std::max(1, static_cast<int>(std::ceil(2.0 * v.norm() / s)));
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      const double a = -1.0 + 2.0 * i / nu;
      const double b = -1.0 + 2.0 * j / nv;
      out.push_back((c + a * u + b * v).cast<float>());
    }
  }
}

// A disc of radius r at centre c with in-plane unit axes x, y, as rings no further than s apart.
void sample_disc(const lib::Vector3& c, const lib::Vector3& x, const lib::Vector3& y, double r, double s,
                 std::vector<Eigen::Vector3f>& out) {
  const int rings = std::max(1, static_cast<int>(std::ceil(r / s)));
  out.push_back(c.cast<float>());
  for (int k = 1; k <= rings; ++k) {
    const double rk = r * k / rings;
    const int n = std::max(6, static_cast<int>(std::ceil(2.0 * M_PI * rk / s)));
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * M_PI * i / n;
      out.push_back((c + rk * (std::cos(t) * x + std::sin(t) * y)).cast<float>());
    }
  }
}

}  // namespace

lib::Status sample_primitive_surfaces(const MbmScene& scene, double spacing_m, std::vector<Eigen::Vector3f>& points_W,
                                      std::size_t max_points) {
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0)) {
    return make_error(ErrorCode::kInvalidArgument, "surface sampling: spacing %g m must be finite and > 0", spacing_m);
  }
  const double s = spacing_m;
  // An upper bound of the samples below, in doubles, so that no count overflows an int.
  double needed = 0.0;
  for (const ScenePrimitive& p : scene.primitives) {
    const double a = p.size_m[0] / s + 2.0, b = p.size_m[1] / s + 2.0, c = p.size_m[2] / s + 2.0;
    switch (p.shape) {
      case PrimitiveShape::kMesh:
        for (const auto& t : p.mesh->triangles) {
          const double n = mesh_triangle_steps(*p.mesh, t, s);
          needed += 0.5 * (n + 1.0) * (n + 2.0);
        }
        break;
      case PrimitiveShape::kBox: needed += 2.0 * (a * b + b * c + c * a); break;
      case PrimitiveShape::kCylinder: needed += (2.0 * b + a + 2.0) * (2.0 * M_PI * b + 7.0); break;
      case PrimitiveShape::kSphere: needed += (M_PI * a + 2.0) * (2.0 * M_PI * a + 2.0); break;
    }
  }
  if (!(needed <= static_cast<double>(max_points))) {
    return make_error(ErrorCode::kCapacityExceeded,
                      "surface sampling: %zu primitives need up to %.3g points at %g m spacing, more than %zu",
                      scene.primitives.size(), needed, s, max_points);
  }
  for (const ScenePrimitive& p : scene.primitives) {
    const lib::Matrix3 R = p.X_WP.linear();
    const lib::Vector3 o = p.X_WP.translation();
    switch (p.shape) {
      case PrimitiveShape::kMesh:
        for (const auto& t : p.mesh->triangles) {
          const lib::Vector3 a = p.X_WP * p.mesh->vertices_O[t[0]];
          const lib::Vector3 ab = R * (p.mesh->vertices_O[t[1]] - p.mesh->vertices_O[t[0]]);
          const lib::Vector3 ac = R * (p.mesh->vertices_O[t[2]] - p.mesh->vertices_O[t[0]]);
          const auto n = static_cast<int>(mesh_triangle_steps(*p.mesh, t, s));
          for (int i = 0; i <= n; ++i) {
            for (int j = 0; i + j <= n; ++j) {
              points_W.push_back(
                  (a + ab * (static_cast<double>(i) / n) + ac * (static_cast<double>(j) / n)).cast<float>());
            }
          }
        }
        break;
      case PrimitiveShape::kBox: {
        const lib::Vector3 h = 0.5 * p.size_m;
        for (int axis = 0; axis < 3; ++axis) {
          const lib::Vector3 n = R.col(axis) * h[axis];
          const lib::Vector3 u = R.col((axis + 1) % 3) * h[(axis + 1) % 3];
          const lib::Vector3 v = R.col((axis + 2) % 3) * h[(axis + 2) % 3];
          sample_rectangle(o + n, u, v, s, points_W);
          sample_rectangle(o - n, u, v, s, points_W);
        }
        break;
      }
      case PrimitiveShape::kCylinder: {
        const double half_h = 0.5 * p.size_m[0];
        const double r = p.size_m[1];
        sample_disc(o + R.col(2) * half_h, R.col(0), R.col(1), r, s, points_W);
        sample_disc(o - R.col(2) * half_h, R.col(0), R.col(1), r, s, points_W);
        const int n = std::max(6, static_cast<int>(std::ceil(2.0 * M_PI * r / s)));
        const int m = std::max(1, static_cast<int>(std::ceil(2.0 * half_h / s)));
        for (int k = 0; k <= m; ++k) {
          const double z = -half_h + 2.0 * half_h * k / m;
          for (int i = 0; i < n; ++i) {
            const double t = 2.0 * M_PI * i / n;
            points_W.push_back((o + R * lib::Vector3(r * std::cos(t), r * std::sin(t), z)).cast<float>());
          }
        }
        break;
      }
      case PrimitiveShape::kSphere: {
        const double r = p.size_m[0];
        const int m = std::max(2, static_cast<int>(std::ceil(M_PI * r / s)));
        for (int k = 0; k <= m; ++k) {
          const double phi = M_PI * k / m;
          const double ring = r * std::sin(phi);
          const int n = std::max(1, static_cast<int>(std::ceil(2.0 * M_PI * ring / s)));
          for (int i = 0; i < n; ++i) {
            const double t = 2.0 * M_PI * i / n;
            points_W.push_back(
                (o + lib::Vector3(ring * std::cos(t), ring * std::sin(t), r * std::cos(phi))).cast<float>());
          }
        }
        break;
      }
    }
  }
  return lib::Status::ok_status();
}

CollisionObject to_collision_object(const ScenePrimitive& primitive) {
  switch (primitive.shape) {
    case PrimitiveShape::kMesh:
      return CollisionObject::triangle_mesh(primitive.object_id, primitive.X_WP, primitive.mesh);
    case PrimitiveShape::kBox: return CollisionObject::box(primitive.object_id, primitive.X_WP, primitive.size_m);
    case PrimitiveShape::kCylinder:
      return CollisionObject::cylinder(primitive.object_id, primitive.X_WP, primitive.size_m.y(), primitive.size_m.x());
    case PrimitiveShape::kSphere:
      return CollisionObject::sphere(primitive.object_id, primitive.X_WP.translation(), primitive.size_m.x());
  }
  return CollisionObject::box(primitive.object_id, primitive.X_WP, primitive.size_m);
}

}  // namespace cgrasp::motion
