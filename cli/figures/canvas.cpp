#include "canvas.hpp"

#include "figure_text.hpp"
#include "support/json_input.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace smear::cli::figures {
namespace {

void set_color(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

}  // namespace

Color colormap_viridis(double t) {
  // Piecewise-linear through five samples of matplotlib's viridis.
  static const std::array<Color, 5> k{{{0.267, 0.005, 0.329, 1},
                                       {0.231, 0.322, 0.545, 1},
                                       {0.128, 0.567, 0.551, 1},
                                       {0.369, 0.789, 0.383, 1},
                                       {0.993, 0.906, 0.144, 1}}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  int i = std::min(3, static_cast<int>(t));
  double f = t - i;
  return {k[i].r + f * (k[i + 1].r - k[i].r), k[i].g + f * (k[i + 1].g - k[i].g),
          k[i].b + f * (k[i + 1].b - k[i].b), 1};
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (lo > hi) std::swap(lo, hi);
  double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span)) return {lo};
  double raw = span / std::max(1, target);
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    t.push_back(v);
  }
  return t;
}

Panel::Panel(Canvas& canvas, double x, double y, double w, double h)
    : canvas_(canvas), x_(x), y_(y), w_(w), h_(h) {
  if (std::isfinite(w) && std::isfinite(h) && w > 0 && h > 0 && w < 1e5 && h < 1e5) {
    ink_nx_ = std::max(1, static_cast<int>(std::ceil(w / kInkCell)));
    ink_ny_ = std::max(1, static_cast<int>(std::ceil(h / kInkCell)));
  }
  ink_.assign(static_cast<std::size_t>(ink_nx_) * static_cast<std::size_t>(ink_ny_), 0);
}

namespace {
/// Cell index of a device coordinate, clamped to [-1, n] before the cast (a point far
/// outside the panel would overflow the int: undefined behaviour).
int ink_cell(double offset, double cell, int n) {
  return static_cast<int>(std::clamp(std::floor(offset / cell), -1.0, static_cast<double>(n)));
}
}  // namespace

Panel::InkCells Panel::ink_cells(double X0, double Y0, double X1, double Y1) const {
  return {std::max(0, ink_cell(X0 - x_, kInkCell, ink_nx_)), std::min(ink_nx_ - 1, ink_cell(X1 - x_, kInkCell, ink_nx_)),
          std::max(0, ink_cell(Y0 - y_, kInkCell, ink_ny_)), std::min(ink_ny_ - 1, ink_cell(Y1 - y_, kInkCell, ink_ny_))};
}

void Panel::mark_ink_box(double X0, double Y0, double X1, double Y1) {
  if (!(std::isfinite(X0) && std::isfinite(Y0) && std::isfinite(X1) && std::isfinite(Y1))) return;
  const InkCells c = ink_cells(X0, Y0, X1, Y1);
  for (int j = c.j0; j <= c.j1; ++j)
    for (int i = c.i0; i <= c.i1; ++i)
      ink_[static_cast<std::size_t>(j) * static_cast<std::size_t>(ink_nx_) + static_cast<std::size_t>(i)] = 1;
}

void Panel::mark_ink_segment(double X0, double Y0, double X1, double Y1) {
  // Sampled every half cell (at most 4,097 points); points outside the panel mark nothing.
  if (!(std::isfinite(X0) && std::isfinite(Y0) && std::isfinite(X1) && std::isfinite(Y1))) return;
  const double len = std::hypot(X1 - X0, Y1 - Y0);
  const int n = static_cast<int>(std::min(4096.0, std::ceil(len / (0.5 * kInkCell))));
  for (int k = 0; k <= n; ++k) {
    const double t = n > 0 ? static_cast<double>(k) / n : 0.0;
    mark_ink(X0 + t * (X1 - X0), Y0 + t * (Y1 - Y0));
  }
}

