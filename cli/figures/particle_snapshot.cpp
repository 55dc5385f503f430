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
  const double mb_base = style.field == SnapshotField::material ? 45 : 80;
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
  const Color sediment{0.98, 0.93, 0.70, 1};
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
    panel.line({100 * g.x0, 100 * g.x1}, {100 * g.y0, 100 * g.y1}, guide_color, 2.0, true);
    if (g.label.empty()) continue;
    canvas.text(0.5 * style.width_pt, caption_y, g.label, 9, on_field ? palette::black : guide_color, 0.5);
    caption_y += 12;
  }
  panel.draw_axes(false);
  if (style.field == SnapshotField::speed)
    canvas.colorbar(ml + 0.25 * pw, mt + ph + 40, 0.5 * pw, 10, lo, hi, "particle speed [cm/s]");
  if (style.field == SnapshotField::mean_stress)
    canvas.colorbar(ml + 0.25 * pw, mt + ph + 40, 0.5 * pw, 10, lo, hi, "mean stress p [kPa]");
  canvas.save();
}

}  // namespace smear::cli::figures
