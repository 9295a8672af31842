// PCD files (PCL's Point Cloud Data format, v0.7): load and save x y z with optional colour.
//
// Frames: points are in the cloud's own frame (the camera's for a single-view capture);
// PcdCloud::viewpoint is the header's VIEWPOINT, the pose of the sensor in that frame
// (X_cloud,sensor). Units are whatever the file holds (metres for every cloud cgrasp uses).
//
// load_pcd parses the header itself and checks every size before touching the data, so a
// garbage, truncated or inconsistent file is a kParseError naming the file and the fault, never
// a crash or an out-of-bounds read. Supported: DATA ascii, binary and binary_compressed (LZF);
// fields x y z of type F (4 or 8 bytes) plus optional rgb / rgba (float-packed F4 or U4/I4)
// and an optional integer label (U/I of 1, 2 or 4 bytes: per-point segment ids, as in
// labelled datasets); other fields are skipped. NaN points are kept, so organized clouds keep their holes.
// DATA ascii holds one point per line with exactly the values FIELDS and COUNT declare, no
// more lines than POINTS, integers within their type; the declared size must fit the file
// before anything is allocated for it, and binary data must end where the declared points do
// (or within the 4096-byte page that a writer may pad the file to).
// The VIEWPOINT quaternion must be of unit norm (1e-3) and its position within 1000 m of the
// cloud's origin.
//
// Real-time safety: both functions allocate and do file I/O; call them at init or offline.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::hal {

struct PcdCloud {
  std::vector<Eigen::Vector3f> points;  // row-major for organized clouds, NaN for holes
  std::vector<std::uint32_t> rgb;       // 0xRRGGBB per point; empty if the file has no colour
  std::vector<std::uint32_t> labels;    // per point; empty if the file has no label field
  int width = 0;
  int height = 0;                                         // 1 = unorganized
  lib::Isometry3 viewpoint = lib::Isometry3::Identity();  // sensor pose in the cloud frame

  [[nodiscard]] bool organized() const noexcept { return height > 1; }
};

// kNotFound when the file does not exist, kIoError when it cannot be read, kParseError when it
// is not a PCD, its header is malformed or inconsistent, it lacks x/y/z, or its data is
// truncated or corrupt.
[[nodiscard]] lib::Result<PcdCloud> load_pcd(const std::filesystem::path& file);

// Writes a binary PCD (fields x y z, plus rgb as PCL's float-packed colour when rgb is not
// empty) readable by pcl_viewer and CloudCompare. width 0 means points.size() x 1 (unorganized).
// kInvalidArgument when width * height != points.size(), rgb is neither empty nor one per
// point, or the viewpoint is not finite or lies beyond 1000 m; kIoError when the file cannot
// be written.
[[nodiscard]] lib::Status save_pcd(const std::filesystem::path& file, std::span<const Eigen::Vector3f> points,
                                   std::span<const std::uint32_t> rgb, int width = 0, int height = 1,
                                   const lib::Isometry3& viewpoint = lib::Isometry3::Identity());

}  // namespace cgrasp::hal
