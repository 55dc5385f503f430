// The figures of the SDEM commands that are not particle pictures: the biaxial curves of
// `sdem plot-biaxial` and the smear profile of `sdem run` (figure_library.hpp).
#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "figures/canvas.hpp"
#include "figures/figure_library.hpp"
#include "smear/sdem/biaxial.hpp"

namespace smear::cli::figures {

void draw_biaxial_curves_plot(const std::string& path, const std::vector<BiaxialCurves>& all) {
  Canvas canvas(path, 820, 380);
  Panel left(canvas, 60, 40, 330, 290), right(canvas, 470, 40, 330, 290);
  double e_max = 0.01, v_lo = 0, v_hi = 0.01, r_lo = 0;
  for (const auto& c : all)
    for (std::size_t k = 0; k < c.strain.size(); ++k)
      for (std::size_t i = 0; i < c.strain[k].size(); ++i) {
        e_max = std::max(e_max, c.strain[k][i]);
        v_lo = std::min(v_lo, c.volumetric[k][i]);
        v_hi = std::max(v_hi, c.volumetric[k][i]);
        r_lo = std::min(r_lo, c.ratio[k][i]);
      }
  // below 0 when a curve dips there (φ = 5° did early on, and was cut off at 0; helper qa)
  left.set_limits(0, e_max * 100, r_lo < 0 ? std::max(-1.0, r_lo - 0.05) : 0.0, 1.0);
  left.set_labels("axial strain [%]", "(\u03c31 \u2212 \u03c33)/(\u03c31 + \u03c33)");
  left.set_title("stress ratio (dashed: Mohr\u2013Coulomb failure)");
  left.draw_axes();
  right.set_limits(0, e_max * 100, v_lo * 100, v_hi * 100);
  right.set_labels("axial strain [%]", "volumetric strain [%] (compression +)");
  right.set_title("volume change");
  right.draw_axes();
  const Color colours[] = {palette::blue,  palette::orange, palette::green,
                           palette::clay,  palette::purple, palette::grey};
  std::vector<std::pair<std::string, Color>> legend;
  int ci = 0;
  for (const auto& c : all) {
    for (std::size_t k = 0; k < c.strain.size(); ++k) {
      const Color col = colours[ci % 6];
      std::vector<double> e(c.strain[k].size()), v(c.strain[k].size());
      for (std::size_t i = 0; i < e.size(); ++i) {
        e[i] = 100 * c.strain[k][i];
        v[i] = 100 * c.volumetric[k][i];
      }
      left.line(e, c.ratio[k], col);
      right.line(e, v, col);
      char buf[128];
      if (c.cohesion_assigned_pa > 0)
        std::snprintf(buf, sizeof buf, "\u03c6 %.0f\u00b0, c %.3g kPa, \u03c33 %.3g kPa",
                      c.friction_angle_assigned_deg, c.cohesion_assigned_pa / 1000, c.confining_pa[k] / 1000);
      else
        std::snprintf(buf, sizeof buf, "\u03c6 %.0f\u00b0, \u03c33 %.3g kPa", c.friction_angle_assigned_deg,
                      c.confining_pa[k] / 1000);
      legend.push_back({buf, col});
      // The stress ratio at failure of this run, in its colour (with cohesion it differs
      // per σ3, so one line per run).
      const double s3 = c.confining_pa[k];
      const double q = sdem::failure_deviator_pa(s3, c.friction_angle_assigned_deg, c.cohesion_assigned_pa);
      const double r = q / (s3 + q);
      left.line({0, e_max * 100}, {r, r}, col, 1.0, true);
      ++ci;
    }
  }
  left.legend(legend);
  canvas.save();
}

void draw_sandbox_profile_plot(const sdem::SandboxResult& r, const std::string& path) {
  Canvas canvas(path, 520, 340);
  Panel panel(canvas, 60, 30, 430, 250);
  double tmax = 0;
  std::vector<double> x, y;
  for (const auto& s : r.smear.profile) {
    x.push_back(s.d_over_lf);
    y.push_back(100 * s.thickness_m);
    tmax = std::max(tmax, 100 * s.thickness_m);
  }
  panel.set_limits(0, 1, 0, tmax > 0 ? 1.15 * tmax : 1);
  panel.set_labels("d / Lf", "smear thickness [cm]");
  char title[160];
  std::snprintf(title, sizeof title, "throw %.1f cm, Lf %.1f cm, mean %.2f cm, %s",
                100 * r.throw_m, 100 * r.smear.fault_trace_length_m, 100 * r.smear.thickness_mean_m,
                r.smear.continuous ? "continuous" : "breached");
  panel.set_title(title);
  panel.draw_axes(true);
  panel.line(x, y, palette::clay, 1.2);
  panel.markers(x, y, palette::clay, 3.5, true);
  canvas.save();
}

}  // namespace smear::cli::figures
