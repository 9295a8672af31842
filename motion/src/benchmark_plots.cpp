#include "cgrasp/motion/benchmark_plots.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cgrasp/motion/mbm_benchmark.hpp"

// cairo's headers decide: binaries that call the plots link PkgConfig::CAIRO (the cgrasp tool
// does); the others never pull this object out of the static library.
#if __has_include(<cairo/cairo.h>) && !defined(CGRASP_MOTION_NO_CAIRO)
#define CGRASP_MOTION_HAS_CAIRO 1
#include <cairo/cairo.h>
#endif

namespace cgrasp::motion {

std::string plot_file_stem(std::string_view scene) {
  constexpr std::size_t kMaxStemBytes = 96;
  std::string stem;
  for (const char ch : scene.substr(0, kMaxStemBytes)) {
    const bool plain = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                       ch == '-' || (ch == '.' && !stem.empty() && stem.back() != '.');
    stem += plain ? ch : '_';
  }
  return stem.empty() ? std::string("scene") : stem;
}

#if defined(CGRASP_MOTION_HAS_CAIRO)
namespace {

constexpr int kWidth = 1400;
constexpr int kHeight = 600;
constexpr double kLeft = 80;
constexpr double kRight = 20;
constexpr double kTop = 50;
constexpr double kBottom = 150;

struct Chart {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  double y_min = 0;
  double y_max = 1;
  bool log_scale = false;
  std::size_t columns = 1;

  double y(double v) const {
    const double a = log_scale ? std::log10(std::max(v, y_min)) : v;
    const double lo = log_scale ? std::log10(y_min) : y_min;
    const double hi = log_scale ? std::log10(y_max) : y_max;
    const double t = hi > lo ? (a - lo) / (hi - lo) : 0.0;
    return kHeight - kBottom - t * (kHeight - kTop - kBottom);
  }
  double x(std::size_t column) const {
    return kLeft + (static_cast<double>(column) + 0.5) * (kWidth - kLeft - kRight) / static_cast<double>(columns);
  }
  double column_width() const { return (kWidth - kLeft - kRight) / static_cast<double>(columns); }
};

void text(cairo_t* cr, double x, double y, const std::string& s, double size, double angle = 0.0, bool right = false) {
  cairo_save(cr);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_move_to(cr, x, y);
  cairo_rotate(cr, angle);
  if (right) cairo_rel_move_to(cr, -ext.width, 0);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

// Axis ticks at round values within [lo, hi]: on a log axis the decades, and 2 and 5 times
// them when fewer than four decades show; on a linear one steps of 1, 2 or 5 times a power of
// ten, about five of them.
std::vector<double> ticks(double lo, double hi, bool log_scale) {
  std::vector<double> out;
  if (log_scale) {
    if (!(lo > 0) || !std::isfinite(hi)) return {lo, hi};
    for (const bool fine : {false, true}) {
      out.clear();
      for (double decade = std::pow(10.0, std::floor(std::log10(lo))); decade <= hi; decade *= 10.0) {
        for (const double m : {1.0, 2.0, 5.0}) {
          if ((m == 1.0 || fine) && decade * m >= lo * (1 - 1e-9) && decade * m <= hi * (1 + 1e-9)) {
            out.push_back(decade * m);
          }
        }
      }
      if (out.size() >= 4) break;
    }
    return out;
  }
  const double raw = (hi - lo) / 5.0;
  if (!(raw > 0) || !std::isfinite(raw)) return {lo, hi};
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * power;
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  }
  for (double v = std::ceil(lo / step) * step; v <= hi * (1 + 1e-9); v += step) out.push_back(v);
  return out;
}

Chart begin(const std::string& title, const std::string& y_label, const std::vector<std::string>& labels, double y_min,
            double y_max, bool log_scale) {
  Chart c;
  c.surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight);
  c.cr = cairo_create(c.surface);
  c.y_min = y_min;
  c.y_max = y_max;
  c.log_scale = log_scale;
  c.columns = std::max<std::size_t>(1, labels.size());
  cairo_t* cr = c.cr;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, kLeft, 30, title, 18);
  {
    cairo_set_font_size(cr, 14);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, y_label.c_str(), &ext);
    text(cr, 22, (kTop + kHeight - kBottom + ext.width) / 2, y_label, 14, -M_PI / 2);  // centred on the axis
  }
  // Every other column shaded, so that a label can be followed up to its bar or box among
  // the 37 of the full comparison.
  cairo_set_source_rgb(cr, 0.95, 0.95, 0.97);
  for (std::size_t i = 1; i < labels.size(); i += 2) {
    cairo_rectangle(cr, c.x(i) - c.column_width() / 2, kTop, c.column_width(), kHeight - kBottom - kTop);
  }
  cairo_fill(cr);
  // Axis, ticks and grid.
  cairo_set_line_width(cr, 1);
  for (const double v : ticks(y_min, y_max, log_scale)) {
    const double yy = c.y(v);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, kLeft, yy);
    cairo_line_to(cr, kWidth - kRight, yy);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    text(cr, kLeft - 6, yy + 4, buf, 11, 0, true);
  }
  cairo_move_to(cr, kLeft, kTop);
  cairo_line_to(cr, kLeft, kHeight - kBottom);
  cairo_line_to(cr, kWidth - kRight, kHeight - kBottom);
  cairo_stroke(cr);
  // Labels rotated, ending under their column's centre (so the last one stays inside the
  // image); smaller where columns are narrow.
  const double label_pt = c.column_width() < 16 ? 9 : 12;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    text(cr, c.x(i) + 4, kHeight - kBottom + 12, labels[i], label_pt, -M_PI / 2.6, true);
  }
  return c;
}

