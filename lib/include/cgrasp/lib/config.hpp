// Configuration: YAML files mapped onto plain structs, with validation.
//
// Every error names the file, the key (dotted path, e.g. "fingers.r1_m") and the reason,
// with the line and column where the file has them:
//   gripper.yaml:4:7: key 'r1_m': expected a number, got 'wide'
//   gripper.yaml: key 'w_m': required key is missing
//   gripper.yaml:9:1: key 'r3_m': unknown key (known here: r1_m, r2_m, w_m)
//   gripper.yaml:4:7: key 'r1_m': 2e19 is outside [0.001, 1]
//   gripper.yaml:6:1: key 'r1_m': given twice (lines 4 and 6)
// Numbers are the boundary's main hazard: a reader gives each number its documented range
// with required_in()/optional_in(), so no allocation or arithmetic sees a value outside it
// (integers are also checked against their type; reals are always finite). Files are capped
// at kMaxYamlBytes (input_file.hpp); a key given twice in one map is an error. The file must
// hold one document; a key must be a scalar; a key with no value ('key:' or 'key: ~') is an
// error, not the default; aliases and nesting deeper than 64 levels are refused.
// Usage:
//   auto reader = ConfigReader::from_file(path);            // Result<ConfigReader>
//   GripperConfig c;
//   reader->required_in("r1_m", c.r1_m, 0.001, 1.0).check(c.r1_m < c.r2_m, "r1_m", "must be < r2_m")
//          .section("limits", [&](ConfigReader& s) { s.required("max_width_m", c.max_w); });
//   Status st = reader->finish();  // first error, including unknown keys
// Loading configuration is an init-time activity: it allocates and is not real-time safe.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "cgrasp/lib/input_file.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::lib {

class ConfigReader {
 public:
  // Parses a file; a missing file is kNotFound, bad YAML kParseError with line and column,
  // a file that is not regular or larger than max_bytes an error naming it.
  static Result<ConfigReader> from_file(const std::filesystem::path& file, std::uintmax_t max_bytes = kMaxYamlBytes);
  // Parses text; source_name stands in for the file name in messages. A key given twice in
  // one map is kParseError naming both lines.
  static Result<ConfigReader> from_string(std::string_view yaml, std::string_view source_name);

  // Reads key into out (double, float, int, int64, uint32, uint64, bool, string,
  // vector<double>, vector<string>, Eigen::Vector3d, std::array<double, N>).
  template <typename T>
  ConfigReader& required(std::string_view key, T& out) {
    return read(key, out, true);
  }
  // As required(), but a missing key keeps out's current value (the default).
  template <typename T>
  ConfigReader& optional(std::string_view key, T& out) {
    return read(key, out, false);
  }

  // As required()/optional(), and the number (or every element of a list) must lie in
  // [lo, hi]; the error names the value as written and the range.
  template <typename T, typename B>
  ConfigReader& required_in(std::string_view key, T& out, B lo, B hi) {
    return read(key, out, true, Bounds<B>{lo, hi});
  }
  template <typename T, typename B>
  ConfigReader& optional_in(std::string_view key, T& out, B lo, B hi) {
    return read(key, out, false, Bounds<B>{lo, hi});
  }

  // Records "key 'k': reason" unless condition holds (only the first error is kept).
  ConfigReader& check(bool condition, std::string_view key, std::string_view reason);

  // A nested map; fn reads its keys; unknown keys inside it are errors too.
  ConfigReader& section(std::string_view key, const std::function<void(ConfigReader&)>& fn, bool is_required = true);
  // A sequence of maps; fn is called for each element with its index.
  ConfigReader& list(std::string_view key, const std::function<void(ConfigReader&, std::size_t)>& fn,
                     bool is_required = true);

  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] bool failed() const noexcept { return !first_error_.ok(); }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }

  // The first error recorded, or unknown keys at this level; ok otherwise.
  [[nodiscard]] Status finish();

 private:
  ConfigReader(const YAML::Node& node, std::string source, std::string prefix);

  template <typename B>
  struct Bounds {
    B lo;
    B hi;
  };
  struct NoBounds {};

  template <typename T, typename R = NoBounds>
  ConfigReader& read(std::string_view key, T& out, bool is_required, R range = {});
  // Checks value (each element of a list) against range; returns the reason on failure.
  template <typename T, typename R>
  static bool within(const YAML::Node& node, const T& value, const R& range, std::string& reason);
  // Converts a scalar or sequence node; returns the reason on failure.
  template <typename T>
  static bool convert(const YAML::Node& node, T& out, std::string& reason);

  [[nodiscard]] std::string full_key(std::string_view key) const;
  void fail(const YAML::Node* node, std::string_view key, std::string_view reason);
  void adopt_error(const Status& status);

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::set<std::string, std::less<>> seen_keys_;
  Status first_error_;
};

// The one YAML document of text (an empty text is a null node). kParseError with the line and
// column for a syntax error, for a second document ('---') and for a ',' outside a flow
// collection (yaml-cpp would read an endless stream of empty documents from it).
[[nodiscard]] Result<YAML::Node> load_one_yaml_document(std::string_view text, std::string_view source_name);

