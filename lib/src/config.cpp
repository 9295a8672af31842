#include "cgrasp/lib/config.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <vector>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

namespace cgrasp::lib {
namespace config_detail {
namespace {

bool scalar_text(const YAML::Node& node, std::string& text, std::string& reason, const char* expected) {
  if (!node.IsScalar()) {
    reason = std::string("expected ") + expected + ", got a " +
             (node.IsSequence() ? "list"
              : node.IsMap()    ? "map"
                                : "null");
    return false;
  }
  text = node.Scalar();
  return true;
}

template <typename Int>
bool convert_integer(const YAML::Node& node, Int& out, std::string& reason) {
  std::string text;
  if (!scalar_text(node, text, reason, "an integer")) return false;
  Int value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range) {
    reason = "integer '" + text + "' is out of range";
    return false;
  }
  if (ec != std::errc() || ptr != end) {
    reason = "expected an integer, got '" + text + "'";
    return false;
  }
  out = value;
  return true;
}

}  // namespace

bool convert_scalar(const YAML::Node& node, double& out, std::string& reason) {
  std::string text;
  if (!scalar_text(node, text, reason, "a number")) return false;
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    reason = "'" + text + "' is out of a double's range";
    return false;
  }
  if (ec != std::errc() || ptr != end) {
    reason = "expected a number, got '" + text + "'";
    return false;
  }
  if (!std::isfinite(value)) {
    reason = "expected a finite number, got '" + text + "'";
    return false;
  }
  out = value;
  return true;
}

bool convert_scalar(const YAML::Node& node, float& out, std::string& reason) {
  double value = 0.0;
  if (!convert_scalar(node, value, reason)) return false;
  if (std::abs(value) > std::numeric_limits<float>::max()) {
    reason = "number out of range for a float";
    return false;
  }
  out = static_cast<float>(value);
  return true;
}

bool convert_scalar(const YAML::Node& node, std::int64_t& out, std::string& reason) {
  return convert_integer(node, out, reason);
}
bool convert_scalar(const YAML::Node& node, int& out, std::string& reason) {
  return convert_integer(node, out, reason);
}
bool convert_scalar(const YAML::Node& node, std::uint32_t& out, std::string& reason) {
  if (node.IsScalar() && !node.Scalar().empty() && node.Scalar()[0] == '-') {
    reason = "expected a non-negative integer, got '" + node.Scalar() + "'";
    return false;
  }
  return convert_integer(node, out, reason);
}
bool convert_scalar(const YAML::Node& node, std::uint64_t& out, std::string& reason) {
  if (node.IsScalar() && !node.Scalar().empty() && node.Scalar()[0] == '-') {
    reason = "expected a non-negative integer, got '" + node.Scalar() + "'";
    return false;
  }
  return convert_integer(node, out, reason);
}

bool convert_scalar(const YAML::Node& node, bool& out, std::string& reason) {
  std::string text;
  if (!scalar_text(node, text, reason, "true or false")) return false;
  if (text == "true") {
    out = true;
  } else if (text == "false") {
    out = false;
  } else {
    reason = "expected true or false, got '" + text + "'";
    return false;
  }
  return true;
}

bool convert_scalar(const YAML::Node& node, std::string& out, std::string& reason) {
  return scalar_text(node, out, reason, "a string");
}

std::string outside(const YAML::Node& node, double lo, double hi) {
  char range[80];
  std::snprintf(range, sizeof range, " is outside [%.9g, %.9g]", lo, hi);
  return (node.IsScalar() ? node.Scalar() : std::string("the value")) + range;
}
std::string outside(const YAML::Node& node, std::int64_t lo, std::int64_t hi) {
  return (node.IsScalar() ? node.Scalar() : std::string("the value")) + " is outside [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]";
}
std::string outside(const YAML::Node& node, std::uint64_t lo, std::uint64_t hi) {
  return (node.IsScalar() ? node.Scalar() : std::string("the value")) + " is outside [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]";
}

}  // namespace config_detail

