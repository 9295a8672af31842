// Reading a file that comes from outside: it must be a regular file (not a FIFO, a device
// such as /dev/zero, or a directory) no larger than the cap of its kind. Each reader of a
// file kind calls this first, so hostile input fails with a clear error instead of an
// unbounded read:
//   /dev/zero: not a regular file (YAML config)
//   big.yaml: 9437184 bytes exceed the 1048576-byte limit (YAML config)
// Loading files is an init-time activity: it allocates and is not real-time safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "cgrasp/lib/result.hpp"

namespace cgrasp::lib {

// Size caps per kind of input file, in bytes. Each is far above the largest real file of its
// kind (configs are a few KiB, the UR5 URDF 17 KiB, a 640x480 ASCII PCD with colour about
// 20 MiB, an OMPL log of 37 planners x 30 runs about 2 MiB).
inline constexpr std::uintmax_t kMaxYamlBytes = 1u << 20;  // configs, MBM scenes
inline constexpr std::uintmax_t kMaxUrdfBytes = 4u << 20;
inline constexpr std::uintmax_t kMaxPcdBytes = 256u << 20;
inline constexpr std::uintmax_t kMaxBenchmarkLogBytes = 64u << 20;  // OMPL benchmark logs
inline constexpr std::uintmax_t kMaxOctreeFileBytes = 1024u << 20;  // OctoMap .bt

// Ok when file is a regular file of at most max_bytes; else kNotFound (no such file),
// kIoError (not a regular file) or kCapacityExceeded (too large). kind names the file's role
// in the message ("YAML config", "URDF", ...).
[[nodiscard]] Status check_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes, const char* kind);

// check_input_file, then the whole content; a file that grows past max_bytes while it is
// read is kCapacityExceeded too.
[[nodiscard]] Result<std::string> read_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes,
                                                  const char* kind);

}  // namespace cgrasp::lib
