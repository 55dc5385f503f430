#include "figures/triangle_plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "figures/canvas.hpp"
#include "figures/contour.hpp"
#include "figures/fault_colors.hpp"
#include "figures/figure_text.hpp"

namespace smear::cli::figures {
namespace {

struct Box {
  double x, y, w, h;
};

void set(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

using Polygon = std::vector<std::pair<double, double>>;  // (throw, depth) vertices

/// Restricts drawing to the union of `polys` (data coordinates), on top of the current clip.
void clip_to(cairo_t* cr, const Panel& panel, const std::vector<Polygon>& polys) {
  for (const auto& poly : polys) {
    if (poly.size() < 3) continue;
    cairo_move_to(cr, panel.px(poly[0].first), panel.py(poly[0].second));
    for (std::size_t k = 1; k < poly.size(); ++k) {
      cairo_line_to(cr, panel.px(poly[k].first), panel.py(poly[k].second));
    }
    cairo_close_path(cr);
  }
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_clip(cr);
}

/// Draws the grid `color_of(i, j)` as an image over the panel (pixel centres on the grid
/// nodes). With `clip` (a union of polygons in data coordinates), the image is cut to them
/// and transparent pixels next to opaque ones take their colour first, so that the exact
/// polygon edges, not the pixel staircase, bound the picture.
template <class ColorOf>
void draw_raster(Canvas& canvas, const Panel& panel, const Box& box,
                 const analytic::TriangleGrid& g, ColorOf color_of, bool smooth,
                 const std::vector<Polygon>* clip = nullptr) {
  const int nx = static_cast<int>(g.throws_m.size()), ny = static_cast<int>(g.depths_m.size());
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, nx, ny);
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    throw std::runtime_error("triangle plot: cannot create the raster");
  }
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  std::vector<Color> colors(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      colors[static_cast<std::size_t>(j) * nx + i] =
          color_of(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
    }
  }
  if (clip) {
    const std::vector<Color> src = colors;
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        Color& c = colors[static_cast<std::size_t>(j) * nx + i];
        if (c.a > 0) continue;
        const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; ++k) {
          const int a = i + di[k], b = j + dj[k];
          if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
          const Color& n = src[static_cast<std::size_t>(b) * nx + a];
          if (n.a > 0) {
            c = n;
            break;
          }
        }
      }
    }
  }
  for (int j = 0; j < ny; ++j) {
    auto* row = reinterpret_cast<uint32_t*>(data + j * stride);
    for (int i = 0; i < nx; ++i) {
      const Color c = colors[static_cast<std::size_t>(j) * nx + i];
      // Pre-multiplied ARGB32.
      const auto ch = [&](double v) { return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
      row[i] = (ch(c.a) << 24) | (ch(c.r * c.a) << 16) | (ch(c.g * c.a) << 8) | ch(c.b * c.a);
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, box.x, box.y, box.w, box.h);
  cairo_clip(cr);
  if (clip) clip_to(cr, panel, *clip);
  const double dt = g.throws_m[1] - g.throws_m[0], dz = g.depths_m[1] - g.depths_m[0];
  const double x0 = panel.px(g.throws_m.front() - dt / 2), x1 = panel.px(g.throws_m.back() + dt / 2);
  const double y0 = panel.py(g.depths_m.front() - dz / 2), y1 = panel.py(g.depths_m.back() + dz / 2);
  cairo_translate(cr, x0, y0);
  cairo_scale(cr, (x1 - x0) / nx, (y1 - y0) / ny);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), smooth ? CAIRO_FILTER_BILINEAR : CAIRO_FILTER_NEAREST);
  cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
  cairo_rectangle(cr, 0, 0, nx, ny);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