namespace {

// Nodes visited when looking for duplicate keys: aliases can make a small file a huge tree.
constexpr std::size_t kMaxYamlNodes = 1'000'000;
// Nesting depth: configs nest a few levels; an alias inside its own anchor ("a: &a [*a]") is a
// cycle that a walk would follow until the stack overflows.
constexpr std::size_t kMaxYamlDepth = 64;
// Maps with more keys than this find a repeated key through a hash index, not a linear scan
// (a 40000-key map took 13 s).
constexpr std::size_t kLinearKeyScan = 16;

// One step of the path from the root to a node: a map key or a sequence index.
struct PathStep {
  const std::string* key;  // nullptr for a sequence element
  std::size_t index;
};

// "a.b[2].c": the dotted key of the node that path leads to (built only for an error).
std::string dotted(const std::vector<PathStep>& path) {
  std::string out;
  for (const PathStep& step : path) {
    if (step.key == nullptr) {
      out += "[" + std::to_string(step.index) + "]";
    } else {
      if (!out.empty()) out += '.';
      out += *step.key;
    }
  }
  return out;
}

// Iterates children (no node[i] lookups, no string per node): a million aliased nodes take
// well under a second, also under the sanitizers.
Status find_duplicate_key(const YAML::Node& node, std::string_view source, std::vector<PathStep>& path,
                          std::size_t& visited) {
  if (++visited > kMaxYamlNodes) {
    return make_error(ErrorCode::kCapacityExceeded, "%.*s: more than %zu YAML nodes (aliases?)",
                      static_cast<int>(source.size()), source.data(), kMaxYamlNodes);
  }
  if (path.size() > kMaxYamlDepth) {
    const std::string full = dotted(path);
    return make_error(ErrorCode::kParseError,
                      "%.*s:%d:%d: nested deeper than %zu levels (an alias inside its own anchor?) at key '%.60s...'",
                      static_cast<int>(source.size()), source.data(), node.Mark().line + 1, node.Mark().column + 1,
                      kMaxYamlDepth, full.c_str());
  }
  if (node.IsSequence()) {
    std::size_t i = 0;
    for (const YAML::Node& child : node) {
      path.push_back({nullptr, i++});
      CGRASP_RETURN_IF_ERROR(find_duplicate_key(child, source, path, visited));
      path.pop_back();
    }
  } else if (node.IsMap()) {
    std::vector<std::pair<const std::string*, int>> keys;  // key, line (1-based)
    std::unordered_map<std::string_view, int> index;       // the same, once keys is long
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) {
        return make_error(ErrorCode::kParseError, "%.*s:%d:%d: a %s as a map key: keys are plain names",
                          static_cast<int>(source.size()), source.data(), entry.first.Mark().line + 1,
                          entry.first.Mark().column + 1,
                          entry.first.IsSequence() ? "list"
                          : entry.first.IsMap()    ? "map"
                                                   : "null");
      }
      const std::string& key = entry.first.Scalar();
      const int line = entry.first.Mark().line + 1;
      int seen_line = 0;
      if (keys.size() < kLinearKeyScan) {
        for (const auto& [seen, l] : keys) {
          if (*seen == key) seen_line = l;
        }
        keys.emplace_back(&key, line);
        if (keys.size() == kLinearKeyScan && seen_line == 0) {
          for (const auto& [k, l] : keys) index.emplace(*k, l);
        }
      } else if (const auto [it, inserted] = index.emplace(key, line); !inserted) {
        seen_line = it->second;
      }
      if (seen_line != 0) {
        path.push_back({&key, 0});
        const std::string full = dotted(path);
        return make_error(ErrorCode::kParseError, "%.*s:%d:%d: key '%s': given twice (lines %d and %d)",
                          static_cast<int>(source.size()), source.data(), line, entry.first.Mark().column + 1,
                          full.c_str(), seen_line, line);
      }
      path.push_back({&key, 0});
      CGRASP_RETURN_IF_ERROR(find_duplicate_key(entry.second, source, path, visited));
      path.pop_back();
    }
  }
  return Status::ok_status();
}

