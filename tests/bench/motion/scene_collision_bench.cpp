// Robot-state checks against a planning scene's collision objects (the MotionBenchMaker UR5
// scenes' boxes and cylinders, no octree) on one core: the checker's single-state check, its
// batched check (several states per call, on each vector unit this CPU has) and plain FCL
// (fcl::collide of the same capsules and boxes against the same fcl shapes, and the self pairs)
// on the same uniform random states in the same run. A check is the whole verdict: forward kinematics, self pairs and
// every object. checks/s = states / thread CPU time of one pass over every scene's states; the table gives the median
// and the spread over the repeats. Every method's verdicts are compared state by state. A second table runs the same
// scenes and states with every box object as a mesh of its surface (12 triangles: the triangle tests of
// mesh_tree.hpp; plain FCL with BVHModel<OBBRSS>), its verdicts compared with the boxes' plain FCL ones. Usage:
// bench_motion_scene_collision [scenes_per_family=20] [states_per_scene=5000] [repeats=5] Target: >= 5 M checks/s and
// >= 10x plain FCL.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "../../motion/primitive_scene.hpp"
#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/motion/batch_collision_checker.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/mbm_benchmark.hpp"
#include "load_average.hpp"
#include "test_data.hpp"

using cgrasp::test::load_average;

using namespace cgrasp;
using namespace cgrasp::motion;

namespace {

struct SceneStates {
  std::string name;
  CollisionChecker checker;
  std::vector<BatchCollisionChecker> batch;  // one per unit of `units`, widest first
  std::vector<JointVector> states;
  std::vector<std::uint8_t> fcl_free;  // plain FCL's verdicts, the reference
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int scenes_per_family = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  const int states_per_scene = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5000;
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 5;
  const auto urdf = cgrasp::test::data_file("mbm_ur5/ur5_robotiq85.urdf");
  if (!urdf) {
    std::printf("SKIP: mbm_ur5/ur5_robotiq85.urdf not found under %s (set CGRASP_DATA_DIR)\n",
                cgrasp::test::data_dir().c_str());
    return 0;
  }
  auto robot = RobotModel::from_urdf(*urdf, "base_link", "tool0");
  auto yaml_model = CollisionModel::from_yaml(std::string(CGRASP_MOTION_ROBOTS_DIR) + "/ur5.yaml");
  if (!robot.ok() || !yaml_model.ok()) {
    std::printf("error: %s %s\n", robot.status().to_string().c_str(), yaml_model.status().to_string().c_str());
    return 1;
  }
  const CollisionModel model = with_open_fingers(*yaml_model);
  using VectorUnit = BatchCollisionChecker::VectorUnit;
  std::vector<VectorUnit> units;
  for (const VectorUnit unit : {VectorUnit::kAvx512, VectorUnit::kAvx2, VectorUnit::kBaseline}) {
    if (BatchCollisionChecker::cpu_has(unit)) units.push_back(unit);
  }
  std::mt19937_64 rng(2026);
  std::vector<SceneStates> scenes;
  std::vector<SceneStates> mesh_scenes;  // the same with the boxes as meshes
  std::size_t objects = 0;
  std::size_t object_pairs = 0;  // body-object pairs the batch check keeps after its reach cull
  for (const char* family : {"table_pick_ur5", "bookshelf_small_ur5"}) {
    const auto folder = cgrasp::test::data_file(std::string("mbm_ur5/") + family);
    if (!folder) {
      std::printf("SKIP family %s: not found under %s\n", family, cgrasp::test::data_dir().c_str());
      continue;
    }
    auto problems = load_mbm_family(*folder);
    if (!problems.ok()) {
      std::printf("error: %s\n", problems.status().to_string().c_str());
      return 1;
    }
    for (int k = 0; k < scenes_per_family && k < static_cast<int>(problems->size()); ++k) {
      const MbmProblem& p = (*problems)[static_cast<std::size_t>(k)];
      auto checker = exact_checker(*robot, model, p.scene);
      if (!checker.ok()) {
        std::printf("error: %s: %s\n", p.name.c_str(), checker.status().to_string().c_str());
        return 1;
      }
      objects += checker->static_obstacle_count();
      std::vector<CollisionObject> scene_objects;
      for (std::size_t o = 0; o < checker->static_obstacle_count(); ++o) scene_objects.push_back(checker->object(o));
      SceneStates s{p.name, std::move(*checker), {}, {}, {}};
      for (const VectorUnit unit : units) {
        auto batch = BatchCollisionChecker::create(*robot, model, scene_objects, unit);
        if (!batch.ok()) {
          std::printf("error: %s: %s\n", p.name.c_str(), batch.status().to_string().c_str());
          return 1;
        }
        s.batch.push_back(std::move(*batch));
      }
      object_pairs += s.batch.front().object_pair_count();
      const JointLimits& lim = robot->limits();
      for (int i = 0; i < states_per_scene; ++i) {
        JointVector q;
        for (int j = 0; j < kNumJoints; ++j) {
          q[j] = std::uniform_real_distribution<double>(lim.position_min_rad[j], lim.position_max_rad[j])(rng);
        }
        s.states.push_back(q);
      }
      for (const JointVector& q : s.states) s.fcl_free.push_back(s.checker.is_valid_plain_fcl(q) ? 1 : 0);
      std::vector<CollisionObject> meshed;
      for (const CollisionObject& o : scene_objects) {
        meshed.push_back(o.shape == CollisionObject::Shape::kBox
                             ? CollisionObject::triangle_mesh(o.name, o.X_WO, motion::test::box_mesh(o.size_m))
                             : o);
      }
      auto mesh_checker = CollisionChecker::create(*robot, model, OctreeObstacles{});
      if (!mesh_checker.ok()) return 1;
      for (const CollisionObject& o : meshed) {
        if (const lib::Status added = mesh_checker->add_object(o); !added.ok()) {
          std::printf("error: %s: %s\n", p.name.c_str(), added.to_string().c_str());
          return 1;
        }
      }
      SceneStates m{p.name, std::move(*mesh_checker), {}, s.states, s.fcl_free};
      for (const VectorUnit unit : units) {
        auto batch = BatchCollisionChecker::create(*robot, model, meshed, unit);
        if (!batch.ok()) return 1;
        m.batch.push_back(std::move(*batch));
      }
      scenes.push_back(std::move(s));
      mesh_scenes.push_back(std::move(m));
    }
  }
  if (scenes.empty()) {
    std::printf("SKIP: no MotionBenchMaker family found under %s\n", cgrasp::test::data_dir().c_str());
    return 0;
  }
  std::size_t total_states = 0;
  std::size_t fcl_free = 0;
  for (const SceneStates& s : scenes) {
    total_states += s.states.size();
    for (const std::uint8_t f : s.fcl_free) fcl_free += f;
  }
  std::printf(
      "scenes: %zu (%.1f objects each on average, %.1f body-object pairs within reach); robot: %zu bodies, %zu self "
      "pairs; %zu uniform states, %zu free for plain FCL; %d repeats; load average at start: %s\n",
      scenes.size(), double(objects) / double(scenes.size()), double(object_pairs) / double(scenes.size()),
      model.bodies.size(), model.self_pairs.size(), total_states, fcl_free, repeats, load_average().c_str());

