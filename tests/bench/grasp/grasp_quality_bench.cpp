// Quality of the C-shape grasps on ground truth: seeded simulated Xtion frames of every object
// kind (random pose, size and camera), the planner on the camera-frame cloud, and each returned
// grasp checked against the full true object (hidden side included):
//   valid     = the nominal hand (not inflated) holds no surface sample of the object and none of
//               its solid's samples lies inside the object, at least 15 surface samples lie
//               between the fingers (inside the inner cylinder's slab), and the approach points
//               away from the camera (reachable from the camera side);
//   table ok  = additionally no sample of the hand lies below the table top (reported apart).
// Three settings run on the same frames: the paper's largest sigma, the smallest sigma, and
// the largest without the table-plane test (the paper leaves the table to the arm's planner). Every scene is sized
// within the hand's range (widths 40-80 mm < 110 mm opening), so every scene is counted as admitting a grasp.
//
//   bench_grasp_quality [scenes_per_kind=20]
//   env: CGRASP_BENCH_KIND=kind, CGRASP_BENCH_VERBOSE=1 (each failure's reason),
//        CGRASP_BENCH_SIDE_VARIANCE_M=v, CGRASP_BENCH_POSES=1 (one line per plan with the outcome,
//        grasp position, quaternion and sigma: diff two builds' output to check that a speed-up
//        leaves every grasp unchanged)
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "cgrasp/grasp/c_shape.hpp"
#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/lib/stage_stats.hpp"
#include "sim_frame.hpp"

namespace {

using namespace cgrasp;

struct Tally {
  int scenes = 0, returned = 0, valid = 0, table_ok = 0, collide = 0, not_between = 0, unreachable = 0;
  int alternatives = 0, alternatives_valid = 0, alternatives_table_ok = 0;  // ranked[1..]
  std::map<std::string, int> failures;
  std::vector<double> total_ms;
};

// Samples of the nominal hand's solid (eq. 1 plus the body and wrist) in G, on a 3 mm grid.
std::vector<Eigen::Vector3f> hand_solid(const grasp::CShape& s) {
  std::vector<Eigen::Vector3f> out;
  const float step = 0.003f;
  for (float x = -s.half_x_m(); x <= s.half_x_m() + 1e-6f; x += step) {
    for (float y = -s.half_y_m(); y <= s.half_y_m(); y += step) {
      for (float z = -s.back_m(); z <= s.r2_m; z += step) {
        if (s.collides(x, y, z)) out.emplace_back(x, y, z);
      }
    }
  }
  return out;
}

void print(const char* title, const std::map<std::string, Tally>& by_kind) {
  std::printf("\n%s\n%-12s %6s %9s %7s %9s %8s %9s %9s  %s\n", title, "kind", "scenes", "returned", "valid", "table ok",
              "collide", "between", "reach", "no-grasp reasons");
  Tally all;
  for (const auto& [kind, t] : by_kind) {
    std::string reasons;
    for (const auto& [r, n] : t.failures) reasons += r + " " + std::to_string(n) + "  ";
    std::printf("%-12s %6d %8.1f%% %6.1f%% %8.1f%% %8d %9d %9d  %s\n", kind.c_str(), t.scenes,
                100.0 * t.returned / t.scenes, t.returned ? 100.0 * t.valid / t.returned : 0.0,
                t.returned ? 100.0 * t.table_ok / t.returned : 0.0, t.collide, t.not_between, t.unreachable,
                reasons.c_str());
    all.scenes += t.scenes, all.returned += t.returned, all.valid += t.valid, all.table_ok += t.table_ok;
    all.collide += t.collide, all.not_between += t.not_between, all.unreachable += t.unreachable;
    all.alternatives += t.alternatives, all.alternatives_valid += t.alternatives_valid;
    all.alternatives_table_ok += t.alternatives_table_ok;
    all.total_ms.insert(all.total_ms.end(), t.total_ms.begin(), t.total_ms.end());
  }
  std::sort(all.total_ms.begin(), all.total_ms.end());
  std::printf("%-12s %6d %8.1f%% %6.1f%% %8.1f%% %8d %9d %9d  (valid %% of returned grasps; returned %% of scenes)\n",
              "ALL", all.scenes, 100.0 * all.returned / all.scenes,
              all.returned ? 100.0 * all.valid / all.returned : 0.0,
              all.returned ? 100.0 * all.table_ok / all.returned : 0.0, all.collide, all.not_between, all.unreachable);
  std::printf(
      "ranked alternatives (ranked[1..]): %d, %.1f per returned grasp, %.1f%% valid, %.1f%% valid and clear of the "
      "table\n",
      all.alternatives, all.returned ? static_cast<double>(all.alternatives) / all.returned : 0.0,
      all.alternatives ? 100.0 * all.alternatives_valid / all.alternatives : 0.0,
      all.alternatives ? 100.0 * all.alternatives_table_ok / all.alternatives : 0.0);
  std::printf("valid grasps per scene: %.1f%%; plan() total median %.2f ms, p99 %.2f ms (first call per scene)\n",
              100.0 * all.valid / all.scenes, lib::quantile_of_sorted(all.total_ms.data(), all.total_ms.size(), 0.5),
              lib::quantile_of_sorted(all.total_ms.data(), all.total_ms.size(), 0.99));
}

}  // namespace