// The first map value anywhere under node that is null ("k:" or "k: ~"): in a config a key is
// given with its value or left out, so a missing value is an error rather than the default.
Status find_null_value(const YAML::Node& node, std::string_view source, std::vector<PathStep>& path) {
  if (node.IsSequence()) {
    std::size_t i = 0;
    for (const YAML::Node& child : node) {
      path.push_back({nullptr, i++});
      CGRASP_RETURN_IF_ERROR(find_null_value(child, source, path));
      path.pop_back();
    }
  } else if (node.IsMap()) {
    for (const auto& entry : node) {
      path.push_back({&entry.first.Scalar(), 0});
      if (entry.second.IsNull()) {
        const std::string full = dotted(path);
        return make_error(ErrorCode::kParseError,
                          "%.*s:%d:%d: key '%s': no value (null): give one or leave the key out",
                          static_cast<int>(source.size()), source.data(), entry.first.Mark().line + 1,
                          entry.first.Mark().column + 1, full.c_str());
      }
      CGRASP_RETURN_IF_ERROR(find_null_value(entry.second, source, path));
      path.pop_back();
    }
  }
  return Status::ok_status();
}

// Counts the documents of a stream and keeps where the second one starts; builds no nodes.
class DocumentStarts final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (count_++ == 1) second_ = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  [[nodiscard]] int count() const { return count_; }
  [[nodiscard]] const YAML::Mark& second() const { return second_; }

 private:
  int count_ = 0;
  YAML::Mark second_;
};

}  // namespace

Result<YAML::Node> load_one_yaml_document(std::string_view text, std::string_view source_name) {
  const std::string owned(text);
  try {
    std::istringstream stream(owned);
    YAML::Parser parser(stream);
    DocumentStarts starts;
    // Two documents are enough to refuse the text: yaml-cpp does not consume a ',' at the
    // document level and would hand out empty documents for it without end.
    while (starts.count() < 2 && parser.HandleNextDocument(starts)) {
    }
    if (starts.count() > 1) {
      const YAML::Mark& at = starts.second();
      const bool stray_comma = at.pos >= 0 && static_cast<std::size_t>(at.pos) < owned.size() && owned[at.pos] == ',';
      return make_error(ErrorCode::kParseError, "%.*s:%d:%d: %s", static_cast<int>(source_name.size()),
                        source_name.data(), at.line + 1, at.column + 1,
                        stray_comma ? "',' outside a flow collection ([...] or {...})"
                                    : "a second YAML document starts here ('---'); the file must hold one");
    }
    return YAML::Load(owned);
  } catch (const YAML::DeepRecursion& e) {
    return make_error(
        ErrorCode::kParseError, "%.*s:%d:%d: collections nested too deeply for the YAML parser (%d calls deep)",
        static_cast<int>(source_name.size()), source_name.data(), e.mark.line + 1, e.mark.column + 1, e.depth());
  } catch (const YAML::Exception& e) {
    return make_error(ErrorCode::kParseError, "%.*s:%d:%d: %s", static_cast<int>(source_name.size()),
                      source_name.data(), e.mark.line + 1, e.mark.column + 1, e.msg.c_str());
  }
}

Status check_unique_keys(const YAML::Node& root, std::string_view source_name) {
  std::size_t visited = 0;
  std::vector<PathStep> path;
  return find_duplicate_key(root, source_name, path, visited);
}

ConfigReader::ConfigReader(const YAML::Node& node, std::string source, std::string prefix)
    : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {}

// A config is one YAML document whose keys are plain names, each given once with a value, nested
// at most 64 levels (check_unique_keys, find_null_value).
Result<ConfigReader> ConfigReader::from_string(std::string_view yaml, std::string_view source_name) {
  try {
    CGRASP_ASSIGN_OR_RETURN(const YAML::Node root, load_one_yaml_document(yaml, source_name));
    if (!root.IsMap()) {
      return make_error(ErrorCode::kParseError, "%.*s: expected a map of keys at the top level",
                        static_cast<int>(source_name.size()), source_name.data());
    }
    CGRASP_RETURN_IF_ERROR(check_unique_keys(root, source_name));
    std::vector<PathStep> path;
    CGRASP_RETURN_IF_ERROR(find_null_value(root, source_name, path));
    return ConfigReader(root, std::string(source_name), "");
  } catch (const YAML::Exception& e) {
    return make_error(ErrorCode::kParseError, "%.*s:%d:%d: %s", static_cast<int>(source_name.size()),
                      source_name.data(), e.mark.line + 1, e.mark.column + 1, e.msg.c_str());
  }
}

