// `cgrasp info`: what this build is and what it was built with.
#include <fcl/config.h>
#include <octomap/octomap.h>
#include <ompl/config.h>
#include <pcl/pcl_config.h>
#include <sys/utsname.h>
#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "cli_output.hpp"
#include "command_registry.hpp"

namespace {

nlohmann::json build_info() {
  utsname machine{};
  uname(&machine);
  return {
      {"status", "ok"},
      {"version", CGRASP_VERSION},
      {"compiler", __VERSION__},
      {"cxx_standard", __cplusplus},
      {"machine",
       {{"arch", machine.machine},
        {"kernel", machine.release},
        {"hardware_threads", std::thread::hardware_concurrency()}}},
      {"dependencies",
       {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                      std::to_string(EIGEN_MINOR_VERSION)},
        {"pcl", PCL_VERSION_PRETTY},
        {"octomap", std::to_string(OCTOMAP_MAJOR_VERSION) + "." + std::to_string(OCTOMAP_MINOR_VERSION) + "." +
                        std::to_string(OCTOMAP_PATCH_VERSION)},
        {"fcl", FCL_VERSION},
        {"ompl", std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                     std::to_string(OMPL_PATCH_VERSION)}}},
  };
}

const cgrasp::app::CommandRegistration kInfo{
    "info", [](CLI::App& root) {
      auto* cmd = root.add_subcommand("info", "Print the build: version, compiler, dependencies, machine");
      auto json = std::make_shared<bool>(false);
      cmd->add_flag("--json", *json, "Print as JSON on stdout");
      cmd->callback([json] {
        const nlohmann::json info = build_info();
        if (*json) {
          cgrasp::app::print_json(info);
          return;
        }
        std::printf("cgrasp %s (%s, C++ %ld) on %s, %u hardware threads\n", CGRASP_VERSION, __VERSION__,
                    static_cast<long>(__cplusplus), info["machine"]["arch"].get<std::string>().c_str(),
                    std::thread::hardware_concurrency());
        for (const auto& [name, version] : info["dependencies"].items()) {
          std::printf("  %-8s %s\n", name.c_str(), version.get<std::string>().c_str());
        }
      });
    }};

}  // namespace
