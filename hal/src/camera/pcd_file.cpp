#include "cgrasp/hal/camera/pcd_file.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include "cgrasp/lib/input_file.hpp"
#include "lzf.hpp"

namespace cgrasp::hal {
namespace {

using lib::ErrorCode;

// Garbage headers must not trigger huge allocations: no capture cgrasp handles comes near
// these, and LZF cannot compress better than about 100:1.
constexpr std::uint64_t kMaxPoints = std::uint64_t{1} << 28;
constexpr std::uint64_t kMaxLzfRatio = 128;
constexpr std::size_t kMaxFields = 64;
// A sensor in any frame of a work cell, a building or a mapped site sits within this of its origin.
constexpr double kMaxViewpointOffsetM = 1000.0;
constexpr std::size_t kPagePaddingBytes = 4096;

struct Field {
  std::string name;
  int size = 0;
  char type = 0;
  int count = 1;
  std::size_t offset = 0;  // bytes from the start of a point (binary) or of the field block
};

enum class DataKind { kAscii, kBinary, kBinaryCompressed };

struct Header {
  std::vector<Field> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t points = 0;
  bool has_points = false;
  bool has_width = false;
  bool has_height = false;
  lib::Isometry3 viewpoint = lib::Isometry3::Identity();
  DataKind data = DataKind::kAscii;
  std::size_t data_offset = 0;
  std::size_t point_bytes = 0;
};

std::string file_name(const std::filesystem::path& p) { return p.string(); }

lib::Status parse_error(const std::filesystem::path& file, const std::string& what) {
  return lib::make_error(ErrorCode::kParseError, "%s: %s", file_name(file).c_str(), what.c_str());
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

template <typename T>
bool parse_number(std::string_view s, T& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// The per-field lines of a header, kept until the DATA line so they can be checked against
// each other in whatever order the file lists them.
struct FieldLines {
  std::vector<int> sizes;
  std::vector<char> types;
  std::vector<int> counts;
  bool has_fields = false;
};

using Words = std::vector<std::string_view>;

bool is_known_keyword(std::string_view key) {
  return key == "VERSION" || key == "FIELDS" || key == "SIZE" || key == "TYPE" || key == "COUNT" || key == "WIDTH" ||
         key == "HEIGHT" || key == "POINTS" || key == "VIEWPOINT" || key == "DATA";
}

// Each parse_*_line returns nullptr when the line is good, otherwise what is wrong with it;
// words[0] is the keyword.
const char* parse_fields_line(const Words& words, Header& h, FieldLines& lines) {
  const std::size_t n = words.size() - 1;
  if (n == 0 || n > kMaxFields) return "expected 1 to 64 field names";
  h.fields.clear();
  for (std::size_t i = 1; i <= n; ++i) h.fields.push_back(Field{std::string(words[i]), 0, 0, 1, 0});
  lines.has_fields = true;
  return nullptr;
}

const char* parse_size_line(const Words& words, FieldLines& lines) {
  lines.sizes.clear();
  for (std::size_t i = 1; i < words.size(); ++i) {
    int s = 0;
    if (!parse_number(words[i], s) || (s != 1 && s != 2 && s != 4 && s != 8)) return "sizes must be 1, 2, 4 or 8";
    lines.sizes.push_back(s);
  }
  return nullptr;
}

const char* parse_type_line(const Words& words, FieldLines& lines) {
  lines.types.clear();
  for (std::size_t i = 1; i < words.size(); ++i) {
    if (words[i].size() != 1 || std::string_view("FUI").find(words[i][0]) == std::string_view::npos) {
      return "types must be F, U or I";
    }
    lines.types.push_back(words[i][0]);
  }
  return nullptr;
}

const char* parse_count_line(const Words& words, FieldLines& lines) {
  lines.counts.clear();
  for (std::size_t i = 1; i < words.size(); ++i) {
    int c = 0;
    if (!parse_number(words[i], c) || c < 1 || c > 4096) return "counts must be 1 to 4096";
    lines.counts.push_back(c);
  }
  return nullptr;
}

// WIDTH, HEIGHT or POINTS.
const char* parse_extent_line(const Words& words, Header& h) {
  std::uint64_t v = 0;
  if (words.size() != 2 || !parse_number(words[1], v) || v > kMaxPoints) return "expected one count below 2^28";
  const std::string_view key = words[0];
  if (key == "WIDTH") {
    h.width = v;
    h.has_width = true;
  } else if (key == "HEIGHT") {
    h.height = v;
    h.has_height = true;
  } else {
    h.points = v;
    h.has_points = true;
  }
  return nullptr;
}

const char* parse_viewpoint_line(const Words& words, Header& h) {
  double v[7];
  if (words.size() != 8) return "expected tx ty tz qw qx qy qz";
  for (int i = 0; i < 7; ++i) {
    if (!parse_number(words[static_cast<std::size_t>(i) + 1], v[i]) || !std::isfinite(v[i])) {
      return "values must be finite numbers";
    }
  }
  if (std::abs(v[0]) > kMaxViewpointOffsetM || std::abs(v[1]) > kMaxViewpointOffsetM ||
      std::abs(v[2]) > kMaxViewpointOffsetM) {
    return "position tx ty tz lies beyond 1000 m of the cloud's origin";
  }
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  // Writers print a unit quaternion to 6 or more digits; anything further off is not a rotation.
  if (std::abs(q.norm() - 1.0) > 1e-3) return "quaternion qw qx qy qz is not of unit norm";
  q.normalize();
  h.viewpoint = lib::Isometry3::Identity();
  h.viewpoint.linear() = q.toRotationMatrix();
  h.viewpoint.translation() = lib::Vector3(v[0], v[1], v[2]);
  return nullptr;
}

const char* parse_data_line(const Words& words, Header& h) {
  constexpr const char* kExpected = "expected ascii, binary or binary_compressed";
  if (words.size() != 2) return kExpected;
  if (words[1] == "ascii") {
    h.data = DataKind::kAscii;
  } else if (words[1] == "binary") {
    h.data = DataKind::kBinary;
  } else if (words[1] == "binary_compressed") {
    h.data = DataKind::kBinaryCompressed;
  } else {
    return kExpected;
  }
  return nullptr;
}

const char* parse_keyword_line(const Words& words, Header& h, FieldLines& lines) {
  const std::string_view key = words[0];
  if (key == "VERSION") return nullptr;
  if (key == "FIELDS") return parse_fields_line(words, h, lines);
  if (key == "SIZE") return parse_size_line(words, lines);
  if (key == "TYPE") return parse_type_line(words, lines);
  if (key == "COUNT") return parse_count_line(words, lines);
  if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") return parse_extent_line(words, h);
  if (key == "VIEWPOINT") return parse_viewpoint_line(words, h);
  return parse_data_line(words, h);
}

// Checks the per-field lines and the extents against each other and lays the fields out.
lib::Status finish_header(const std::filesystem::path& file, const FieldLines& lines, Header& h) {
  if (!lines.has_fields) return parse_error(file, "header has no FIELDS line");
  const std::size_t nf = h.fields.size();
  if (lines.sizes.size() != nf || lines.types.size() != nf) {
    return parse_error(file, "FIELDS, SIZE and TYPE lines list different numbers of entries");
  }
  if (!lines.counts.empty() && lines.counts.size() != nf) return parse_error(file, "COUNT and FIELDS lengths differ");
  if (!h.has_width) return parse_error(file, "header has no WIDTH");
  if (!h.has_height) h.height = 1;
  if (h.width * h.height > kMaxPoints) return parse_error(file, "WIDTH x HEIGHT too large");
  if (h.has_points && h.points != h.width * h.height) {
    return parse_error(
        file, "POINTS " + std::to_string(h.points) + " != WIDTH x HEIGHT " + std::to_string(h.width * h.height));
  }
  h.points = h.width * h.height;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    Field& f = h.fields[i];
    f.size = lines.sizes[i];
    f.type = lines.types[i];
    f.count = lines.counts.empty() ? 1 : lines.counts[i];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      return parse_error(file, "float field " + f.name + " is not 4 or 8 bytes");
    f.offset = offset;
    offset += static_cast<std::size_t>(f.size) * static_cast<std::size_t>(f.count);
  }
  h.point_bytes = offset;
  return lib::Status::ok_status();
}

// Parses the header up to and including the DATA line; checks it is self-consistent.
lib::Status parse_header(const std::filesystem::path& file, std::string_view text, Header& h) {
  FieldLines lines;
  bool seen_keyword = false;
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = std::min(end + 1, text.size());
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    const Words words = split_words(line);
    if (words.empty()) continue;
    const std::string_view key = words[0];
    if (!is_known_keyword(key) && !seen_keyword) return parse_error(file, "not a PCD file (no PCD header)");
    const char* what = is_known_keyword(key) ? parse_keyword_line(words, h, lines) : "unknown header keyword";
    if (what != nullptr) {
      return parse_error(
          file, "header line " + std::to_string(line_number) + " (" + std::string(key.substr(0, 32)) + "): " + what);
    }
    seen_keyword = true;
    if (key == "DATA") {
      h.data_offset = pos;
      return finish_header(file, lines, h);
    }
  }
  return parse_error(file, "not a PCD file or header incomplete: no DATA line");
}

const Field* find_field(const Header& h, std::string_view name) {
  for (const Field& f : h.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

float read_coordinate(const std::uint8_t* p, int size) {
  if (size == 8) {
    double d;
    std::memcpy(&d, p, 8);
    return static_cast<float>(d);
  }
  float f;
  std::memcpy(&f, p, 4);
  return f;
}

std::uint32_t read_label(const std::uint8_t* p, int size) {
  if (size == 1) return p[0];
  if (size == 2) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

std::uint32_t read_colour(const std::uint8_t* p) {
  std::uint32_t c;
  std::memcpy(&c, p, 4);  // float-packed and integer colours share the same bits
  return c & 0xFFFFFFu;
}

struct Layout {
  const Field* xyz[3] = {nullptr, nullptr, nullptr};
  const Field* colour = nullptr;
  const Field* label = nullptr;
};

lib::Status find_layout(const std::filesystem::path& file, const Header& h, Layout& layout) {
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    layout.xyz[i] = find_field(h, names[i]);
    if (layout.xyz[i] == nullptr) return parse_error(file, std::string("no ") + names[i] + " field (need x y z)");
    if (layout.xyz[i]->type != 'F') return parse_error(file, std::string("field ") + names[i] + " is not a float");
  }
  layout.colour = find_field(h, "rgb");
  if (layout.colour == nullptr) layout.colour = find_field(h, "rgba");
  if (layout.colour != nullptr && layout.colour->size != 4) {
    return parse_error(file, "colour field " + layout.colour->name + " is not 4 bytes");
  }
  layout.label = find_field(h, "label");
  if (layout.label != nullptr && (layout.label->type == 'F' || layout.label->size > 4)) {
    return parse_error(file, "label field is not an integer of 1, 2 or 4 bytes");
  }
  return lib::Status::ok_status();
}

// Point-interleaved data (binary, and binary_compressed once de-interleaved per field).
// field_stride is the distance between the same field of consecutive points; block_start the
// start of a field's values relative to base (point-major: offset; field-major: offset*points).
void decode_fixed(const Header& h, const Layout& layout, const std::uint8_t* base, bool field_major, PcdCloud& cloud) {
  const std::size_t n = h.points;
  const auto locate = [&](const Field& f, std::size_t i) {
    if (field_major) return base + f.offset * n + i * static_cast<std::size_t>(f.size * f.count);
    return base + i * h.point_bytes + f.offset;
  };
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points[i] = Eigen::Vector3f(read_coordinate(locate(*layout.xyz[0], i), layout.xyz[0]->size),
                                      read_coordinate(locate(*layout.xyz[1], i), layout.xyz[1]->size),
                                      read_coordinate(locate(*layout.xyz[2], i), layout.xyz[2]->size));
    if (layout.colour != nullptr) cloud.rgb[i] = read_colour(locate(*layout.colour, i));
    if (layout.label != nullptr) cloud.labels[i] = read_label(locate(*layout.label, i), layout.label->size);
  }
}

// Every value needs a character and a separator: a header that declares more values than the
// data could hold is refused before anything is allocated for them.
bool ascii_can_hold(const Header& h, std::size_t data_bytes) {
  std::size_t tokens_per_point = 0;
  for (const Field& f : h.fields) tokens_per_point += static_cast<std::size_t>(f.count);
  return h.points * tokens_per_point <= data_bytes / 2 + 1;
}

// An integer field's value fits its declared type (U1 0..255, I2 -32768..32767, ...).
bool integer_fits(const Field& f, std::int64_t v) {
  const int bits = 8 * f.size;
  if (f.type == 'U') return v >= 0 && (bits >= 64 || v < (std::int64_t{1} << bits));
  if (bits >= 64) return true;
  return v >= -(std::int64_t{1} << (bits - 1)) && v < (std::int64_t{1} << (bits - 1));
}

// One point per line, each line exactly the values FIELDS and COUNT declare (a short or long
// line would shift every later value into the wrong field); blank lines are skipped.
// first_line is the file's line number of the first data line.
lib::Status decode_ascii(const std::filesystem::path& file, const Header& h, const Layout& layout,
                         std::string_view text, int first_line, PcdCloud& cloud) {
  std::size_t tokens_per_point = 0;
  for (const Field& f : h.fields) tokens_per_point += static_cast<std::size_t>(f.count);
  std::size_t pos = 0;
  std::size_t i = 0;
  for (int line_number = first_line; pos < text.size(); ++line_number) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const Words tokens = split_words(line);
    if (tokens.empty()) continue;
    const std::string where = "data line " + std::to_string(line_number) + " (point " + std::to_string(i) + ")";
    if (i == h.points) {
      return parse_error(file, where + ": more data than the " + std::to_string(h.points) + " points declared");
    }
    if (tokens.size() != tokens_per_point) {
      return parse_error(file, where + " has " + std::to_string(tokens.size()) + " values, FIELDS and COUNT declare " +
                                   std::to_string(tokens_per_point));
    }
    float xyz[3] = {0.0f, 0.0f, 0.0f};
    std::size_t t = 0;
    for (const Field& f : h.fields) {
      const std::string_view token = tokens[t];
      t += static_cast<std::size_t>(f.count);
      double value = 0.0;
      std::int64_t integer = 0;
      std::uint32_t bits = 0;
      bool parsed = false;
      if (f.type == 'F') {
        parsed = parse_number(token, value);
        if (!parsed && (token == "nan" || token == "NaN" || token == "-nan")) {
          value = std::numeric_limits<double>::quiet_NaN();
          parsed = true;
        }
        bits = std::bit_cast<std::uint32_t>(static_cast<float>(value));
      } else {
        parsed = parse_number(token, integer) && integer_fits(f, integer);
        bits = static_cast<std::uint32_t>(integer);
        value = static_cast<double>(integer);
      }
      if (!parsed) {
        return parse_error(file, where + ": bad value '" + std::string(token.substr(0, 24)) + "' for field " + f.name +
                                     " (" + f.type + std::to_string(f.size) + ")");
      }
      for (int k = 0; k < 3; ++k) {
        if (&f == layout.xyz[k]) xyz[k] = static_cast<float>(value);
      }
      if (&f == layout.colour) cloud.rgb[i] = bits & 0xFFFFFFu;
      if (&f == layout.label) cloud.labels[i] = static_cast<std::uint32_t>(integer);
    }
    cloud.points[i] = Eigen::Vector3f(xyz[0], xyz[1], xyz[2]);
    ++i;
  }
  if (i < h.points) {
    return parse_error(file,
                       "truncated ascii data: " + std::to_string(i) + " of " + std::to_string(h.points) + " points");
  }
  return lib::Status::ok_status();
}

}  // namespace

lib::Result<PcdCloud> load_pcd(const std::filesystem::path& file) {
  CGRASP_RETURN_IF_ERROR(lib::check_input_file(file, lib::kMaxPcdBytes, "PCD cloud"));
  std::ifstream in(file, std::ios::binary);
  if (!in) return lib::make_error(ErrorCode::kIoError, "%s: cannot open for reading", file_name(file).c_str());
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return lib::make_error(ErrorCode::kIoError, "%s: read failed", file_name(file).c_str());
  if (bytes.empty()) return parse_error(file, "empty file, not a PCD");

  const std::string_view text(bytes.data(), bytes.size());
  Header h;
  CGRASP_RETURN_IF_ERROR(parse_header(file, text, h));
  Layout layout;
  CGRASP_RETURN_IF_ERROR(find_layout(file, h, layout));

  const std::size_t available = bytes.size() - h.data_offset;
  const std::size_t data_bytes = h.points * h.point_bytes;
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data()) + h.data_offset;