std::size_t Panel::ink_in(double bx, double by, double bw, double bh) const {
  std::size_t n = 0;
  const InkCells c = ink_cells(bx, by, bx + bw, by + bh);
  for (int j = c.j0; j <= c.j1; ++j)
    for (int i = c.i0; i <= c.i1; ++i)
      n += ink_[static_cast<std::size_t>(j) * static_cast<std::size_t>(ink_nx_) + static_cast<std::size_t>(i)];
  return n;
}

void Panel::set_limits(double x_lo, double x_hi, double y_lo, double y_hi) {
  if (x_lo == x_hi) { x_lo -= 0.5; x_hi += 0.5; }
  if (y_lo == y_hi) { y_lo -= 0.5; y_hi += 0.5; }
  x_lo_ = x_lo; x_hi_ = x_hi; y_lo_ = y_lo; y_hi_ = y_hi;
}

void Panel::set_labels(const std::string& x_label, const std::string& y_label) {
  x_label_ = x_label;
  y_label_ = y_label;
}
void Panel::set_title(const std::string& title) { title_ = title; }

double Panel::px(double x) const { return x_ + (x - x_lo_) / (x_hi_ - x_lo_) * w_; }
double Panel::py(double y) const { return y_ + h_ - (y - y_lo_) / (y_hi_ - y_lo_) * h_; }

void Panel::draw_axes(bool grid) {
  cairo_t* cr = canvas_.cr();
  auto xt = nice_ticks(x_lo_, x_hi_);
  auto yt = nice_ticks(y_lo_, y_hi_);
  double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
  double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  cairo_save(cr);
  cairo_set_line_width(cr, 0.5);
  for (double v : xt) {
    double X = px(v);
    if (grid) {
      set_color(cr, {0.88, 0.88, 0.88, 1});
      cairo_move_to(cr, X, y_);
      cairo_line_to(cr, X, y_ + h_);
      cairo_stroke(cr);
    }
    set_color(cr, palette::black);
    cairo_move_to(cr, X, y_ + h_);
    cairo_line_to(cr, X, y_ + h_ + 4);
    cairo_stroke(cr);
    canvas_.text(X, y_ + h_ + 15, format_tick(v, xstep), 9, palette::black, 0.5);
  }
  for (double v : yt) {
    double Y = py(v);
    if (grid) {
      set_color(cr, {0.88, 0.88, 0.88, 1});
      cairo_move_to(cr, x_, Y);
      cairo_line_to(cr, x_ + w_, Y);
      cairo_stroke(cr);
    }
    set_color(cr, palette::black);
    cairo_move_to(cr, x_ - 4, Y);
    cairo_line_to(cr, x_, Y);
    cairo_stroke(cr);
    canvas_.text(x_ - 6, Y + 3, format_tick(v, ystep), 9, palette::black, 1.0);
  }
  cairo_set_line_width(cr, 1.0);
  set_color(cr, palette::black);
  cairo_rectangle(cr, x_, y_, w_, h_);
  cairo_stroke(cr);
  cairo_restore(cr);
  if (!x_label_.empty()) canvas_.text(x_ + w_ / 2, y_ + h_ + 32, x_label_, 10, palette::black, 0.5);
  if (!y_label_.empty()) {
    canvas_.text(x_ - 44, y_ + h_ / 2, y_label_, 10, palette::black, 0.5, -90.0);
  }
  if (!title_.empty()) canvas_.text(x_ + w_ / 2, y_ - 8, title_, 11, palette::black, 0.5, 0, true);
}

void Panel::clip() {
  cairo_t* cr = canvas_.cr();
  cairo_save(cr);
  cairo_rectangle(cr, x_, y_, w_, h_);
  cairo_clip(cr);
}
void Panel::unclip() { cairo_restore(canvas_.cr()); }

namespace {
const double kDashPattern[] = {5.0, 3.0};  // Panel::line's dashes, and the legends' samples
}  // namespace