// kParseError for the first key given twice in one map anywhere in root ("file:L:C: key 'k':
// given twice (lines A and B)"); kCapacityExceeded past a million nodes (aliases repeat a
// node wherever they point). For readers of YAML that do not use ConfigReader.
[[nodiscard]] Status check_unique_keys(const YAML::Node& root, std::string_view source_name);

// Implementation details for the header-only conversions.
namespace config_detail {
bool convert_scalar(const YAML::Node& node, double& out, std::string& reason);
bool convert_scalar(const YAML::Node& node, float& out, std::string& reason);
bool convert_scalar(const YAML::Node& node, std::int64_t& out, std::string& reason);
bool convert_scalar(const YAML::Node& node, int& out, std::string& reason);
bool convert_scalar(const YAML::Node& node, std::uint32_t& out, std::string& reason);
bool convert_scalar(const YAML::Node& node, std::uint64_t& out, std::string& reason);
bool convert_scalar(const YAML::Node& node, bool& out, std::string& reason);
bool convert_scalar(const YAML::Node& node, std::string& out, std::string& reason);
// "<text> is outside [lo, hi]".
std::string outside(const YAML::Node& node, double lo, double hi);
std::string outside(const YAML::Node& node, std::int64_t lo, std::int64_t hi);
std::string outside(const YAML::Node& node, std::uint64_t lo, std::uint64_t hi);

template <typename V, typename B>
bool in_bounds(V value, B lo, B hi) {
  if constexpr (std::is_floating_point_v<V> || std::is_floating_point_v<B>) {
    return static_cast<double>(value) >= static_cast<double>(lo) &&
           static_cast<double>(value) <= static_cast<double>(hi);
  } else {
    return std::cmp_greater_equal(value, lo) && std::cmp_less_equal(value, hi);
  }
}
template <typename B>
auto widen(B bound) {
  if constexpr (std::is_floating_point_v<B>) {
    return static_cast<double>(bound);
  } else if constexpr (std::is_signed_v<B>) {
    return static_cast<std::int64_t>(bound);
  } else {
    return static_cast<std::uint64_t>(bound);
  }
}
}  // namespace config_detail

template <typename T, typename R>
bool ConfigReader::within(const YAML::Node& node, const T& value, const R& range, std::string& reason) {
  if constexpr (std::is_same_v<R, NoBounds>) {
    return true;
  } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
    for (int i = 0; i < 3; ++i) {
      if (!config_detail::in_bounds(value[i], range.lo, range.hi)) {
        reason = "element " + std::to_string(i) + ": " +
                 config_detail::outside(node[i], config_detail::widen(range.lo), config_detail::widen(range.hi));
        return false;
      }
    }
    return true;
  } else if constexpr (requires {
                         value.size();
                         value[0];
                       } &&
                       !std::is_same_v<T, std::string>) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (!config_detail::in_bounds(value[i], range.lo, range.hi)) {
        reason = "element " + std::to_string(i) + ": " +
                 config_detail::outside(node[i], config_detail::widen(range.lo), config_detail::widen(range.hi));
        return false;
      }
    }
    return true;
  } else {
    if (config_detail::in_bounds(value, range.lo, range.hi)) return true;
    reason = config_detail::outside(node, config_detail::widen(range.lo), config_detail::widen(range.hi));
    return false;
  }
}

template <typename T>
bool ConfigReader::convert(const YAML::Node& node, T& out, std::string& reason) {
  if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
    std::array<double, 3> a{};
    if (!convert(node, a, reason)) return false;
    out = Eigen::Vector3d(a[0], a[1], a[2]);
    return true;
  } else if constexpr (requires {
                         std::tuple_size<T>::value;
                         typename T::value_type;
                       }) {
    constexpr std::size_t n = std::tuple_size<T>::value;
    if (!node.IsSequence() || node.size() != n) {
      reason = "expected a list of " + std::to_string(n) + " numbers";
      return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!config_detail::convert_scalar(node[i], out[i], reason)) return false;
    }
    return true;
  } else if constexpr (requires(T v) { v.push_back(typename T::value_type{}); } && !std::is_same_v<T, std::string>) {
    if (!node.IsSequence()) {
      reason = "expected a list";
      return false;
    }
    T values;
    for (std::size_t i = 0; i < node.size(); ++i) {
      typename T::value_type v{};
      if (!config_detail::convert_scalar(node[i], v, reason)) {
        reason.insert(0, "element " + std::to_string(i) + ": ");
        return false;
      }
      values.push_back(v);
    }
    out = std::move(values);
    return true;
  } else {
    return config_detail::convert_scalar(node, out, reason);
  }
}

template <typename T, typename R>
ConfigReader& ConfigReader::read(std::string_view key, T& out, bool is_required, R range) {
  seen_keys_.emplace(key);
  if (failed()) return *this;
  const YAML::Node child = node_[std::string(key)];
  if (!child.IsDefined() || child.IsNull()) {
    if (is_required) fail(nullptr, key, "required key is missing");
    return *this;
  }
  std::string reason;
  T value = out;
  if (!convert(child, value, reason) || !within(child, value, range, reason)) {
    fail(&child, key, reason);
    return *this;
  }
  out = std::move(value);
  return *this;
}

}  // namespace cgrasp::lib