  struct Method {
    std::string name;
    int kind;  // 0 plain FCL, 1 single-state check, 2 + k the batch check on units[k]
  };
  std::vector<Method> methods = {{"plain FCL", 0}, {"check", 1}};
  for (std::size_t k = 0; k < units.size(); ++k) {
    methods.push_back({std::string("batch ") + BatchCollisionChecker::name(units[k]), 2 + static_cast<int>(k)});
  }
  std::vector<double> median_rate(methods.size(), 0.0);
  std::vector<std::uint8_t> verdicts;
  // One table: every method on every scene of `set`; disagreements against the boxes' plain FCL.
  const auto run_table = [&](const std::vector<SceneStates>& set, const char* title) -> bool {
    std::printf("\n%s\n\n", title);
    std::printf("| method          | checks/s median | min        | max        | vs plain FCL | disagreements |\n");
    std::printf("|-----------------|-----------------|------------|------------|--------------|---------------|\n");
    for (const Method& m : methods) {
      std::vector<double> rates;
      std::size_t disagreements = 0;
      for (int r = 0; r < repeats; ++r) {
        double cpu_ms = 0.0;
        for (const SceneStates& s : set) {
          verdicts.assign(s.states.size(), 0);
          const double t0 = lib::thread_cpu_ms();
          if (m.kind == 0) {
            for (std::size_t i = 0; i < s.states.size(); ++i) verdicts[i] = s.checker.is_valid_plain_fcl(s.states[i]);
          } else if (m.kind == 1) {
            for (std::size_t i = 0; i < s.states.size(); ++i) verdicts[i] = s.checker.is_valid(s.states[i]);
          } else if (!s.batch[static_cast<std::size_t>(m.kind - 2)].check(s.states, verdicts).ok()) {
            std::printf("error: batch check refused %zu states\n", s.states.size());
            return false;
          }
          cpu_ms += lib::thread_cpu_ms() - t0;
          if (r == 0) {
            for (std::size_t i = 0; i < s.states.size(); ++i)
              disagreements += (verdicts[i] != 0) != (s.fcl_free[i] != 0);
          }
        }
        rates.push_back(double(total_states) / (1e-3 * cpu_ms));
      }
      const double med = median(rates);
      median_rate[static_cast<std::size_t>(m.kind)] = med;
      std::printf("| %-15s | %15.0f | %10.0f | %10.0f | %11.1fx | %13zu |\n", m.name.c_str(), med,
                  *std::min_element(rates.begin(), rates.end()), *std::max_element(rates.begin(), rates.end()),
                  med / median_rate[0], disagreements);
    }
    std::printf("\nbatch on the widest unit (%s, what create() picks here) vs check: %.1fx\n",
                BatchCollisionChecker::name(units.front()), median_rate[2] / median_rate[1]);
    return true;
  };
  if (!run_table(scenes, "the scenes' boxes, cylinders and spheres:")) return 1;
  const std::vector<double> primitive_rate = median_rate;
  if (!run_table(mesh_scenes, "the same with every box as a 12-triangle mesh:")) return 1;
  std::printf("\nmesh boxes vs boxes: check %.2fx, batch %.2fx, plain FCL %.2fx the rate\n",
              median_rate[1] / primitive_rate[1], median_rate[2] / primitive_rate[2],
              median_rate[0] / primitive_rate[0]);
  std::printf("\ntargets: >= 5000000 checks/s and >= 10x plain FCL on one core; load average at end: %s\n",
              load_average().c_str());
  return 0;
}
