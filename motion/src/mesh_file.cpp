#include "cgrasp/motion/mesh_file.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>

#include "cgrasp/lib/input_file.hpp"

namespace cgrasp::motion {
namespace {

using lib::ErrorCode;
using lib::make_error;

constexpr std::size_t kStlHeaderBytes = 84;
constexpr std::size_t kStlFacetBytes = 50;

std::string quoted(std::string_view s) { return std::string(s.substr(0, 64)); }

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// A whole token as a finite double ("+1.5" allowed); false otherwise.
bool parse_number(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

// Whitespace-separated tokens with the line each starts on.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  // The next token, empty at the end; line() is its line.
  std::string_view next() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(begin, pos_ - begin);
  }
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  [[nodiscard]] int line() const { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

lib::Result<TriangleMesh> parse_binary_stl(std::string_view bytes, const std::string& source, std::uint32_t count) {
  if (count > kMaxMeshTriangles) {
    return make_error(ErrorCode::kCapacityExceeded, "%s: binary STL of %u triangles, more than %zu", source.c_str(),
                      count, kMaxMeshTriangles);
  }
  TriangleMesh mesh;
  mesh.vertices_O.reserve(std::size_t{3} * count);
  mesh.triangles.reserve(count);
  for (std::size_t t = 0; t < count; ++t) {
    const std::size_t facet = kStlHeaderBytes + t * kStlFacetBytes;
    for (std::size_t v = 0; v < 3; ++v) {
      lib::Vector3 p;
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t at = facet + 12 + 12 * v + 4 * k;  // after the normal
        std::uint32_t word = 0;
        std::memcpy(&word, bytes.data() + at, 4);
        if constexpr (std::endian::native == std::endian::big) word = __builtin_bswap32(word);
        float f = 0.0f;
        std::memcpy(&f, &word, 4);
        if (!std::isfinite(f)) {
          return make_error(ErrorCode::kParseError, "%s: byte %zu: vertex coordinate is not finite", source.c_str(),
                            at);
        }
        p[static_cast<Eigen::Index>(k)] = f;
      }
      mesh.vertices_O.push_back(p);
    }
    const auto first = static_cast<std::uint32_t>(3 * t);
    mesh.triangles.push_back({first, first + 1, first + 2});
  }
  return mesh;
}

lib::Result<TriangleMesh> parse_ascii_stl(std::string_view text, const std::string& source) {
  Tokens tokens(text);
  TriangleMesh mesh;
  const auto error = [&](std::string_view cause) {
    return make_error(ErrorCode::kParseError, "%s:%d: %.*s", source.c_str(), tokens.line(),
                      static_cast<int>(cause.size()), cause.data());
  };
  const auto expect = [&](std::string_view word) -> bool { return tokens.next() == word; };
  std::string_view token = tokens.next();
  if (token != "solid") return error("expected 'solid'");
  while (token == "solid") {
    tokens.skip_line();  // the solid's name
    for (token = tokens.next(); token == "facet"; token = tokens.next()) {
      if (!expect("normal")) return error("expected 'normal' after 'facet'");
      double n = 0.0;
      for (int k = 0; k < 3; ++k) {
        if (!parse_number(tokens.next(), n)) return error("facet normal: expected a finite number");
      }
      if (!expect("outer") || !expect("loop")) return error("expected 'outer loop'");
      if (mesh.triangles.size() >= kMaxMeshTriangles) {
        return make_error(ErrorCode::kCapacityExceeded, "%s:%d: more than %zu facets", source.c_str(), tokens.line(),
                          kMaxMeshTriangles);
      }
      for (int v = 0; v < 3; ++v) {
        if (!expect("vertex")) return error("expected 'vertex' (a facet has three)");
        lib::Vector3 p;
        for (int k = 0; k < 3; ++k) {
          if (!parse_number(tokens.next(), p[k])) return error("vertex: expected a finite number");
        }
        mesh.vertices_O.push_back(p);
      }
      if (!expect("endloop")) return error("expected 'endloop' after three vertices");
      if (!expect("endfacet")) return error("expected 'endfacet'");
      const auto first = static_cast<std::uint32_t>(mesh.vertices_O.size() - 3);
      mesh.triangles.push_back({first, first + 1, first + 2});
    }
    if (token != "endsolid") {
      return error(token.empty() ? std::string("expected 'facet' or 'endsolid', got the end of the file")
                                 : "expected 'facet' or 'endsolid', got '" + quoted(token) + "'");
    }
    tokens.skip_line();
    token = tokens.next();
  }
  if (!token.empty()) return error("expected 'solid' or the end after 'endsolid', got '" + quoted(token) + "'");
  return mesh;
}

}  // namespace

lib::Result<TriangleMesh> parse_stl(std::string_view bytes, std::string_view source_name) {
  const std::string source(source_name);
  if (bytes.size() >= kStlHeaderBytes) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) count = __builtin_bswap32(count);
    if (kStlHeaderBytes + std::uint64_t{count} * kStlFacetBytes == bytes.size()) {
      return parse_binary_stl(bytes, source, count);
    }
  }
  std::size_t start = 0;
  while (start < bytes.size() && is_space(bytes[start])) ++start;
  const std::string_view head = bytes.substr(start, 6);
  // A binary header may begin with "solid" too; text has no NUL byte.
  if (head.substr(0, 5) == "solid" && (head.size() == 5 || is_space(head[5])) &&
      bytes.find('\0') == std::string_view::npos) {
    return parse_ascii_stl(bytes, source);
  }
  if (bytes.size() >= kStlHeaderBytes) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) count = __builtin_bswap32(count);
    const std::uint64_t counted_bytes = kStlHeaderBytes + std::uint64_t{count} * kStlFacetBytes;
    return make_error(ErrorCode::kParseError,
                      "%s: byte 80: binary STL header counts %u triangles (%llu bytes), the file has %zu bytes; "
                      "nor is it ASCII ('solid')",
                      source.c_str(), count, static_cast<unsigned long long>(counted_bytes), bytes.size());
  }
  return make_error(ErrorCode::kParseError,
                    "%s: byte 0: neither ASCII STL ('solid') nor binary STL (%zu bytes, less than its 84-byte header)",
                    source.c_str(), bytes.size());
}

