// Arm-vs-octree collision throughput on one core: our culled exact checker against plain FCL
// (every body against the whole fcl::OcTree, the static obstacles and the self pairs) on the
// same states in the same run. Scene: tests/motion/cluttered_scene.hpp (table, shelf, bins,
// clutter as occupied points at 2 cm; a post and a beam as static primitives).
// Usage: bench_motion_collision [states]   (default 20000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "../../motion/cluttered_scene.hpp"
#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/motion/collision_checker.hpp"

namespace {

using namespace cgrasp;
using Clock = std::chrono::steady_clock;

struct Row {
  double checks_per_s;
  double median_us;
  double p99_us;
  int free_count;
};

template <typename F>
Row measure(const std::vector<motion::JointVector>& states, F&& is_valid) {
  std::vector<double> us(states.size());
  int free_count = 0;
  // CPU time of this thread: the machine is shared, so throughput counts the cycles we got.
  const double start_ms = cgrasp::lib::thread_cpu_ms();
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto t0 = Clock::now();
    free_count += is_valid(states[i]) ? 1 : 0;
    us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }
  const double total_s = 1e-3 * (cgrasp::lib::thread_cpu_ms() - start_ms);
  std::sort(us.begin(), us.end());
  return {double(states.size()) / total_s, us[us.size() / 2], us[us.size() * 99 / 100], free_count};
}

void print_row(const char* set, const char* method, std::size_t n, const Row& r, double ratio) {
  std::printf("| %-22s | %-10s | %7zu | %6d | %12.0f | %9.2f | %9.2f | %7.1fx |\n", set, method, n, r.free_count,
              r.checks_per_s, r.median_us, r.p99_us, ratio);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20000;
  const std::filesystem::path robots = CGRASP_MOTION_ROBOTS_DIR;
  auto robot = motion::RobotModel::from_yaml(robots / "ur5.yaml");
  auto model = motion::CollisionModel::from_yaml(robots / "ur5.yaml");
  if (!robot.ok() || !model.ok()) {
    std::fprintf(stderr, "cannot load ur5.yaml\n");
    return 1;
  }
  const auto t_scene = Clock::now();
  const motion::OctreeObstacles world = motion::test::cluttered_octree(0.02);
  const double scene_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_scene).count();
  auto checker = motion::CollisionChecker::create(*robot, *model, world);
  if (!checker.ok()) {
    std::fprintf(stderr, "%s\n", checker.status().to_string().c_str());
    return 1;
  }
  motion::test::add_static_obstacles(*checker);
  // The world part alone: the same bodies without self pairs.
  motion::CollisionModel world_only = *model;
  world_only.self_pairs.clear();
  auto world_checker = motion::CollisionChecker::create(*robot, world_only, world);
  motion::test::add_static_obstacles(*world_checker);

  std::mt19937_64 rng(2026);
  std::vector<motion::JointVector> random_states(n);
  for (auto& q : random_states) q = motion::test::random_state(robot->limits(), rng);
  // Free states are the expensive ones (every body runs its whole descent): a planner's
  // accepted samples and motion-validation steps are mostly free.
  std::vector<motion::JointVector> free_states;
  while (static_cast<int>(free_states.size()) < n / 4) {
    const auto q = motion::test::random_state(robot->limits(), rng);
    if (checker->is_valid(q)) free_states.push_back(q);
  }

  std::printf("scene: %zu octree leaves at 2 cm, built in %.0f ms; occupied bounds %.2f x %.2f x %.2f m\n",
              world.octree->getNumLeafNodes(), scene_ms, world.occupied_bounds_W.sizes().x(),
              world.occupied_bounds_W.sizes().y(), world.occupied_bounds_W.sizes().z());
  std::printf("robot: UR5 + Robotiq 2F-85 as %zu bodies (capsules, boxes), %zu self pairs, 2 static obstacles\n\n",
              model->bodies.size(), model->self_pairs.size());
  std::printf(
      "checks/s: states over thread CPU time; median/p99: wall time per check (p99 "
      "includes preemption on a loaded machine)\n\n");
  std::printf(
      "| state set              | method     | states  | free   | checks/s     | median us | p99 us    | speed-up |\n");
  std::printf(
      "|------------------------|------------|---------|--------|--------------|-----------|-----------|----------|\n");
  struct Set {
    const char* name;
    const motion::CollisionChecker* c;
    const std::vector<motion::JointVector>* states;
  };
  const Set sets[] = {{"uniform random", &*checker, &random_states},
                      {"free only", &*checker, &free_states},
                      {"free only, world part", &*world_checker, &free_states}};
  int disagreements = 0;
  for (const Set& s : sets) {
    const Row plain = measure(*s.states, [&](const motion::JointVector& q) { return s.c->is_valid_plain_fcl(q); });
    const Row ours = measure(*s.states, [&](const motion::JointVector& q) { return s.c->is_valid(q); });
    disagreements += std::abs(plain.free_count - ours.free_count);
    print_row(s.name, "plain FCL", s.states->size(), plain, 1.0);
    print_row(s.name, "ours", s.states->size(), ours, ours.checks_per_s / plain.checks_per_s);
  }
  std::printf(
      "\nfree-count differences between the two methods: %d (exactness is tested state by "
      "state in test_motion_collision)\n",
      disagreements);
  std::printf("targets: >= 200000 checks/s and >= 10x plain FCL on one core\n");
  return 0;
}