lib::Status finish(Chart& c, const std::filesystem::path& file) {
  cairo_destroy(c.cr);
  const cairo_status_t st = cairo_surface_write_to_png(c.surface, file.c_str());
  cairo_surface_destroy(c.surface);
  if (st != CAIRO_STATUS_SUCCESS) {
    return lib::make_error(lib::ErrorCode::kIoError, "%s: %s", file.c_str(), cairo_status_to_string(st));
  }
  return lib::Status::ok_status();
}

// box_plot()'s steps.

struct PlotValues {
  std::vector<std::vector<double>> per_planner;  // finite ones: a log read back may hold inf or nan
  double lo = 1e300;
  double hi = 0;
};

// Every planner's finite times (time) or path lengths, and their range over all planners.
PlotValues finite_values(const ComparisonResult& r, bool time) {
  PlotValues out;
  for (const auto& p : r.planners) {
    out.per_planner.emplace_back();
    for (const double v : time ? p.time_s : p.length_rad) {
      if (!std::isfinite(v)) continue;
      out.per_planner.back().push_back(v);
      out.lo = std::min(out.lo, v);
      out.hi = std::max(out.hi, v);
    }
  }
  return out;
}

// Column i's box (quartiles, median line), whiskers (the farthest values within 1.5 IQR of
// the box) and the values beyond them as circles.
void draw_box(const Chart& c, std::size_t i, const std::vector<double>& v) {
  cairo_t* cr = c.cr;
  const double q1 = percentile(v, 0.25);
  const double q2 = percentile(v, 0.5);
  const double q3 = percentile(v, 0.75);
  const double iqr = q3 - q1;
  double wlo = q3;
  double whi = q1;
  for (const double x : v) {
    if (x >= q1 - 1.5 * iqr) wlo = std::min(wlo, x);
    if (x <= q3 + 1.5 * iqr) whi = std::max(whi, x);
  }
  const double cx = c.x(i);
  const double w = 0.3 * c.column_width();
  cairo_set_source_rgb(cr, 0.55, 0.70, 0.90);
  cairo_rectangle(cr, cx - w, c.y(q3), 2 * w, c.y(q1) - c.y(q3));
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, cx - w, c.y(q2));
  cairo_line_to(cr, cx + w, c.y(q2));
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, cx, c.y(q3));
  cairo_line_to(cr, cx, c.y(whi));
  cairo_move_to(cr, cx, c.y(q1));
  cairo_line_to(cr, cx, c.y(wlo));
  cairo_move_to(cr, cx - w / 2, c.y(whi));
  cairo_line_to(cr, cx + w / 2, c.y(whi));
  cairo_move_to(cr, cx - w / 2, c.y(wlo));
  cairo_line_to(cr, cx + w / 2, c.y(wlo));
  cairo_stroke(cr);
  for (const double x : v) {
    if (x < wlo || x > whi) {
      cairo_arc(cr, cx, c.y(x), 2.5, 0, 2 * M_PI);
      cairo_stroke(cr);
    }
  }
}

