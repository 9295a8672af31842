#include "cgrasp/motion/benchmark_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgrasp/lib/input_file.hpp"

namespace cgrasp::motion {
namespace {

using lib::ErrorCode;
using lib::make_error;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The log line by line, with the number of the line last read (1-based) for errors.
class Lines {
 public:
  Lines(std::string_view text, std::string_view source) : rest_(text), source_(source) {}
  int number() const { return number_; }

  // False at the end of the text.
  bool next(std::string& line) {
    if (rest_.empty()) return false;
    const std::size_t end = rest_.find('\n');
    line.assign(rest_.substr(0, end));
    rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end + 1);
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a log copied through Windows
    return true;
  }

  // kParseError "FILE:LINE: reason" at the line last read, or at line `at`.
  lib::Status error(const char* format, ...) const __attribute__((format(printf, 2, 3))) {
    va_list args;
    va_start(args, format);
    const lib::Status st = verror(number_, format, args);
    va_end(args);
    return st;
  }
  lib::Status error_at(int at, const char* format, ...) const __attribute__((format(printf, 3, 4))) {
    va_list args;
    va_start(args, format);
    const lib::Status st = verror(at, format, args);
    va_end(args);
    return st;
  }

  // The next line, or the error that the log ends before `what`.
  lib::Status require(std::string& line, const char* what) {
    if (next(line)) return lib::Status::ok_status();
    return error("file ends before %s (truncated?)", what);
  }

 private:
  lib::Status verror(int at, const char* format, va_list args) const {
    char reason[160];
    std::vsnprintf(reason, sizeof reason, format, args);
    return make_error(ErrorCode::kParseError, "%s:%d: %s", source_.c_str(), at, reason);
  }

  std::string_view rest_;
  std::string source_;
  int number_ = 0;
};

// "<count> <words>" (count a non-negative integer) -> count; nullopt for another line.
std::optional<long> count_of(std::string_view line, std::string_view words) {
  line = trim(line);
  std::size_t digits = 0;
  while (digits < line.size() && line[digits] >= '0' && line[digits] <= '9') ++digits;
  if (digits == 0 || digits > 9 || trim(line.substr(digits)) != words || line[digits] != ' ') return std::nullopt;
  return std::strtol(std::string(line.substr(0, digits)).c_str(), nullptr, 10);
}

// "1 enum type" / "N enum types" -> N.
std::optional<long> enum_count(std::string_view line) {
  const auto n = count_of(line, "enum type");
  return n ? n : count_of(line, "enum types");
}

// A value of a run property of type BOOLEAN, INTEGER, ENUM or REAL (empty: not recorded);
// nullopt when it is not a number of that type. Other types are not read.
std::optional<double> value_of(std::string_view text, std::string_view type) {
  if (text.empty()) return 0.0;
  if (type == "BOOLEAN") {
    if (text == "0" || text == "false") return 0.0;
    if (text == "1" || text == "true") return 1.0;  // MoveIt writes true/false
    return std::nullopt;
  }
  const std::string s(text);
  char* end = nullptr;
  errno = 0;
  if (type == "INTEGER" || type == "ENUM") {
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
    return static_cast<double>(v);
  }
  const double v = std::strtod(s.c_str(), &end);  // also inf and nan, as OMPL prints them
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

bool is_number_type(std::string_view type) {
  return type == "BOOLEAN" || type == "INTEGER" || type == "ENUM" || type == "REAL";
}

// Skips `count` lines that belong to a counted section.
lib::Status skip(Lines& lines, long count, const char* what) {
  std::string line;
  for (long i = 0; i < count; ++i) CGRASP_RETURN_IF_ERROR(lines.require(line, what));
  return lib::Status::ok_status();
}

// Header up to and including "N planners": the experiment's name and the planner count.
lib::Status read_header(Lines& lines, std::string& experiment, long& planners) {
  std::string line;
  bool named = false;
  while (true) {
    CGRASP_RETURN_IF_ERROR(lines.require(line, "the 'N planners' line"));
    const std::string_view l = trim(line);
    if (l == "<<<|") {
      const int opened = lines.number();
      while (true) {
        if (!lines.next(line)) {
          return lines.error("the '<<<|' block opened at line %d has no '|>>>'", opened);
        }
        const std::string_view b = trim(line);
        if (b.size() >= 4 && b.substr(b.size() - 4) == "|>>>") break;
      }
    } else if (l.rfind("Experiment ", 0) == 0) {
      experiment = std::string(trim(l.substr(11)));
      named = true;
    } else if (const auto n = count_of(l, "experiment properties")) {
      CGRASP_RETURN_IF_ERROR(skip(lines, *n, "the end of the experiment properties"));
    } else if (const auto e = enum_count(l)) {
      CGRASP_RETURN_IF_ERROR(skip(lines, *e, "the end of the enum types"));
    } else if (const auto p = count_of(l, "planners")) {
      if (!named) return lines.error("no 'Experiment NAME' line before the planners");
      planners = *p;
      return lib::Status::ok_status();
    }
  }
}

struct Property {
  std::string key;   // "time REAL": the name and type as the log writes them
  std::string type;  // "REAL"
};

int index_of(const std::vector<Property>& properties, std::string_view key) {
  for (std::size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].key == key) return static_cast<int>(i);
  }
  return -1;
}