void Canvas::key_line(double x, double y, double length, Color c, double width, bool dashed) {
  cairo_save(cr_);
  set_color(cr_, c);
  cairo_set_line_width(cr_, width);
  if (dashed) cairo_set_dash(cr_, kDashPattern, 2, 0);
  cairo_move_to(cr_, x, y);
  cairo_line_to(cr_, x + length, y);
  cairo_stroke(cr_);
  cairo_restore(cr_);
}

void Panel::line(const std::vector<double>& x, const std::vector<double>& y, Color c,
                 double width, bool dashed) {
  cairo_t* cr = canvas_.cr();
  cairo_save(cr);
  cairo_rectangle(cr, x_, y_, w_, h_);
  cairo_clip(cr);
  set_color(cr, c);
  cairo_set_line_width(cr, width);
  if (dashed) cairo_set_dash(cr, kDashPattern, 2, 0);
  bool pen = false;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      pen = false;
      continue;
    }
    if (pen) {
      mark_ink_segment(px(x[i - 1]), py(y[i - 1]), px(x[i]), py(y[i]));
      cairo_line_to(cr, px(x[i]), py(y[i]));
    } else {
      mark_ink(px(x[i]), py(y[i]));
      cairo_move_to(cr, px(x[i]), py(y[i]));
    }
    pen = true;
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Panel::markers(const std::vector<double>& x, const std::vector<double>& y, Color c,
                    double radius, bool open) {
  cairo_t* cr = canvas_.cr();
  cairo_save(cr);
  set_color(cr, c);
  cairo_set_line_width(cr, 1.2);
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    cairo_new_sub_path(cr);
    mark_ink(px(x[i]), py(y[i]), radius);
    cairo_arc(cr, px(x[i]), py(y[i]), radius, 0, 2 * M_PI);
    if (open) cairo_stroke(cr);
    else cairo_fill(cr);
  }
  cairo_restore(cr);
}

void Panel::rect(double x0, double y0, double x1, double y1, Color fill) {
  cairo_t* cr = canvas_.cr();
  set_color(cr, fill);
  double X0 = px(x0), X1 = px(x1), Y0 = py(y0), Y1 = py(y1);
  cairo_rectangle(cr, std::min(X0, X1), std::min(Y0, Y1), std::abs(X1 - X0), std::abs(Y1 - Y0));
  cairo_fill(cr);
  // the whole rectangle is ink (a bed's bar, a band): the cells it covers, in the panel
  mark_ink_box(std::min(X0, X1), std::min(Y0, Y1), std::max(X0, X1), std::max(Y0, Y1));
}