/// Whether (t, z) lies inside one of `polys` (even-odd ray casting per polygon).
bool inside_any(const std::vector<Polygon>& polys, double t, double z) {
  for (const auto& poly : polys) {
    bool in = false;
    for (std::size_t a = 0, b = poly.size() - 1; a < poly.size(); b = a++) {
      const auto [ta, za] = poly[a];
      const auto [tb, zb] = poly[b];
      if ((za > z) != (zb > z) && t < ta + (tb - ta) * (z - za) / (zb - za)) in = !in;
    }
    if (in) return true;
  }
  return false;
}

/// Contour lines of one level, and a label at the segment furthest right in the middle of
/// the depth range (where labels of neighbouring levels do not pile up); with `clip`, only a
/// segment inside the clip polygons is labelled (a label sat on lines clipped away; helper qa).

void draw_contour(Canvas& canvas, const Panel& panel, const Box& box,
                  const analytic::TriangleGrid& g, const std::vector<double>& values, double level,
                  Color c, double width, const std::string& label, double label_fraction,
                  const std::vector<Polygon>* clip = nullptr,
                  double avoid_throw_m = std::numeric_limits<double>::quiet_NaN()) {
  // Nudge the level off plateaus that sit exactly on it (e.g. SGR = 10 % in a Vsh 0.1 sand),
  // where rounding would otherwise draw speckles.
  double lo = values.front(), hi = values.front();
  for (double v : values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const auto segs =
      contour_segments(g.throws_m, g.depths_m, values, level + 1e-7 * std::max(hi - lo, 1e-300));
  if (segs.empty()) return;
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, box.x, box.y, box.w, box.h);
  cairo_clip(cr);
  if (clip) clip_to(cr, panel, *clip);
  set(cr, c);
  cairo_set_line_width(cr, width);
  for (const auto& s : segs) {
    cairo_move_to(cr, panel.px(s.x0), panel.py(s.y0));
    cairo_line_to(cr, panel.px(s.x1), panel.py(s.y1));
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  // Label: the segment whose midpoint is nearest the anchor line t = label_fraction·max.
  // A label is kept off the fault-throw marker at `avoid_throw_m` where the contour has a
  // segment elsewhere (a short contour's label sat on the marker; new-user review).
  if (label.empty()) return;
  const double w = text_width(canvas, label, 7.5);
  const double t_anchor = label_fraction * g.throws_m.back();
  const double z_lo = g.depths_m.front(), z_hi = g.depths_m.back();
  const ContourSegment* best = nullptr;
  for (const bool avoid : {std::isfinite(avoid_throw_m), false}) {
    double best_d = 1e300;
    for (const auto& s : segs) {
      const double tm = 0.5 * (s.x0 + s.x1), zm = 0.5 * (s.y0 + s.y1);
      if (zm < z_lo + 0.04 * (z_hi - z_lo) || zm > z_hi - 0.04 * (z_hi - z_lo)) continue;
      if (clip && !inside_any(*clip, tm, zm)) continue;
      if (avoid && std::abs(panel.px(tm) - panel.px(avoid_throw_m)) < 0.5 * w + 4) continue;
      const double d = std::abs(tm - t_anchor);
      if (d < best_d) {
        best_d = d;
        best = &s;
      }
    }
    if (best || !avoid) break;
  }
  if (!best) return;
  const double X = panel.px(0.5 * (best->x0 + best->x1)), Y = panel.py(0.5 * (best->y0 + best->y1));
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_rectangle(cr, X - w / 2 - 1.5, Y - 6, w + 3, 8.5);
  cairo_fill(cr);
  cairo_restore(cr);
  canvas.text(X, Y + 1, label, 7.5, c, 0.5);
}

/// Where along the throw axis (fraction of the maximum) the k-th contour label goes: staggered
/// so neighbouring labels do not stack, and kept away from the fault-throw marker at
/// `marker_fraction` (negative: none).
double label_anchor(double marker_fraction, int k) {
  double f = 0.62 + 0.06 * (k % 3);
  if (marker_fraction >= 0 && std::abs(f - marker_fraction) < 0.08) {
    f = marker_fraction + (marker_fraction < 0.5 ? 0.12 : -0.12);
  }
  return std::clamp(f, 0.05, 0.95);
}

void outline_polygons(Canvas& canvas, const Panel& panel, const Box& box,
                      const std::vector<analytic::JuxtapositionPolygon>& polys, Color c, double w) {
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, box.x, box.y, box.w, box.h);
  cairo_clip(cr);
  set(cr, c);
  cairo_set_line_width(cr, w);
  for (const auto& p : polys) {
    cairo_move_to(cr, panel.px(p.throw_m[0]), panel.py(p.depth_m[0]));
    for (std::size_t k = 1; k < p.throw_m.size(); ++k) cairo_line_to(cr, panel.px(p.throw_m[k]), panel.py(p.depth_m[k]));
    cairo_close_path(cr);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void throw_marker(Canvas& canvas, Panel& panel, double throw_m, double z_top, double z_bot) {
  panel.line({throw_m, throw_m}, {z_top, z_bot}, palette::black, 1.6, true);
  const std::string s = "fault throw " + format_value(throw_m) + " m";
  const double X = panel.px(throw_m);
  const double w = text_width(canvas, s, 8.5);
  const bool left = X + 4 + w > panel.px(panel.x_hi());
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  const double bx = left ? X - 4 - w - 2 : X + 3;
  const double by = panel.py(z_bot) - 16;
  cairo_rectangle(cr, bx, by - 8, w + 4, 11);
  cairo_fill(cr);
  cairo_restore(cr);
  canvas.text(bx + 2, by, s, 8.5, palette::black);
}

}  // namespace

void draw_triangle_plot(const std::string& path, const TrianglePlotInput& in) {
  if (!in.strat || !in.fault || !in.calibration) throw std::invalid_argument("triangle plot: missing input");
  const auto& strat = *in.strat;
  const auto& fault = *in.fault;
  const double top = fault.depth_top_m;
  double base = top;
  for (const auto& l : strat.footwall) base += l.thickness_m;
  const double hw_height = [&] {
    double h = 0;
    for (const auto& l : strat.hanging_wall) h += l.thickness_m;
    return h;
  }();
  const double M = in.max_throw_m;

  const auto polys = analytic::juxtaposition_polygons(strat, top, M);
  const auto grid = analytic::triangle_grid(strat, fault, *in.calibration, M, in.throws, in.depths);

  Canvas canvas(path, kTriangleWidthPt, kTriangleHeightPt);
  cairo_t* cr = canvas.cr();
  const Box col{62, 62, 70, 400}, ba{182, 62, 360, 400}, bb{606, 62, 360, 400};
  std::string title = "Triangle diagram (Knipe 1997)";
  if (!in.title.empty()) title += ": " + in.title;
  canvas.text(kTriangleWidthPt / 2, 24, fit_text(canvas, title, 13, kTriangleWidthPt - 40, true), 13,
              palette::black, 0.5, 0, true);

  // Stratigraphic column at zero throw.
  Panel pc(canvas, col.x, col.y, col.w, col.h);
  pc.set_limits(0, 1, base, top);
  {
    double z = top;
    for (const auto& l : strat.footwall) {
      const double z1 = z + l.thickness_m;
      pc.rect(0, z, 1, z1, fault_colors::of(l.lithology));
      const double h_pt = std::abs(pc.py(z1) - pc.py(z));
      cairo_save(cr);
      cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
      cairo_set_line_width(cr, 0.4);
      cairo_move_to(cr, col.x, pc.py(z1));
      cairo_line_to(cr, col.x + col.w, pc.py(z1));
      cairo_stroke(cr);
      cairo_restore(cr);
      if (h_pt >= 9) {
        const double size = std::min(8.0, h_pt - 1);
        const Color ink = l.lithology == analytic::Lithology::clay ? Color{1, 1, 1, 1} : palette::black;
        canvas.text(col.x + col.w / 2, 0.5 * (pc.py(z) + pc.py(z1)) + size / 3,
                    fit_text(canvas, l.name, size, col.w - 4), size, ink, 0.5);
      }
      z = z1;
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, col.x, col.y, col.w, col.h);
    cairo_stroke(cr);
    canvas.text(col.x + col.w / 2, col.y - 8, "column", 11, palette::black, 0.5, 0, true);
    canvas.text(col.x + col.w / 2, col.y + col.h + 15, "(footwall,", 8.5, palette::grey, 0.5);
    canvas.text(col.x + col.w / 2, col.y + col.h + 26, "throw 0)", 8.5, palette::grey, 0.5);
    canvas.text(28, col.y + col.h / 2, "depth (m)", 10, palette::black, 0.5, -90.0);
  }

  // (a) Juxtaposition and SGR.
  Panel pa(canvas, ba.x, ba.y, ba.w, ba.h);
  pa.set_limits(0, M, base, top);
  pa.set_labels("throw (m)", "");
  pa.set_title("(a) Juxtaposition and SGR contours (%)");
  for (const auto& p : polys) pa.polygon(p.throw_m, p.depth_m, fault_colors::of(p.juxtaposition));
  outline_polygons(canvas, pa, ba, polys, Color{0, 0, 0, 0.35}, 0.4);
  pa.draw_axes(false);
  // The hanging-wall column's top and base: z = top + t, z = top + H + t.
  pa.line({0, M}, {top, top + M}, Color{0.2, 0.2, 0.2, 0.8}, 0.9, true);
  pa.line({0, M}, {top + hw_height, top + hw_height + M}, Color{0.2, 0.2, 0.2, 0.8}, 0.9, true);
  for (int level = 10; level <= 90; level += 10) {
    draw_contour(canvas, pa, ba, grid, grid.sgr_pct, level, Color{0.05, 0.15, 0.45, 1}, 0.9,
                 std::to_string(level),
                 label_anchor(in.mark_fault_throw ? fault.throw_m / M : -1.0, level / 10), nullptr,
                 in.mark_fault_throw ? fault.throw_m : std::numeric_limits<double>::quiet_NaN());
  }
  if (in.mark_fault_throw) throw_marker(canvas, pa, fault.throw_m, top, base);
  legend_row(canvas, ba.x, ba.y + ba.h + 50,
             {{"sand\u2013sand", fault_colors::sand_sand},
              {"sand\u2013clay", fault_colors::sand_clay},
              {"clay\u2013clay", fault_colors::clay_clay}});
  canvas.text(ba.x + 250, ba.y + ba.h + 50, "\u2014 SGR (%)", 9, Color{0.05, 0.15, 0.45, 1});

  // (b) Smear thickness.
  Panel pb(canvas, bb.x, bb.y, bb.w, bb.h);
  pb.set_limits(0, M, base, top);
  pb.set_labels("throw (m)", "");
  pb.set_title("(b) Predicted smear thickness along the fault (m)");
  double t_max = 0;
  for (double v : grid.smear_thickness_m) t_max = std::max(t_max, v);
  // Colour scale to the 98th percentile so the thin smears are not washed out by the peaks
  // at the cutoffs.
  std::vector<double> positive;
  for (double v : grid.smear_thickness_m) {
    if (v > 0) positive.push_back(v);
  }
  double scale = t_max;
  if (!positive.empty()) {
    std::nth_element(positive.begin(), positive.begin() + (positive.size() * 98) / 100, positive.end());
    scale = positive[(positive.size() * 98) / 100];
  }
  if (!(scale > 0)) scale = 1;
  // Filled bands between the contour levels (reads at a glance, compresses well); faded
  // where the smear there is breached (SSF > SSFc).
  const std::vector<double> band_edges = [&] {
    std::vector<double> e;
    for (double lv : nice_ticks(0, scale, 7)) {
      if (lv > 0) e.push_back(lv);
    }
    if (e.empty() || e.back() < t_max) e.push_back(std::max(t_max, scale));
    return e;
  }();
  auto band_of = [&](double v) {
    std::size_t k = 0;
    while (k + 1 < band_edges.size() && v >= band_edges[k]) ++k;
    return k;
  };
  const double bands = static_cast<double>(std::max<std::size_t>(band_edges.size(), 2) - 1);
  // Each bed's smear interval in the (throw, depth) plane (analytic::smear_regions;
  // counter-clockwise, so that the union clips with the winding rule).
  std::vector<Polygon> smear_regions;
  for (const auto& r : analytic::smear_regions(strat, fault, *in.calibration, M)) {
    Polygon p;
    for (std::size_t v = 0; v < r.throw_m.size(); ++v) p.emplace_back(r.throw_m[v], r.depth_m[v]);
    smear_regions.push_back(std::move(p));
  }
  draw_raster(
      canvas, pb, bb, grid,
      [&](std::size_t i, std::size_t j) {
        const std::size_t k = grid.index(i, j);
        const double v = grid.smear_thickness_m[k];
        if (!(v > 0)) return Color{1, 1, 1, 0};
        Color c = colormap_viridis(static_cast<double>(band_of(v)) / bands);
        if (grid.breached[k]) {
          c = {0.35 * c.r + 0.65, 0.35 * c.g + 0.65, 0.35 * c.b + 0.65, 1};
        }
        return c;
      },
      false, &smear_regions);
  // The raster is painted on the canvas: count its smear cells as the panel's ink, so the
  // legend keeps off the bands (helper review).
  for (std::size_t j = 0; j < grid.depths_m.size(); ++j)
    for (std::size_t i = 0; i < grid.throws_m.size(); ++i)
      if (grid.smear_thickness_m[grid.index(i, j)] > 0) pb.mark_ink_at(grid.throws_m[i], grid.depths_m[j]);
  {
    // The breached region's outline: the 0.5 contour of a field that is 0 where no smear or a
    // continuous one reaches and 1 where the reaching smears are breached, but ramps linearly
    // in throw_to_breach_m near the SSF = SSFc edge, so that the edge lands at SSFc·Tc exactly
    // (the 0/1 field put it half a throw step late; helper qa).
    const double step = grid.throws_m[1] - grid.throws_m[0];
    // clamped to [−0.5, 1.5], so that both nodes either side of the edge keep the linear
    // value (a clamp to [0, 1] moved the edge by up to 0.09 of a step; review); no smear is
    // −0.5, so its border with a breached one stays midway, as the raster has it
    std::vector<double> breached(grid.breached.size(), -0.5);
    for (std::size_t k = 0; k < breached.size(); ++k) {
      const double to_go = grid.throw_to_breach_m[k];
      if (std::isnan(to_go)) continue;
      breached[k] = std::clamp(0.5 - to_go / step, -0.5, 1.5);
    }
    draw_contour(canvas, pb, bb, grid, breached, 0.5, fault_colors::breached, 1.3, "", 0.5);
  }
  outline_polygons(canvas, pb, bb, polys, Color{0, 0, 0, 0.25}, 0.4);
  pb.draw_axes(false);
  if (t_max > 0) {
    // Contour a copy of the field continued a few cells past the smear edges (where it
    // jumps to zero), then clip to the smear intervals: the lines end on the exact edges
    // instead of zig-zagging along them.
    std::vector<double> extended = grid.smear_thickness_m;
    const std::size_t nx = grid.throws_m.size(), ny = grid.depths_m.size();
    for (int pass = 0; pass < 3; ++pass) {
      const std::vector<double> src = extended;
      for (std::size_t j = 0; j < ny; ++j) {
        for (std::size_t i = 0; i < nx; ++i) {
          double& v = extended[grid.index(i, j)];
          if (v > 0) continue;
          double sum = 0;
          int n = 0;
          auto take = [&](std::size_t a, std::size_t b) {
            const double w = src[grid.index(a, b)];
            if (w > 0) {
              sum += w;
              ++n;
            }
          };
          if (i > 0) take(i - 1, j);
          if (i + 1 < nx) take(i + 1, j);
          if (j > 0) take(i, j - 1);
          if (j + 1 < ny) take(i, j + 1);
          if (n > 0) v = sum / n;
        }
      }
    }
    int label_index = 0;
    for (double lv : band_edges) {
      if (lv <= 0 || lv >= t_max) continue;
      draw_contour(canvas, pb, bb, grid, extended, lv, palette::black, 0.7, format_value(lv),
                   label_anchor(fault.throw_m / M, label_index++), &smear_regions,
                   in.mark_fault_throw ? fault.throw_m : std::numeric_limits<double>::quiet_NaN());
    }
    const double cx = bb.x + 30, cw = bb.w - 60, cy = bb.y + bb.h + 44;
    const std::size_t nb = band_edges.size();
    canvas.text(cx, cy + 19, "0", 8, palette::black, 0.5);
    for (std::size_t k = 0; k < nb; ++k) {
      const Color c = colormap_viridis(static_cast<double>(k) / bands);
      cairo_save(cr);
      set(cr, c);
      cairo_rectangle(cr, cx + cw * k / nb, cy, cw / nb + 0.3, 9);
      cairo_fill(cr);
      cairo_restore(cr);
      if (k + 2 < nb) {
        canvas.text(cx + cw * (k + 1) / nb, cy + 19, format_value(band_edges[k]), 8, palette::black, 0.5);
      } else if (k + 1 == nb && k > 0) {
        // the top band is open-ended: say so (near the cutoffs at small throw the thickness
        // is far above its lower edge; helper qa)
        canvas.text(cx + cw * (k + 0.5) / nb, cy + 19, "\u2265 " + format_value(band_edges[k - 1]), 8,
                    palette::black, 0.5);
      }
    }
    cairo_save(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 0.6);
    cairo_rectangle(cr, cx, cy, cw, 9);
    cairo_stroke(cr);
    cairo_restore(cr);
    canvas.text(cx + cw / 2, cy + 31, "smear thickness (m); white: no smear; pale: breached", 8.5,
                palette::black, 0.5);
  } else {
    canvas.text(bb.x + bb.w / 2, bb.y + bb.h / 2, "no clay smear predicted", 10, palette::grey, 0.5);
  }
  if (in.mark_fault_throw) throw_marker(canvas, pb, fault.throw_m, top, base);
  pb.legend({{"breached: SSF > SSFc " + format_value(fault.ssf_critical), fault_colors::breached}},
            false, false);

  // Footer: the conventions.
  const std::string dip = fault.dip_deg ? "dip " + format_value(*fault.dip_deg) + "\u00b0"
                                         : "dip \u03b8s (Eq. 3) of the sand beside each bed, which varies with the throw";
  const std::string footer =
      "y: depth of the fault point (footwall frame); the hanging-wall beds move down with "
      "throw (dashed: its column's top and base). " + dip + ", k = " +
      format_value(in.calibration->k) + (in.calibration->calibrated ? "" : " (uncalibrated)") + ".";
  // a smaller font where the long dip text would run to the page edge (it ended 2.5 pt from
  // it; new-user review): 36 pt of measured room on the right leaves about 14 pt of margin
  // on the PNG (the glyphs drawn on its 2x raster run wider than their measured advance)
  const double footer_room = kTriangleWidthPt - 36 - ba.x;
  const double footer_width = text_width(canvas, footer, 8.5);
  const double footer_size = footer_width > footer_room ? 8.5 * footer_room / footer_width : 8.5;
  canvas.text(ba.x, kTriangleHeightPt - 14, footer, footer_size, palette::grey);
  canvas.save();
}

}  // namespace smear::cli::figures
