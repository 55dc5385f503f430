// Particle snapshot pictures (particle_snapshot.hpp).
#include "figures/particle_snapshot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "figures/canvas.hpp"

namespace smear::cli::figures {
namespace {

constexpr double kPi = 3.14159265358979323846;

Color darker(Color c, double f) { return {c.r * f, c.g * f, c.b * f, c.a}; }

/// The material key: entries laid out left to right in rows no wider than `room` [pt],
/// each a disc swatch, a gap and its label at `size` pt (widths measured with Cairo's
/// own font metrics, the font Canvas::text uses).
struct KeyEntry {
  std::string label;
  Color color;
  double x = 0;  ///< offset of the swatch from the row's left end
  int row = 0;
};
constexpr double kKeySize = 9, kKeySwatch = 4.0, kKeyGap = 4, kKeySpacing = 14, kKeyRowHeight = 13;

double lay_out_key(std::vector<KeyEntry>& entries, double room, std::vector<double>& row_width) {
  cairo_surface_t* probe = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(probe);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, kKeySize);
  double x = 0;
  int row = 0;
  row_width.assign(1, 0.0);
  for (auto& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.label.c_str(), &ext);
    const double w = 2 * kKeySwatch + kKeyGap + ext.x_advance;
    if (x > 0 && x + w > room) {
      ++row;
      x = 0;
      row_width.push_back(0.0);
    }
    e.x = x;
    e.row = row;
    row_width[static_cast<std::size_t>(row)] = x + w;
    x += w + kKeySpacing;
  }
  cairo_destroy(cr);
  cairo_surface_destroy(probe);
  return static_cast<double>(row + 1) * kKeyRowHeight;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

void draw_particle_snapshot(const sdem::ParticleState& s, const std::vector<sdem::Wall>& walls,
                            const std::vector<std::uint8_t>& source, const SnapshotStyle& style,
                            const std::string& path) {
  const std::size_t n = s.size();
  SnapshotWindow w = style.window;
  if (!(w.x_hi > w.x_lo && w.y_hi > w.y_lo)) {
    w = {1e9, -1e9, 1e9, -1e9};
    for (std::size_t i = 0; i < n; ++i) {
      w.x_lo = std::min(w.x_lo, s.x[i] - s.radius[i]);
      w.x_hi = std::max(w.x_hi, s.x[i] + s.radius[i]);
      w.y_lo = std::min(w.y_lo, s.y[i] - s.radius[i]);
      w.y_hi = std::max(w.y_hi, s.y[i] + s.radius[i]);
    }
    if (n == 0) w = {0, 1, 0, 1};
  }
  std::size_t caption_lines = 0;  // the guides' labels, one line each under the picture
  for (const auto& g : style.guides) caption_lines += g.label.empty() ? 0 : 1;
  const Color sediment{0.98, 0.93, 0.70, 1};
  std::vector<KeyEntry> key;
  std::vector<double> key_row_width;
  double key_height = 0;
  if (style.field == SnapshotField::material) {
    bool any_sediment = false, any_streak = false;
    for (std::size_t i = 0; i < n; ++i) {
      any_streak = any_streak || s.tag[i] % 2 == 1;
      any_sediment = any_sediment || s.tag[i] / 2 >= style.layer_count;
    }
    key.push_back({style.source_label.empty() ? "source bed" : valid_utf8(style.source_label), palette::clay});
    key.push_back({"other layers", palette::sand});
    if (any_sediment) key.push_back({"laid down during faulting", sediment});
    if (any_streak) key.push_back({"marker streaks", darker(palette::sand, 0.62)});
    key_height = lay_out_key(key, style.width_pt - 20, key_row_width);
  }
  const double mb_base = style.field == SnapshotField::material ? 45 + key_height : 80;
  const double ml = 55, mr = 20, mt = 28, mb = mb_base + (caption_lines ? 12.0 * double(caption_lines) + 6 : 0);
  const double pw = style.width_pt - ml - mr;
  const double ph = pw * (w.y_hi - w.y_lo) / (w.x_hi - w.x_lo);
  Canvas canvas(path, style.width_pt, ph + mt + mb);
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  Panel panel(canvas, ml, mt, pw, ph);
  panel.set_limits(100 * w.x_lo, 100 * w.x_hi, 100 * w.y_lo, 100 * w.y_hi);
  panel.set_labels("x [cm]", "y [cm]");
  panel.set_title(style.title);

  // field values and colour range
  std::vector<double> value(n, 0.0);
  if (style.field == SnapshotField::speed)
    for (std::size_t i = 0; i < n; ++i) value[i] = 100.0 * std::hypot(s.vx[i], s.vy[i]);
  if (style.field == SnapshotField::mean_stress)
    for (std::size_t i = 0; i < n; ++i) value[i] = 1e-3 * s.mean_stress_pa(i);
  double lo = style.lo, hi = style.hi;
  if (style.field != SnapshotField::material && !(hi > lo)) {
    // 0 .. 99th percentile of the speed; 0 .. 95th of p, whose per-particle values scatter
    // widely (small discs carry large Love–Weber stresses)
    lo = 0;
    hi = percentile(value, style.field == SnapshotField::mean_stress ? 0.95 : 0.99);
    if (!(hi > lo)) hi = lo + 1;
  }
  const double scale = pw / (w.x_hi - w.x_lo);  // points per metre
  panel.clip();
  for (std::size_t i = 0; i < n; ++i) {
    if (s.x[i] + s.radius[i] < w.x_lo || s.x[i] - s.radius[i] > w.x_hi ||
        s.y[i] + s.radius[i] < w.y_lo || s.y[i] - s.radius[i] > w.y_hi)
      continue;
    Color c;
    if (style.field == SnapshotField::material) {
      const bool streak = s.tag[i] % 2 == 1;
      const bool sed = s.tag[i] / 2 >= style.layer_count;
      c = source.size() == n && source[i] ? palette::clay : (sed ? sediment : palette::sand);
      if (streak) c = darker(c, 0.62);
    } else {
      c = colormap_viridis(std::clamp((value[i] - lo) / (hi - lo), 0.0, 1.0));
    }
    cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
    cairo_arc(cr, panel.px(100 * s.x[i]), panel.py(100 * s.y[i]),
              std::max(0.35, s.radius[i] * scale), 0, 2 * kPi);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.5);
  for (const auto& wl : walls) {
    cairo_move_to(cr, panel.px(100 * wl.x0), panel.py(100 * wl.y0));
    cairo_line_to(cr, panel.px(100 * wl.x1), panel.py(100 * wl.y1));
    cairo_stroke(cr);
  }
  panel.unclip();
  // overlays: dark on the material colours, light on viridis
  const bool on_field = style.field != SnapshotField::material;
  const Color trace_color = on_field ? Color{1, 1, 1, 1} : palette::black;
  const Color guide_color = on_field ? Color{0.98, 0.55, 0.10, 1} : Color{0.10, 0.35, 0.85, 1};
  if (!style.trace.empty()) {
    std::vector<double> tx, ty;
    for (const auto& [x, y] : style.trace) {
      tx.push_back(100 * x);
      ty.push_back(100 * y);
    }
    panel.line(tx, ty, trace_color, 1.8);
  }
  double caption_y = mt + ph + mb_base + 8;
  for (const auto& g : style.guides) {
    if (g.segment) panel.line({100 * g.x0, 100 * g.x1}, {100 * g.y0, 100 * g.y1}, guide_color, 2.0, true);
    if (g.label.empty()) continue;
    // a label without a segment is plain black: its colour would stand for a dashed line
    canvas.text(0.5 * style.width_pt, caption_y, g.label, 9,
                on_field || !g.segment ? palette::black : guide_color, 0.5);
    caption_y += 12;
  }
  panel.draw_axes(false);
  for (const auto& e : key) {  // centred rows under the x-axis label
    const double row_w = key_row_width[static_cast<std::size_t>(e.row)];
    const double x0 = 0.5 * style.width_pt - 0.5 * row_w + e.x;
    const double yc = mt + ph + 45 + kKeyRowHeight * (e.row + 0.5) - 2;
    cairo_new_path(cr);
    cairo_arc(cr, x0 + kKeySwatch, yc, kKeySwatch, 0, 2 * kPi);
    cairo_set_source_rgba(cr, e.color.r, e.color.g, e.color.b, e.color.a);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);  // the pale swatches need an edge on white
    cairo_set_line_width(cr, 0.5);
    cairo_stroke(cr);
    canvas.text(x0 + 2 * kKeySwatch + kKeyGap, yc + 0.36 * kKeySize, e.label, kKeySize);
  }
  if (style.field == SnapshotField::speed)
    canvas.colorbar(ml + 0.25 * pw, mt + ph + 40, 0.5 * pw, 10, lo, hi, "particle speed [cm/s]");
  if (style.field == SnapshotField::mean_stress)
    canvas.colorbar(ml + 0.25 * pw, mt + ph + 40, 0.5 * pw, 10, lo, hi, "mean stress p [kPa]");
  canvas.save();
}

}  // namespace smear::cli::figures
