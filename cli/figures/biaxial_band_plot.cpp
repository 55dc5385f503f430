// The biaxial shear-strain field figure (biaxial_band_plot.hpp).
#include "figures/biaxial_band_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "figures/canvas.hpp"
#include "smear/analytic/mohr_coulomb.hpp"

namespace smear::cli::figures {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// A line through (xc, yc) at `dip_deg` from the horizontal, clipped by the panel.
void direction_line(Panel& p, double xc, double yc, double dip_deg, double half_length, Color c,
                    bool dashed) {
  const double dx = std::cos(dip_deg * kDeg) * half_length, dy = std::sin(dip_deg * kDeg) * half_length;
  p.line({xc - dx, xc + dx}, {yc - dy, yc + dy}, c, 1.5, dashed);
}
}  // namespace

void draw_biaxial_band_plot(const std::string& path, const sdem::BiaxialOptions& o,
                            const std::vector<sdem::BiaxialResult>& runs) {
  const double panel_w = 190, panel_h = 360, margin = 55;
  const double n = static_cast<double>(std::max<std::size_t>(1, runs.size()));
  Canvas canvas(path, margin + n * (panel_w + margin), panel_h + 175);
  const double radius = 0.5 * (o.radius_min_m + o.radius_max_m);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    if (r.band_x.empty()) continue;
    const auto [xlo, xhi] = std::minmax_element(r.band_x.begin(), r.band_x.end());
    const auto [ylo, yhi] = std::minmax_element(r.band_y.begin(), r.band_y.end());
    const double x0 = *xlo - radius, x1 = *xhi + radius, y0 = *ylo - radius, y1 = *yhi + radius;
    // keep the aspect ratio: fit the field into the panel box
    const double scale = std::min(panel_w / (x1 - x0), panel_h / (y1 - y0));
    const double w = (x1 - x0) * scale, h = (y1 - y0) * scale;
    Panel p(canvas, margin + static_cast<double>(k) * (panel_w + margin), 50 + (panel_h - h), w, h);
    p.set_limits(x0 * 1e3, x1 * 1e3, y0 * 1e3, y1 * 1e3);
    p.set_labels("x [mm]", k == 0 ? "y [mm]" : "");
    // short: panels sit side by side (several --confining); the numbers go in the legend
    char title[96];
    std::snprintf(title, sizeof title, "\u03c33 %.0f kPa: %s", r.confining_pa / 1e3,
                  r.shear_band_localised ? "localised" : "not localised");
    p.set_title(title);
    p.draw_axes(false);
    std::vector<double> sorted = r.band_shear_strain;
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[sorted.size() / 2], hi = sorted[sorted.size() * 99 / 100];
    const double dot = std::max(0.8, radius * scale * 0.9);
    p.clip();
    for (std::size_t i = 0; i < r.band_x.size(); ++i) {
      const double t = hi > lo ? std::clamp((r.band_shear_strain[i] - lo) / (hi - lo), 0.0, 1.0) : 0.0;
      p.markers({r.band_x[i] * 1e3}, {r.band_y[i] * 1e3}, colormap_viridis(t), dot, false);
    }
    const double xc = 0.5 * (x0 + x1) * 1e3, yc = 0.5 * (y0 + y1) * 1e3, half = (y1 - y0) * 1e3;
    const double coulomb = analytic::failure_plane_angle_deg(o.friction_angle_deg);
    direction_line(p, xc, yc, coulomb, half, palette::orange, true);
    direction_line(p, xc, yc, 180.0 - coulomb, half, palette::orange, true);
    // the scan's strip where it found it: its centre line, direction θ (not folded), at
    // its offset along the normal (−sin θ, cos θ)
    const double th = r.shear_band_theta_deg * kDeg;
    const double sx = -std::sin(th) * r.shear_band_offset_m * 1e3, sy = std::cos(th) * r.shear_band_offset_m * 1e3;
    const double along = (xc - sx) * std::cos(th) + (yc - sy) * std::sin(th);  // nearest to the centre
    direction_line(p, sx + along * std::cos(th), sy + along * std::sin(th), r.shear_band_theta_deg, half,
                   palette::black, false);
    p.unclip();
    // the key goes under the panel, one line per direction: inside, it covered the discs of
    // a corner, and every corner of this field has data (new-user review)
    char scan[64], expected[64];
    std::snprintf(scan, sizeof scan, "scan %.1f\u00b0", r.shear_band_angle_deg);
    std::snprintf(expected, sizeof expected, "45\u00b0 + \u03c6/2 = %.1f\u00b0 (Eq. 3)", coulomb);
    const double kx = margin + static_cast<double>(k) * (panel_w + margin);
    const double ky = 50 + panel_h + 50;
    const std::pair<const char*, Color> keys[] = {{expected, palette::orange}, {scan, palette::black}};
    for (int e = 0; e < 2; ++e) {
      const double y = ky + 13 * e;
      canvas.key_line(kx, y - 3.5, 22, keys[e].second, 1.5, e == 0);  // as direction_line draws them
      canvas.text(kx + 28, y, keys[e].first, 9);
    }
  }
  if (!runs.empty() && !runs[0].band_shear_strain.empty()) {
    std::vector<double> sorted = runs[0].band_shear_strain;
    std::sort(sorted.begin(), sorted.end());
    char label[160];
    std::snprintf(label, sizeof label, "\u03c6 %g\u00b0, axial strain %.1f\u2013%.1f %%", o.friction_angle_deg,
                  100 * runs[0].band_from_strain, 100 * runs[0].band_to_strain);
    canvas.text(margin, panel_h + 127, label, 9);
    // The scale spans the median to the 99th percentile: say how far apart they are, or a
    // nearly homogeneous field (P99/P50 = 1.3) looks as contrasted as a banded one (helper qa).
    const double p50 = sorted[sorted.size() / 2], p99 = sorted[sorted.size() * 99 / 100];
    char bar[96];
    if (p50 > 0)
      std::snprintf(bar, sizeof bar, "shear strain, P50 to P99 (P99/P50 = %.2g)", p99 / p50);
    else
      std::snprintf(bar, sizeof bar, "shear strain, P50 to P99");
    canvas.colorbar(margin, panel_h + 135, 190, 10, p50, p99, bar);
  }
  canvas.save();
}

}  // namespace smear::cli::figures