lib::Result<TriangleMesh> parse_obj(std::string_view text, std::string_view source_name) {
  const std::string source(source_name);
  TriangleMesh mesh;
  int line_number = 0;
  const auto error = [&](ErrorCode code, const std::string& cause) {
    return make_error(code, "%s:%d: %s", source.c_str(), line_number, cause.c_str());
  };
  std::vector<std::string_view> words;
  std::vector<std::uint32_t> face;
  std::size_t pos = 0;
  while (pos < text.size()) {
    ++line_number;
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    line = line.substr(0, std::min(line.find('#'), line.size()));
    words.clear();
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && is_space(line[i])) ++i;
      const std::size_t begin = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      if (i > begin) words.push_back(line.substr(begin, i - begin));
    }
    if (words.empty()) continue;
    const std::string_view key = words[0];
    if (key == "v") {
      if (words.size() != 4 && words.size() != 5 && words.size() != 7) {
        return error(ErrorCode::kParseError, "'v' takes x y z (and a w or an r g b)");
      }
      lib::Vector3 p;
      for (std::size_t k = 1; k < words.size(); ++k) {  // the w or the colour: numbers too
        double value = 0.0;
        if (!parse_number(words[k], value)) {
          return error(ErrorCode::kParseError, "vertex coordinate '" + quoted(words[k]) + "' is not a finite number");
        }
        if (k <= 3) p[static_cast<Eigen::Index>(k - 1)] = value;
      }
      if (mesh.vertices_O.size() >= kMaxMeshVertices) {
        return error(ErrorCode::kCapacityExceeded, "more than " + std::to_string(kMaxMeshVertices) + " vertices");
      }
      mesh.vertices_O.push_back(p);
    } else if (key == "f") {
      if (words.size() < 4) return error(ErrorCode::kParseError, "a face needs three or more vertices");
      face.clear();
      for (std::size_t w = 1; w < words.size(); ++w) {
        const std::string_view ref = words[w].substr(0, std::min(words[w].find('/'), words[w].size()));
        long long index = 0;
        const auto [ptr, ec] = std::from_chars(ref.data(), ref.data() + ref.size(), index);
        if (ec != std::errc() || ptr != ref.data() + ref.size() || ref.empty()) {
          return error(ErrorCode::kParseError, "face vertex '" + quoted(words[w]) + "' is not an index");
        }
        const auto count = static_cast<long long>(mesh.vertices_O.size());
        if (index == 0) return error(ErrorCode::kParseError, "face vertex 0 (OBJ counts from 1)");
        const long long resolved = index > 0 ? index - 1 : count + index;
        if (resolved < 0 || resolved >= count) {
          return error(ErrorCode::kParseError, "face vertex " + std::to_string(index) +
                                                   " names no vertex read so far (" + std::to_string(count) + ")");
        }
        face.push_back(static_cast<std::uint32_t>(resolved));
      }
      if (mesh.triangles.size() + face.size() - 2 > kMaxMeshTriangles) {
        return error(ErrorCode::kCapacityExceeded, "more than " + std::to_string(kMaxMeshTriangles) + " triangles");
      }
      for (std::size_t k = 1; k + 1 < face.size(); ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
    } else if (key == "vt" || key == "vn" || key == "vp" || key == "g" || key == "o" || key == "s" || key == "usemtl" ||
               key == "mtllib" || key == "l" || key == "p") {
      continue;
    } else {
      return error(ErrorCode::kParseError, "unsupported statement '" + quoted(key) + "'");
    }
  }
  return mesh;
}

lib::Result<TriangleMesh> load_mesh_file(const std::filesystem::path& file, double scale) {
  if (!(scale > 0.0 && scale <= kMaxMeshScale)) {
    return make_error(ErrorCode::kInvalidArgument, "%s: mesh scale %g must lie in (0, %g]", file.c_str(), scale,
                      kMaxMeshScale);
  }
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".stl" && extension != ".obj") {
    return make_error(ErrorCode::kInvalidArgument, "%s: not a mesh file (.stl or .obj)", file.c_str());
  }
  CGRASP_ASSIGN_OR_RETURN(const std::string bytes, lib::read_input_file(file, kMaxMeshFileBytes, "mesh"));
  CGRASP_ASSIGN_OR_RETURN(TriangleMesh mesh,
                          extension == ".stl" ? parse_stl(bytes, file.string()) : parse_obj(bytes, file.string()));
  for (std::size_t i = 0; i < mesh.vertices_O.size(); ++i) {
    lib::Vector3& v = mesh.vertices_O[i];
    v *= scale;
    if (!(v.cwiseAbs().maxCoeff() <= kMaxObjectPositionM)) {
      return make_error(ErrorCode::kInvalidArgument, "%s: vertex %zu scaled by %g lies beyond %g m", file.c_str(), i,
                        scale, kMaxObjectPositionM);
    }
  }
  return mesh;
}

}  // namespace cgrasp::motion
