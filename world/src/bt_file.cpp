#include "bt_file.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "cgrasp/lib/input_file.hpp"

namespace cgrasp::world::detail {
namespace {

using lib::ErrorCode;

constexpr const char* kFirstLine = "# Octomap OcTree binary file";
constexpr int kMaxDepth = 16;

struct Walk {
  const std::vector<char>& bytes;
  std::size_t pos;
  std::size_t nodes = 1;  // the root
  std::size_t inner = 0;
  bool truncated = false;
  bool too_deep = false;

  // Reads the node at `depth` (its two child-code bytes, then its inner children in order).
  void node(int depth) {
    if (truncated || too_deep) return;
    if (pos + 2 > bytes.size()) {
      truncated = true;
      return;
    }
    const unsigned codes = static_cast<unsigned char>(bytes[pos]) | (static_cast<unsigned char>(bytes[pos + 1]) << 8);
    pos += 2;
    bool has_children = false;
    unsigned inner_children = 0;
    for (unsigned i = 0; i < 8; ++i) {
      const unsigned code = (codes >> (2 * i)) & 3u;  // bit 2i and 2i+1 as OctoMap's bitsets
      if (code == 0) continue;
      has_children = true;
      ++nodes;
      if (code == 3) inner_children |= 1u << i;
    }
    if (has_children) ++inner;
    if (inner_children != 0 && depth + 1 >= kMaxDepth) {
      too_deep = true;
      return;
    }
    for (unsigned i = 0; i < 8; ++i) {
      if (inner_children & (1u << i)) node(depth + 1);
    }
  }
};

}  // namespace

lib::Result<BtSummary> check_bt_file(const std::filesystem::path& file) {
  CGRASP_RETURN_IF_ERROR(lib::check_input_file(file, lib::kMaxOctreeFileBytes, "OctoMap .bt file"));
  std::ifstream in(file, std::ios::binary);
  if (!in) return lib::make_error(ErrorCode::kIoError, "%s: cannot open", file.c_str());
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return lib::make_error(ErrorCode::kIoError, "%s: read failed", file.c_str());

  std::size_t pos = 0;
  const auto next_line = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    std::size_t end = pos;
    while (end < bytes.size() && bytes[end] != '\n') ++end;
    line.assign(bytes.data() + pos, end - pos);
    pos = end < bytes.size() ? end + 1 : end;
    return true;
  };
  std::string line;
  if (!next_line(line) || line.rfind(kFirstLine, 0) != 0)
    return lib::make_error(ErrorCode::kParseError, "%s: not an OctoMap .bt file (first line is not '%s')", file.c_str(),
                           kFirstLine);
  std::string id;
  double resolution = -1.0;
  long long size = -1;
  bool data = false;
  while (!data && next_line(line)) {
    std::istringstream fields(line);
    std::string keyword;
    if (!(fields >> keyword) || keyword[0] == '#') continue;
    if (keyword == "data") {
      data = true;
    } else if (keyword == "id") {
      fields >> id;
    } else if (keyword == "res") {
      if (!(fields >> resolution)) resolution = -1.0;
    } else if (keyword == "size") {
      if (!(fields >> size)) size = -1;
    }
  }
  if (!data)
    return lib::make_error(ErrorCode::kParseError, "%s: .bt header has no 'data' line (truncated?)", file.c_str());
  if (id != "OcTree")
    return lib::make_error(ErrorCode::kParseError, "%s: .bt holds tree type '%s', expected OcTree", file.c_str(),
                           id.c_str());
  if (!std::isfinite(resolution) || resolution <= 0.0)
    return lib::make_error(ErrorCode::kParseError, "%s: .bt header has no valid 'res'", file.c_str());
  if (size < 0) return lib::make_error(ErrorCode::kParseError, "%s: .bt header has no valid 'size'", file.c_str());

  BtSummary summary;
  summary.resolution_m = resolution;
  if (size == 0) return summary;
  Walk walk{bytes, pos};
  walk.node(0);
  if (walk.truncated)
    return lib::make_error(ErrorCode::kParseError, "%s: .bt data truncated after %zu of %lld nodes", file.c_str(),
                           walk.nodes, size);
  if (walk.too_deep)
    return lib::make_error(ErrorCode::kParseError, "%s: .bt data nests deeper than 16 levels", file.c_str());
  if (walk.nodes != static_cast<std::size_t>(size))
    return lib::make_error(ErrorCode::kParseError, "%s: .bt data holds %zu nodes, header says %lld", file.c_str(),
                           walk.nodes, size);
  summary.nodes = walk.nodes;
  summary.inner_nodes = walk.inner;
  return summary;
}

}  // namespace cgrasp::world::detail