int index_of_any(const std::vector<Property>& properties, std::string_view a, std::string_view b) {
  const int i = index_of(properties, a);
  return i >= 0 ? i : index_of(properties, b);
}

// Where the values read from a run are among the run properties (-1: not recorded).
struct RunColumns {
  std::vector<Property> properties;
  int solved = -1;
  int approximate = -1;
  int time = -1;
  int length = -1;
  int simplified = -1;
};

// The planner's name line; OMPL's "geometric_" prefix is dropped.
lib::Status read_planner_name(Lines& lines, long index, long count, std::string& name) {
  std::string line;
  char what[64];
  std::snprintf(what, sizeof what, "planner %ld of %ld", index + 1, count);
  CGRASP_RETURN_IF_ERROR(lines.require(line, what));
  name = std::string(trim(line));
  if (name.empty() || name == ".") return lines.error("expected the name of %s, got '%s'", what, line.c_str());
  if (name.rfind("geometric_", 0) == 0) name = name.substr(10);
  return lib::Status::ok_status();
}

// "N common properties" and its N "name = value" lines, which no figure uses.
lib::Status skip_common_properties(Lines& lines, const std::string& name) {
  std::string line;
  CGRASP_RETURN_IF_ERROR(lines.require(line, "the 'N common properties' line"));
  const auto common = count_of(line, "common properties");
  if (!common) return lines.error("%s: expected 'N common properties', got '%s'", name.c_str(), line.c_str());
  for (long i = 0; i < *common; ++i) {
    CGRASP_RETURN_IF_ERROR(lines.require(line, "the end of the common properties"));
    if (line.find('=') == std::string::npos) {
      return lines.error("%s: common property %ld of %ld is not 'name = value': '%s'", name.c_str(), i + 1, *common,
                         line.c_str());
    }
  }
  return lib::Status::ok_status();
}

// "N properties for each run" and its N "name TYPE" lines; solved and time must be among them.
lib::Status read_run_properties(Lines& lines, const std::string& name, RunColumns& columns) {
  std::string line;
  CGRASP_RETURN_IF_ERROR(lines.require(line, "the 'N properties for each run' line"));
  const auto nprops = count_of(line, "properties for each run");
  if (!nprops) return lines.error("%s: expected 'N properties for each run', got '%s'", name.c_str(), line.c_str());
  const int props_line = lines.number();
  std::vector<Property>& properties = columns.properties;
  for (long i = 0; i < *nprops; ++i) {
    CGRASP_RETURN_IF_ERROR(lines.require(line, "the end of the run properties"));
    const std::string_view p = trim(line);
    const std::size_t space = p.rfind(' ');
    if (space == std::string_view::npos || space == 0) {
      return lines.error("%s: run property %ld of %ld is not 'name TYPE': '%s'", name.c_str(), i + 1, *nprops,
                         line.c_str());
    }
    properties.push_back({std::string(p), std::string(p.substr(space + 1))});
  }
  columns.solved = index_of(properties, "solved BOOLEAN");
  columns.approximate = index_of(properties, "approximate solution BOOLEAN");
  columns.time = index_of(properties, "time REAL");
  columns.length = index_of_any(properties, "solution length REAL", "path_plan_length REAL");
  columns.simplified = index_of_any(properties, "simplified solution length REAL", "path_simplify_length REAL");
  if (columns.solved < 0 || columns.time < 0) {
    return lines.error_at(props_line, "%s: the run properties have no '%s'", name.c_str(),
                          columns.solved < 0 ? "solved BOOLEAN" : "time REAL");
  }
  return lib::Status::ok_status();
}