Result<ConfigReader> ConfigReader::from_file(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  CGRASP_ASSIGN_OR_RETURN(const std::string text, read_input_file(file, max_bytes, "YAML config"));
  return from_string(text, file.string());
}

std::string ConfigReader::full_key(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void ConfigReader::fail(const YAML::Node* node, std::string_view key, std::string_view reason) {
  if (failed()) return;
  const std::string k = full_key(key);
  if (node != nullptr && node->Mark().line >= 0) {
    first_error_ =
        make_error(ErrorCode::kParseError, "%s:%d:%d: key '%s': %.*s", source_.c_str(), node->Mark().line + 1,
                   node->Mark().column + 1, k.c_str(), static_cast<int>(reason.size()), reason.data());
  } else {
    first_error_ = make_error(ErrorCode::kParseError, "%s: key '%s': %.*s", source_.c_str(), k.c_str(),
                              static_cast<int>(reason.size()), reason.data());
  }
}

void ConfigReader::adopt_error(const Status& status) {
  if (!failed() && !status.ok()) first_error_ = status;
}

ConfigReader& ConfigReader::check(bool condition, std::string_view key, std::string_view reason) {
  if (!condition && !failed()) {
    const YAML::Node child = node_[std::string(key)];
    fail(child.IsDefined() ? &child : nullptr, key, reason);
  }
  return *this;
}

bool ConfigReader::has(std::string_view key) const {
  const YAML::Node child = node_[std::string(key)];
  return child.IsDefined() && !child.IsNull();
}

ConfigReader& ConfigReader::section(std::string_view key, const std::function<void(ConfigReader&)>& fn,
                                    bool is_required) {
  seen_keys_.emplace(key);
  if (failed()) return *this;
  const YAML::Node child = node_[std::string(key)];
  if (!child.IsDefined() || child.IsNull()) {
    if (is_required) fail(nullptr, key, "required section is missing");
    return *this;
  }
  if (!child.IsMap()) {
    fail(&child, key, "expected a map of keys");
    return *this;
  }
  ConfigReader inner(child, source_, full_key(key));
  fn(inner);
  adopt_error(inner.finish());
  return *this;
}

ConfigReader& ConfigReader::list(std::string_view key, const std::function<void(ConfigReader&, std::size_t)>& fn,
                                 bool is_required) {
  seen_keys_.emplace(key);
  if (failed()) return *this;
  const YAML::Node child = node_[std::string(key)];
  if (!child.IsDefined() || child.IsNull()) {
    if (is_required) fail(nullptr, key, "required list is missing");
    return *this;
  }
  if (!child.IsSequence()) {
    fail(&child, key, "expected a list");
    return *this;
  }
  for (std::size_t i = 0; i < child.size() && !failed(); ++i) {
    const YAML::Node element = child[i];
    const std::string element_key = full_key(key) + "[" + std::to_string(i) + "]";
    if (!element.IsMap()) {
      ConfigReader outer(node_, source_, "");
      outer.fail(&element, element_key, "expected a map of keys");
      adopt_error(outer.first_error_);
      break;
    }
    ConfigReader inner(element, source_, element_key);
    fn(inner, i);
    adopt_error(inner.finish());
  }
  return *this;
}

Status ConfigReader::finish() {
  if (failed()) return first_error_;
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (seen_keys_.count(key) != 0) continue;
    std::string known;
    for (const auto& k : seen_keys_) known += (known.empty() ? "" : ", ") + k;
    fail(&entry.first, key, "unknown key (known here: " + known + ")");
    return first_error_;
  }
  return Status::ok_status();
}

}  // namespace cgrasp::lib