int main(int argc, char** argv) {
  const int per_kind = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  grasp::GraspConfig largest, smallest, no_table;
  smallest.sigma_preference = grasp::SigmaPreference::kSmallest;
  no_table.avoid_planes = false;
  // Sensitivity to the III.H threshold, which the paper does not give: CGRASP_BENCH_SIDE_VARIANCE_M.
  if (const char* v = std::getenv("CGRASP_BENCH_SIDE_VARIANCE_M"); v != nullptr) {
    largest.max_side_variance_m = smallest.max_side_variance_m = no_table.max_side_variance_m = std::atof(v);
  }
  auto p_largest = grasp::GraspPlanner::create(largest);
  auto p_smallest = grasp::GraspPlanner::create(smallest);
  auto p_no_table = grasp::GraspPlanner::create(no_table);
  if (!p_largest.ok() || !p_smallest.ok() || !p_no_table.ok()) {
    std::printf("create failed\n");
    return 1;
  }
  const grasp::CShape nominal = grasp::CShape::from(largest.gripper);
  const std::vector<Eigen::Vector3f> solid_G = hand_solid(nominal);
  std::map<std::string, Tally> t_largest, t_smallest, t_no_table;
  std::vector<Eigen::Vector3f> surface_W;
  int kind_index = 0;
  // CGRASP_BENCH_KIND=sphere runs one kind only (same seeds as in the full run).
  const char* only_kind = std::getenv("CGRASP_BENCH_KIND");
  for (hal::sim::ObjectKind kind : hal::sim::kAllObjectKinds) {
    const std::string name(hal::sim::to_string(kind));
    if (only_kind != nullptr && name != only_kind) {
      ++kind_index;
      continue;
    }
    for (int i = 0; i < per_kind; ++i) {
      const std::uint64_t seed = 1000u * static_cast<std::uint64_t>(kind_index) + static_cast<std::uint64_t>(i) + 1;
      auto scene = hal::sim::make_scene(kind, seed);
      if (!scene.ok()) {
        std::printf("scene %s %llu: %s\n", name.c_str(), static_cast<unsigned long long>(seed),
                    scene.status().to_string().c_str());
        continue;
      }
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> dist(0.7, 0.9), elev(0.5, 1.05), azim(M_PI - 0.6, M_PI + 0.6);
      const hal::sim::Aabb& b = scene->object_bounds_W();
      const lib::Vector3 centre = b.center();
      auto X_WC = hal::orbit_camera(centre, dist(rng), elev(rng), azim(rng));
      if (!X_WC.ok()) continue;
      auto frame = bench::render(*scene, *X_WC, seed);
      if (!frame) continue;
      scene->objects().front().sample_surface(4000, seed, surface_W);
      grasp::GraspInput in;
      in.points_F = frame->points_C;
      in.width = 640;
      in.height = 480;
      in.p_camera_F = lib::Vector3::Zero();
      for (auto* pair : {&t_largest, &t_smallest, &t_no_table}) {
        auto& planner = pair == &t_largest ? *p_largest : pair == &t_smallest ? *p_smallest : *p_no_table;
        Tally& t = (*pair)[name];
        ++t.scenes;
        auto r = planner->plan(in, lib::Deadline::after(std::chrono::seconds(1)));
        t.total_ms.push_back(planner->last().times.total_ms);
        if (std::getenv("CGRASP_BENCH_POSES") != nullptr) {
          const char* setting = pair == &t_largest ? "largest" : pair == &t_smallest ? "smallest" : "no_table";
          if (r.ok()) {
            const lib::Vector3 p = r->grasp.X_FG.translation();
            const Eigen::Quaterniond q(r->grasp.X_FG.linear());
            std::printf("pose %s %s %llu grasp %.6f %.6f %.6f %.5f %.5f %.5f %.5f sigma %.5f ranked %zu\n", setting,
                        name.c_str(), static_cast<unsigned long long>(seed), p.x(), p.y(), p.z(), q.x(), q.y(), q.z(),
                        q.w(), r->grasp.score_sigma, r->ranked.size());
          } else {
            std::printf("pose %s %s %llu %s\n", setting, name.c_str(), static_cast<unsigned long long>(seed),
                        std::string(lib::to_string(r.status().code())).c_str());
          }
        }
        if (!r.ok()) {
          ++t.failures[std::string(lib::to_string(r.status().code()))];
          if (std::getenv("CGRASP_BENCH_VERBOSE") != nullptr) {
            std::printf("  %s seed %llu (%.0f x %.0f x %.0f mm): %s\n", name.c_str(),
                        static_cast<unsigned long long>(seed), 1e3 * b.sizes().x(), 1e3 * b.sizes().y(),
                        1e3 * b.sizes().z(), r.status().to_string().c_str());
          }
          continue;
        }
        ++t.returned;
        // The checks of the header comment, for one grasp in the camera frame.
        auto check = [&](const grasp::Grasp& g, bool& collide, int& between, bool& reachable, bool& table_hit) {
          const lib::Isometry3 X_WG = frame->X_WC * g.X_FG;
          const Eigen::Isometry3f X_GW = X_WG.inverse().cast<float>();
          collide = false;
          between = 0;
          for (const auto& p_W : surface_W) {
            const Eigen::Vector3f p = X_GW * p_W;
            collide = collide || nominal.collides(p.x(), p.y(), p.z());
            between += nominal.envelops(p.x(), p.y(), p.z());
          }
          table_hit = false;
          const Eigen::Isometry3f X_WGf = X_WG.cast<float>();
          for (const auto& s_G : solid_G) {
            const Eigen::Vector3f s_W = X_WGf * s_G;
            if (!collide && scene->object_contains(s_W.cast<double>())) collide = true;
            if (s_W.z() < scene->table_top_z_m()) table_hit = true;
          }
          const lib::Vector3 approach_W = frame->X_WC.linear() * g.approach_F;
          reachable = approach_W.dot(X_WG.translation() - frame->X_WC.translation()) > 0.0;
          return !collide && between >= 15 && reachable;
        };
        bool collide = false, reachable = false, table_hit = false;
        int between = 0;
        const bool valid = check(r->grasp, collide, between, reachable, table_hit);
        t.collide += collide;
        t.not_between += between < 15;
        t.unreachable += !reachable;
        t.valid += valid;
        t.table_ok += valid && !table_hit;
        // The ranked alternatives (GraspResult::ranked) under the same checks.
        for (std::size_t k = 1; k < r->ranked.size(); ++k) {
          bool c2 = false, re2 = false, th2 = false;
          int b2 = 0;
          const bool v2 = check(r->ranked[k], c2, b2, re2, th2);
          ++t.alternatives;
          t.alternatives_valid += v2;
          t.alternatives_table_ok += v2 && !th2;
        }
      }
    }
    ++kind_index;
  }
  std::printf(
      "C-shape grasp quality on %d seeded simulated scenes per kind (gripper %s, Xtion noise, camera 0.7-0.9 m, 29-60 "
      "deg,"
      " side variance threshold %.3f m)\n",
      per_kind, largest.gripper.name.c_str(), largest.max_side_variance_m);
  print("force balance: largest sigma wins (the paper, III.I)", t_largest);
  print("force balance: smallest sigma wins (sides parallel to the C-shape axis)", t_smallest);
  print("largest sigma, table planes not avoided (the paper's search; 'table ok' shows the cost)", t_no_table);
  return 0;
}