// One run's line: one "value; " per property (OMPL ends every value, the last one too, with
// "; "); the solved flag, the time and, of a solved run, the finite path lengths go to `out`.
lib::Status read_run(Lines& lines, const std::string& line, const std::string& name, long run,
                     const RunColumns& columns, std::vector<double>& values, PlannerRuns& out) {
  const std::vector<Property>& properties = columns.properties;
  std::vector<std::string_view> fields;
  for (std::string_view rest = trim(line); !rest.empty();) {
    const std::size_t semi = rest.find(';');
    fields.push_back(trim(rest.substr(0, semi)));
    if (semi == std::string_view::npos) break;
    rest.remove_prefix(semi + 1);
  }
  if (fields.size() != properties.size()) {
    return lines.error("%s: run %ld has %zu values, expected %zu", name.c_str(), run + 1, fields.size(),
                       properties.size());
  }
  for (std::size_t i = 0; i < properties.size(); ++i) {
    if (!is_number_type(properties[i].type)) continue;
    const std::optional<double> v = value_of(fields[i], properties[i].type);
    if (!v) {
      const std::string value(fields[i]);
      return lines.error("%s: run %ld: '%s' is not a %s value of '%s'", name.c_str(), run + 1, value.c_str(),
                         properties[i].type.c_str(), properties[i].key.c_str());
    }
    values[i] = *v;
  }
  // OMPL writes the time limit, or inf, for a run that did not finish; never NaN or a negative time.
  const double time_s = values[static_cast<std::size_t>(columns.time)];
  if (!(time_s >= 0.0)) {
    const std::string value(fields[static_cast<std::size_t>(columns.time)]);
    return lines.error("%s: run %ld: time '%s' is not a duration (>= 0 s)", name.c_str(), run + 1, value.c_str());
  }
  const bool solved = values[static_cast<std::size_t>(columns.solved)] != 0 &&
                      (columns.approximate < 0 || values[static_cast<std::size_t>(columns.approximate)] == 0);
  out.solved.push_back(solved);
  out.time_s.push_back(time_s);
  if (!solved) return lib::Status::ok_status();
  const auto add = [&](int i, std::vector<double>& to) {
    if (i < 0 || fields[static_cast<std::size_t>(i)].empty()) return;
    if (std::isfinite(values[static_cast<std::size_t>(i)])) to.push_back(values[static_cast<std::size_t>(i)]);
  };
  add(columns.length, out.length_rad);
  add(columns.simplified, out.simplified_length_rad);
  return lib::Status::ok_status();
}

// "N runs" and the N run lines; the run count read goes to `runs`.
lib::Status read_runs(Lines& lines, const std::string& name, const RunColumns& columns, long& runs, PlannerRuns& out) {
  std::string line;
  CGRASP_RETURN_IF_ERROR(lines.require(line, "the 'N runs' line"));
  const auto count = count_of(line, "runs");
  if (!count) return lines.error("%s: expected 'N runs', got '%s'", name.c_str(), line.c_str());
  runs = *count;
  std::vector<double> values(columns.properties.size());
  for (long r = 0; r < runs; ++r) {
    CGRASP_RETURN_IF_ERROR(lines.require(line, "the last run"));
    if (trim(line) == ".") {
      return lines.error("%s: '.' where run %ld of %ld should be (run count too large?)", name.c_str(), r + 1, runs);
    }
    CGRASP_RETURN_IF_ERROR(read_run(lines, line, name, r, columns, values, out));
  }
  return lib::Status::ok_status();
}