lib::Status box_plot(const ComparisonResult& r, bool time, const std::filesystem::path& file) {
  std::vector<std::string> labels;
  for (const auto& p : r.planners) labels.push_back(p.planner);
  const PlotValues values = finite_values(r, time);
  double lo = values.lo;
  double hi = values.hi;
  if (hi <= 0) {
    lo = 1e-4;
    hi = 1;
  }
  // Times span several decades; raw path lengths often more than one (one 240 rad outlier
  // squeezes the 6 to 30 rad of most planners into the bottom of a linear axis).
  const bool log_scale = time || (lo > 0 && hi > 10 * lo);
  if (log_scale) {
    lo = std::max(lo * 0.8, 1e-5);
    hi *= 1.25;
  } else {
    lo = 0;
    hi *= 1.1;
  }
  Chart c = begin(r.scene + (time ? ": computing time of all runs (lower is better)"
                                  : ": path length of solved runs (lower is better)"),
                  std::string(time ? "time [s]" : "length [rad]") + (log_scale ? ", log scale" : ""), labels, lo, hi,
                  log_scale);
  for (std::size_t i = 0; i < r.planners.size(); ++i) {
    if (values.per_planner[i].empty()) {
      // An empty column says why, instead of looking like a missing planner.
      cairo_set_source_rgb(c.cr, 0.45, 0.45, 0.45);
      text(c.cr, c.x(i) + 4, kHeight - kBottom - 8, time ? "no runs" : "no solved run", 11, -M_PI / 2);
      cairo_set_source_rgb(c.cr, 0, 0, 0);
      continue;
    }
    draw_box(c, i, values.per_planner[i]);
  }
  return finish(c, file);
}

}  // namespace

lib::Status write_comparison_plots(const ComparisonResult& r, const std::filesystem::path& out_dir) {
  std::vector<std::string> labels;
  for (const auto& p : r.planners) labels.push_back(p.planner);
  Chart c = begin(r.scene + ": solved runs (higher is better)", "solved [%]", labels, 0, 100, false);
  for (std::size_t i = 0; i < r.planners.size(); ++i) {
    const double pct = r.planners[i].solved_percent();
    const double w = 0.35 * c.column_width();
    cairo_set_source_rgb(c.cr, 0.30, 0.60, 0.35);
    cairo_rectangle(c.cr, c.x(i) - w, c.y(pct), 2 * w, c.y(0) - c.y(pct));
    cairo_fill(c.cr);
    // The value above the bar: 37 bars are hard to read off the axis.
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.0f", pct);
    cairo_set_source_rgb(c.cr, 0, 0, 0);
    cairo_save(c.cr);
    cairo_set_font_size(c.cr, 10);
    cairo_text_extents_t ext;
    cairo_text_extents(c.cr, buf, &ext);
    cairo_restore(c.cr);
    text(c.cr, c.x(i) - ext.width / 2 - ext.x_bearing, c.y(pct) - 4, buf, 10);
  }
  const std::string stem = plot_file_stem(r.scene);
  CGRASP_RETURN_IF_ERROR(finish(c, out_dir / (stem + "_solved.png")));
  CGRASP_RETURN_IF_ERROR(box_plot(r, true, out_dir / (stem + "_time.png")));
  return box_plot(r, false, out_dir / (stem + "_length.png"));
}

#else

lib::Status write_comparison_plots(const ComparisonResult&, const std::filesystem::path&) {
  return lib::make_error(lib::ErrorCode::kUnavailable, "plots: cgrasp_motion was built without cairo");
}

#endif

}  // namespace cgrasp::motion
