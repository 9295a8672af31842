// Render time of the simulated Xtion per 640x480 frame: median and p99 over 30 frames per
// scene, for 1 and 2 threads, with and without depth noise, against a baseline renderer in the
// same run that tests every pixel ray against the table and every object part with no
// bounding-box or footprint culling (single thread, no noise). Wall time and process CPU time
// (all threads) are both reported: on a shared machine the CPU time is the steadier figure.
//
// Usage: bench_camera_render [frames=30]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cgrasp/hal/camera/simulated_xtion.hpp"
#include "cgrasp/lib/cpu_time.hpp"

namespace {

using namespace cgrasp;
using Clock = std::chrono::steady_clock;

struct Stats {
  double median_ms = 0, p99_ms = 0;
};

Stats summarise(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) {
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * (ms.size() - 1) + 0.5))];
  };
  return {at(0.5), at(0.99)};
}

// Baseline: exact shape tests in each shape's frame for every ray, no culling.
void render_naive(const hal::sim::Scene& scene, const lib::Isometry3& X_WC, std::vector<Eigen::Vector3f>& out) {
  const hal::CameraIntrinsics k;
  std::vector<const hal::sim::PlacedShape*> shapes = {&scene.table()};
  for (const auto& object : scene.objects()) {
    for (const auto& p : object.parts) shapes.push_back(&p);
  }
  std::vector<lib::Isometry3> X_SW;
  for (const auto* s : shapes) X_SW.push_back(s->X_WS().inverse());
  const lib::Vector3 eye = X_WC.translation();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const lib::Vector3 d_C = lib::Vector3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
      const lib::Vector3 d_W = X_WC.linear() * d_C;
      double best = 10.0;
      for (std::size_t i = 0; i < shapes.size(); ++i) {
        best = std::min(best, hal::sim::ray_distance(shapes[i]->shape(), X_SW[i] * eye, X_SW[i].linear() * d_W, best));
      }
      const double z = best * d_C.z();
      out[static_cast<std::size_t>(v) * k.width + u] = z >= k.min_range_m && z <= k.max_range_m
                                                           ? Eigen::Vector3f((d_C * best).cast<float>())
                                                           : Eigen::Vector3f::Constant(std::nanf(""));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
  double load[3] = {0, 0, 0};
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  std::printf("simulated Xtion render, 640x480, %d frames per row; load average %.2f (other jobs share the cores)\n",
              frames, load[0]);
  std::printf("%-11s %-22s %8s %10s %9s %12s %11s\n", "scene", "renderer", "threads", "median_ms", "p99_ms",
              "cpu_med_ms", "vs_baseline");
  for (const char* name : {"mug", "bottle", "wine_glass", "drill", "box"}) {
    auto scene = hal::sim::make_named_scene(name);
    if (!scene.ok()) {
      std::fprintf(stderr, "%s\n", scene.status().to_string().c_str());
      return 1;
    }
    const lib::Isometry3 X_WC = hal::default_camera_pose(*scene);
    std::vector<Eigen::Vector3f> out(640 * 480);
    std::vector<double> ms, cpu;
    for (int i = 0; i < std::max(3, frames / 5); ++i) {  // the baseline is slow: fewer frames
      const auto t0 = Clock::now();
      const double c0 = cgrasp::lib::process_cpu_ms();
      render_naive(*scene, X_WC, out);
      cpu.push_back(cgrasp::lib::process_cpu_ms() - c0);
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    const Stats base = summarise(ms);
    const Stats base_cpu = summarise(cpu);
    std::printf("%-11s %-22s %8d %10.2f %9.2f %12.2f %11s\n", name, "baseline (no culling)", 1, base.median_ms,
                base.p99_ms, base_cpu.median_ms, "1.0x");
    for (double noise : {0.0, 1.425e-3}) {
      for (int threads : {1, 2}) {
        hal::SimulatedXtionConfig c;
        c.X_WC = X_WC;
        c.threads = threads;
        c.noise_coefficient_per_m = noise;
        hal::SimulatedXtion cam(*scene, c);
        if (!cam.configure().ok()) return 1;
        hal::CameraFrame frame;
        if (!cam.read(frame).ok()) return 1;  // warm-up
        ms.clear();
        cpu.clear();
        for (int i = 0; i < frames; ++i) {
          const auto t0 = Clock::now();
          const double c0 = cgrasp::lib::process_cpu_ms();
          if (!cam.read(frame).ok()) return 1;
          cpu.push_back(cgrasp::lib::process_cpu_ms() - c0);
          ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        const Stats s = summarise(ms);
        const Stats s_cpu = summarise(cpu);
        char ratio[32];
        std::snprintf(ratio, sizeof(ratio), "%.1fx", base.median_ms / s.median_ms);
        std::printf("%-11s %-22s %8d %10.2f %9.2f %12.2f %11s\n", name,
                    noise > 0 ? "SimulatedXtion, noise" : "SimulatedXtion, exact", threads, s.median_ms, s.p99_ms,
                    s_cpu.median_ms, ratio);
      }
    }
  }
  return 0;
}