// The "." that ends a planner, after the progress properties and data if the log has them.
lib::Status read_planner_end(Lines& lines, const std::string& name, long runs) {
  std::string line;
  CGRASP_RETURN_IF_ERROR(lines.require(line, "the '.' that ends a planner"));
  if (trim(line) == ".") return lib::Status::ok_status();
  const auto progress = count_of(line, "progress properties for each run");
  if (!progress) {
    return lines.error("%s: expected '.' after %ld runs, got '%s' (run count too small?)", name.c_str(), runs,
                       line.c_str());
  }
  CGRASP_RETURN_IF_ERROR(skip(lines, *progress, "the end of the progress properties"));
  CGRASP_RETURN_IF_ERROR(lines.require(line, "the progress 'N runs' line"));
  const auto progress_runs = count_of(line, "runs");
  if (!progress_runs)
    return lines.error("%s: expected 'N runs' of progress data, got '%s'", name.c_str(), line.c_str());
  CGRASP_RETURN_IF_ERROR(skip(lines, *progress_runs, "the end of the progress data"));
  CGRASP_RETURN_IF_ERROR(lines.require(line, "the '.' that ends a planner"));
  if (trim(line) != ".") return lines.error("%s: expected '.', got '%s'", name.c_str(), line.c_str());
  return lib::Status::ok_status();
}

// One planner's block, from its name line to its "." line.
lib::Status read_planner(Lines& lines, long index, long count, PlannerRuns& out) {
  std::string name;
  CGRASP_RETURN_IF_ERROR(read_planner_name(lines, index, count, name));
  out.planner = name;
  CGRASP_RETURN_IF_ERROR(skip_common_properties(lines, name));
  RunColumns columns;
  CGRASP_RETURN_IF_ERROR(read_run_properties(lines, name, columns));
  long runs = 0;
  CGRASP_RETURN_IF_ERROR(read_runs(lines, name, columns, runs, out));
  return read_planner_end(lines, name, runs);
}

}  // namespace

lib::Result<ComparisonResult> parse_benchmark_log(std::string_view text, std::string_view source_name) {
  Lines lines(text, source_name);
  ComparisonResult result;
  result.log_file = std::filesystem::path(source_name);
  long planners = 0;
  CGRASP_RETURN_IF_ERROR(read_header(lines, result.scene, planners));
  for (long i = 0; i < planners; ++i) {
    PlannerRuns runs;
    CGRASP_RETURN_IF_ERROR(read_planner(lines, i, planners, runs));
    result.planners.push_back(std::move(runs));
  }
  for (std::string line; lines.next(line);) {
    if (!trim(line).empty()) {
      return lines.error("'%s' after the last of %ld planners (planner count too small?)", line.c_str(), planners);
    }
  }
  return result;
}

lib::Result<ComparisonResult> read_benchmark_log(const std::filesystem::path& path) {
  CGRASP_ASSIGN_OR_RETURN(const std::string text,
                          lib::read_input_file(path, lib::kMaxBenchmarkLogBytes, "OMPL benchmark log"));
  return parse_benchmark_log(text, path.string());
}

std::vector<ComparisonResult> merge_benchmark_logs(std::vector<ComparisonResult> logs) {
  std::vector<ComparisonResult> scenes;
  const auto is_experiment = [&logs](std::string_view name) {
    return std::any_of(logs.begin(), logs.end(), [name](const ComparisonResult& l) { return l.scene == name; });
  };
  for (ComparisonResult& log : logs) {
    // The longest "<scene>_" prefix that is another log's experiment, if any.
    std::string scene = log.scene;
    std::string suffix;
    for (std::size_t cut = log.scene.rfind('_'); cut != std::string::npos && cut > 0;
         cut = log.scene.rfind('_', cut - 1)) {
      if (is_experiment(std::string_view(log.scene).substr(0, cut))) {
        scene = log.scene.substr(0, cut);
        suffix = log.scene.substr(cut);
        break;
      }
    }
    auto it =
        std::find_if(scenes.begin(), scenes.end(), [&scene](const ComparisonResult& s) { return s.scene == scene; });
    if (it == scenes.end()) {
      ComparisonResult fresh;
      fresh.scene = scene;
      fresh.log_file = log.log_file;
      scenes.push_back(std::move(fresh));
      it = scenes.end() - 1;
    }
    for (PlannerRuns& p : log.planners) {
      p.planner += suffix;
      it->planners.push_back(std::move(p));
    }
  }
  return scenes;
}

}  // namespace cgrasp::motion
