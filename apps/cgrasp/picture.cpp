#include "picture.hpp"

#include <string>

namespace cgrasp::app {

Picture::Picture(int width_px, int height_px, std::uint32_t background_rgb)
    : width_(width_px),
      height_(height_px),
      surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px, height_px)),
      cr_(cairo_create(surface_)) {
  set_colour(background_rgb);
  cairo_paint(cr_);
}

Picture::~Picture() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Picture::set_colour(std::uint32_t rgb) {
  cairo_set_source_rgb(cr_, ((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0);
}

void Picture::dot(double x, double y, double radius_px, std::uint32_t rgb) {
  set_colour(rgb);
  cairo_rectangle(cr_, x - radius_px, y - radius_px, 2.0 * radius_px, 2.0 * radius_px);
  cairo_fill(cr_);
}

void Picture::line(double x0, double y0, double x1, double y1, double width_px, std::uint32_t rgb) {
  set_colour(rgb);
  cairo_set_line_width(cr_, width_px);
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  cairo_stroke(cr_);
}

void Picture::rectangle(double x, double y, double w, double h, std::uint32_t rgb, bool fill) {
  set_colour(rgb);
  cairo_rectangle(cr_, x, y, w, h);
  if (fill) {
    cairo_fill(cr_);
  } else {
    cairo_set_line_width(cr_, 1.0);
    cairo_stroke(cr_);
  }
}

void Picture::text(double x, double y, std::string_view s, double size_px, std::uint32_t rgb) {
  set_colour(rgb);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size_px);
  cairo_move_to(cr_, x, y);
  const std::string text(s);
  cairo_show_text(cr_, text.c_str());
}

lib::Status Picture::save_png(const std::filesystem::path& file) const {
  cairo_surface_flush(surface_);
  const cairo_status_t status = cairo_surface_write_to_png(surface_, file.c_str());
  if (status != CAIRO_STATUS_SUCCESS) {
    return lib::make_error(lib::ErrorCode::kIoError, "cannot write %s: %s", file.c_str(),
                           cairo_status_to_string(status));
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::app