void Panel::polygon(const std::vector<double>& x, const std::vector<double>& y, Color fill,
                    bool outline) {
  if (x.empty()) return;
  cairo_t* cr = canvas_.cr();
  set_color(cr, fill);
  cairo_move_to(cr, px(x[0]), py(y[0]));
  for (std::size_t i = 1; i < std::min(x.size(), y.size()); ++i) cairo_line_to(cr, px(x[i]), py(y[i]));
  cairo_close_path(cr);
  // its edges count as ink (the interior of a band is left to what is drawn over it)
  for (std::size_t i = 1; i < std::min(x.size(), y.size()); ++i)
    mark_ink_segment(px(x[i - 1]), py(y[i - 1]), px(x[i]), py(y[i]));
  if (outline) {
    cairo_fill_preserve(cr);
    set_color(cr, palette::black);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

void Panel::text(double x, double y, const std::string& s, double size, Color c) {
  canvas_.text(px(x), py(y), s, size, c);
}

void Panel::legend(const std::vector<std::pair<std::string, Color>>& entries, bool left,
                   bool as_boxes, const std::vector<bool>& dashed, const std::vector<bool>& marker) {
  if (entries.empty()) return;
  cairo_t* cr = canvas_.cr();
  double row = 14, pad = 6, maxw = 0;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 9);
  for (const auto& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.first.c_str(), &ext);
    maxw = std::max(maxw, ext.x_advance);
  }
  double bw = maxw + 30 + 2 * pad, bh = row * entries.size() + 2 * pad;
  // The corner whose box covers the least ink (a fixed top-right legend hid the SGR line
  // where it ran high, and the smear bands of the triangle diagram; helper qa).
  const double right = x_ + w_ - bw - 8, left_x = x_ + 8, top = y_ + 8, bottom = y_ + h_ - bh - 8;
  const std::array<std::pair<double, double>, 4> corners =
      left ? std::array<std::pair<double, double>, 4>{{{left_x, top}, {right, top}, {left_x, bottom}, {right, bottom}}}
           : std::array<std::pair<double, double>, 4>{{{right, top}, {left_x, top}, {right, bottom}, {left_x, bottom}}};
  double bx = corners[0].first, by = corners[0].second;
  std::size_t least = ink_in(bx, by, bw, bh);
  for (std::size_t c = 1; c < corners.size() && least > 0; ++c) {
    const std::size_t n = ink_in(corners[c].first, corners[c].second, bw, bh);
    if (n < least) {
      least = n;
      bx = corners[c].first;
      by = corners[c].second;
    }
  }
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, bx, by, bw, bh);
  cairo_fill_preserve(cr);
  set_color(cr, palette::grey);
  cairo_set_line_width(cr, 0.5);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    double yy = by + pad + row * (i + 0.5);
    set_color(cr, entries[i].second);
    if (as_boxes) {
      cairo_rectangle(cr, bx + pad, yy - 5, 18, 10);
      cairo_fill(cr);
    } else if (i < marker.size() && marker[i]) {
      cairo_set_line_width(cr, 1.2);
      cairo_new_sub_path(cr);
      cairo_arc(cr, bx + pad + 9, yy, 3.5, 0, 2 * M_PI);
      cairo_stroke(cr);
    } else {
      canvas_.key_line(bx + pad, yy, 18, entries[i].second, 2, i < dashed.size() && dashed[i]);
    }
    canvas_.text(bx + pad + 24, yy + 3, entries[i].first, 9);
  }
}

std::string valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) {
    return k < s.size() && byte(k) >= lo && byte(k) <= hi;
  };
  for (std::size_t i = 0; i < s.size();) {
    const unsigned b = byte(i);
    std::size_t n = 0;  // length of a valid sequence at i, 0 if none
    if (b < 0x80) n = 1;
    else if (b >= 0xC2 && b <= 0xDF) n = cont(i + 1) ? 2 : 0;
    else if (b >= 0xE0 && b <= 0xEF) {
      const unsigned lo = b == 0xE0 ? 0xA0 : 0x80, hi = b == 0xED ? 0x9F : 0xBF;
      n = cont(i + 1, lo, hi) && cont(i + 2) ? 3 : 0;
    } else if (b >= 0xF0 && b <= 0xF4) {
      const unsigned lo = b == 0xF0 ? 0x90 : 0x80, hi = b == 0xF4 ? 0x8F : 0xBF;
      n = cont(i + 1, lo, hi) && cont(i + 2) && cont(i + 3) ? 4 : 0;
    }
    if (n == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

Canvas::Canvas(std::string path, double width_pt, double height_pt)
    : path_(std::move(path)), width_(width_pt), height_(height_pt) {
  format_ = figure_format_of(path_);
  // The temporary, and at save() the commit, of every other output: a symbolic link is
  // followed (its target replaced, the link kept) and a FIFO or device is written into (a
  // figure used to replace the link or FIFO itself; helper qa). It is removed on a stop
  // signal and by the destructor unless saved.
  out_ = std::make_unique<AtomicOutput>(path_);
  if (format_ == ".png") {
    // 2x device scale for a crisp raster.
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width_ * 2),
                                          static_cast<int>(height_ * 2));
  } else if (format_ == ".svg") {
    surface_ = cairo_svg_surface_create(temporary_path().c_str(), width_, height_);
  } else if (format_ == ".pdf") {
    surface_ = cairo_pdf_surface_create(temporary_path().c_str(), width_, height_);
  } else {
    throw std::invalid_argument(path_ + ": unsupported figure format '" + format_ +
                                "' (use .png, .svg or .pdf)");
  }
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface_);
    throw std::runtime_error(path_ + ": cannot create drawing surface");
  }
  cr_ = cairo_create(surface_);
  if (format_ == ".png") cairo_scale(cr_, 2.0, 2.0);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