  PcdCloud cloud;
  cloud.width = static_cast<int>(h.width);
  cloud.height = static_cast<int>(h.height);
  cloud.viewpoint = h.viewpoint;
  if (h.data == DataKind::kAscii && !ascii_can_hold(h, available)) {
    return parse_error(file, "truncated ascii data: " + std::to_string(h.points) + " points declared, " +
                                 std::to_string(available) + " bytes of data");
  }
  if (h.data == DataKind::kBinary && available < data_bytes) {
    return parse_error(file, "truncated binary data: need " + std::to_string(data_bytes) + " bytes, file has " +
                                 std::to_string(available));
  }
  // Past the declared points a writer may pad the file to a whole page (PCL's binary_compressed
  // files are); more than that would be points that WIDTH, HEIGHT and POINTS leave out.
  if (h.data == DataKind::kBinary && available - data_bytes >= kPagePaddingBytes) {
    return parse_error(file, std::to_string(available - data_bytes) + " bytes after the " + std::to_string(h.points) +
                                 " points declared (" + std::to_string(data_bytes) + " bytes of binary data)");
  }
  std::vector<std::uint8_t> unpacked;
  if (h.data == DataKind::kBinaryCompressed) {
    if (available < 8) return parse_error(file, "truncated binary_compressed data: no size words");
    std::uint32_t packed_size = 0;
    std::uint32_t unpacked_size = 0;
    std::memcpy(&packed_size, data, 4);
    std::memcpy(&unpacked_size, data + 4, 4);
    if (unpacked_size != data_bytes) {
      return parse_error(file, "binary_compressed size word " + std::to_string(unpacked_size) +
                                   " != " + std::to_string(data_bytes) + " bytes the header declares");
    }
    if (packed_size > available - 8) {
      return parse_error(file, "truncated binary_compressed data: need " + std::to_string(packed_size) +
                                   " bytes, file has " + std::to_string(available - 8));
    }
    if (available - 8 - packed_size >= kPagePaddingBytes) {
      return parse_error(file, std::to_string(available - 8 - packed_size) + " bytes after the " +
                                   std::to_string(packed_size) + " bytes of binary_compressed data");
    }
    if (data_bytes > std::uint64_t{packed_size} * kMaxLzfRatio) {
      return parse_error(file, "binary_compressed sizes are implausible (corrupt header)");
    }
    unpacked.resize(data_bytes);
    const std::ptrdiff_t written = detail::lzf_decompress({data + 8, packed_size}, unpacked);
    if (written != static_cast<std::ptrdiff_t>(data_bytes)) {
      return parse_error(file, "corrupt binary_compressed data (LZF stream does not decode to the declared size)");
    }
  }