const std::string& Canvas::temporary_path() const { return out_->tmp(); }

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void Canvas::text(double x, double y, const std::string& raw, double size, Color c, double align_x,
                  double rotate_deg, bool bold) {
  const std::string s = valid_utf8(raw);
  cairo_save(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, s.c_str(), &ext);
  if (rotate_deg == 0) {
    // Horizontal text stays on the canvas: shrink it to the canvas width if it is wider
    // (a long title on a narrow figure), then slide it inside the edges.
    const double room = width_ - 4.0;
    if (ext.x_advance > room && ext.x_advance > 0) {
      cairo_set_font_size(cr_, std::max(5.0, size * room / ext.x_advance));
      cairo_text_extents(cr_, s.c_str(), &ext);
    }
    const double left = x - align_x * ext.x_advance;
    if (left < 2.0) x += 2.0 - left;
    else if (left + ext.x_advance > width_ - 2.0) x -= left + ext.x_advance - (width_ - 2.0);
  }
  cairo_translate(cr_, x, y);
  if (rotate_deg != 0) cairo_rotate(cr_, rotate_deg * M_PI / 180.0);
  set_color(cr_, c);
  cairo_move_to(cr_, -align_x * ext.x_advance, 0);
  cairo_show_text(cr_, s.c_str());
  cairo_restore(cr_);
}

void Canvas::colorbar(double x, double y, double w, double h, double lo, double hi,
                      const std::string& label) {
  const int n = 64;
  for (int i = 0; i < n; ++i) {
    set_color(cr_, colormap_viridis((i + 0.5) / n));
    cairo_rectangle(cr_, x + w * i / n, y, w / n + 0.5, h);
    cairo_fill(cr_);
  }
  set_color(cr_, palette::black);
  cairo_set_line_width(cr_, 0.6);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_stroke(cr_);
  // min and max beside the bar's ends, the label under it (on a narrow bar the three
  // would overlap on one line)
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", lo);
  text(x - 4, y + h / 2 + 3.5, buf, 9, palette::black, 1.0);
  std::snprintf(buf, sizeof buf, "%.3g", hi);
  text(x + w + 4, y + h / 2 + 3.5, buf, 9, palette::black, 0.0);
  text(x + w / 2, y + h + 11, label, 9, palette::black, 0.5);
}

void Canvas::save() {
  // A drawing call that failed (e.g. out of memory on a huge string) puts the context in an
  // error state and makes every later call a no-op; the surface would still be written,
  // half drawn, with exit 0 (helper qa). Refuse it instead.
  const cairo_status_t drawn = cairo_status(cr_);
  if (drawn != CAIRO_STATUS_SUCCESS) {
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    throw std::runtime_error(path_ + ": cannot draw figure: " + cairo_status_to_string(drawn));
  }
  cairo_destroy(cr_);
  cr_ = nullptr;
  cairo_status_t st = CAIRO_STATUS_SUCCESS;
  if (format_ == ".png") {
    cairo_surface_flush(surface_);
    st = cairo_surface_write_to_png(surface_, temporary_path().c_str());
  } else {
    cairo_surface_finish(surface_);
    st = cairo_surface_status(surface_);
  }
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path_ + ": cannot write figure: " + cairo_status_to_string(st));
  }
  out_->commit();
}

}  // namespace smear::cli::figures