  cloud.points.resize(h.points);
  if (layout.colour != nullptr) cloud.rgb.assign(h.points, 0u);
  if (layout.label != nullptr) cloud.labels.assign(h.points, 0u);
  switch (h.data) {
    case DataKind::kAscii: {
      const std::string_view header = text.substr(0, h.data_offset);
      const int first_data_line = static_cast<int>(std::count(header.begin(), header.end(), '\n')) + 1;
      CGRASP_RETURN_IF_ERROR(decode_ascii(file, h, layout, text.substr(h.data_offset), first_data_line, cloud));
      break;
    }
    case DataKind::kBinary: decode_fixed(h, layout, data, false, cloud); break;
    case DataKind::kBinaryCompressed: decode_fixed(h, layout, unpacked.data(), true, cloud); break;
  }
  return cloud;
}

lib::Status save_pcd(const std::filesystem::path& file, std::span<const Eigen::Vector3f> points,
                     std::span<const std::uint32_t> rgb, int width, int height, const lib::Isometry3& viewpoint) {
  if (width == 0) {
    width = static_cast<int>(points.size());
    height = 1;
  }
  if (width < 0 || height < 1 || static_cast<std::size_t>(width) * static_cast<std::size_t>(height) != points.size()) {
    return lib::make_error(ErrorCode::kInvalidArgument, "%s: %d x %d does not match %zu points",
                           file_name(file).c_str(), width, height, points.size());
  }
  if (!rgb.empty() && rgb.size() != points.size()) {
    return lib::make_error(ErrorCode::kInvalidArgument, "%s: %zu colours for %zu points", file_name(file).c_str(),
                           rgb.size(), points.size());
  }
  if (!viewpoint.matrix().allFinite()) {
    return lib::make_error(ErrorCode::kInvalidArgument, "%s: viewpoint is not finite", file_name(file).c_str());
  }
  if (viewpoint.translation().cwiseAbs().maxCoeff() > kMaxViewpointOffsetM) {
    return lib::make_error(ErrorCode::kInvalidArgument, "%s: viewpoint position lies beyond %g m of the origin",
                           file_name(file).c_str(), kMaxViewpointOffsetM);
  }
  const Eigen::Quaterniond q(viewpoint.linear());
  const lib::Vector3 t = viewpoint.translation();
  const bool colour = !rgb.empty();
  char header[512];
  const int header_length = std::snprintf(
      header, sizeof(header),
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z%s\nSIZE 4 4 4%s\nTYPE F F F%s\n"
      "COUNT 1 1 1%s\nWIDTH %d\nHEIGHT %d\nVIEWPOINT %.9g %.9g %.9g %.9g %.9g %.9g %.9g\nPOINTS %zu\nDATA binary\n",
      colour ? " rgb" : "", colour ? " 4" : "", colour ? " F" : "", colour ? " 1" : "", width, height, t.x(), t.y(),
      t.z(), q.w(), q.x(), q.y(), q.z(), points.size());
  const std::size_t point_bytes = colour ? 16 : 12;
  std::vector<std::uint8_t> body(points.size() * point_bytes);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::memcpy(&body[i * point_bytes], points[i].data(), 12);
    if (colour) {
      const std::uint32_t c = rgb[i] & 0xFFFFFFu;  // PCL packs rgb as the bits of a float
      std::memcpy(&body[i * point_bytes + 12], &c, 4);
    }
  }
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return lib::make_error(ErrorCode::kIoError, "%s: cannot open for writing", file_name(file).c_str());
  out.write(header, header_length);
  out.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
  out.close();
  if (!out) return lib::make_error(ErrorCode::kIoError, "%s: write failed", file_name(file).c_str());
  return lib::Status::ok_status();
}

}  // namespace cgrasp::hal
