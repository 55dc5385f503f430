#include "smear/analytic/station_sgr.hpp"

#include <algorithm>
#include <stdexcept>

namespace smear::analytic {

void StationSgr::Wall::build(const std::vector<Layer>& layers, double top_depth_m) {
  top_m = top_depth_m;
  base_m.resize(layers.size());
  shale.resize(layers.size());
  vshale.resize(layers.size());
  double z = top_depth_m, c = 0.0;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    z += layers[i].thickness_m;
    c += layers[i].vshale * layers[i].thickness_m;
    base_m[i] = z;
    shale[i] = c;
    vshale[i] = layers[i].vshale;
  }
}

std::size_t StationSgr::Cursor::layer(const Wall& w, double z) {
  const std::size_t last = w.base_m.size() - 1;
  while (i < last && w.base_m[i] <= z) ++i;
  return i;
}

double StationSgr::Cursor::integral(const Wall& w, double z) {
  // Column::cumulative_at: above the top the top layer is extended upwards (i = 0, from the
  // top), which the general case gives too since base[0] > top.
  const std::size_t k = layer(w, z);
  const double from = k == 0 ? w.top_m : w.base_m[k - 1];
  const double before = k == 0 ? 0.0 : w.shale[k - 1];
  return before + w.vshale[k] * (z - from);
}

void StationSgr::compute(const Stratigraphy& strat, const Fault& fault,
                         std::span<double> sgr_pct) {
  if (strat.footwall.empty() || strat.hanging_wall.empty()) {
    throw std::invalid_argument("StationSgr: a wall has no layers");
  }
  const int n = fault.stations;
  if (n < 2 || sgr_pct.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("StationSgr: need fault.stations >= 2 output values");
  }
  const double throw_m = fault.throw_m;
  footwall_.build(strat.footwall, fault.depth_top_m);
  hanging_wall_.build(strat.hanging_wall, fault.depth_top_m + throw_m);
  const double z_top = fault.depth_top_m;
  const double z_bot = std::max(footwall_.bottom_m(), hanging_wall_.bottom_m());
  const double dz = (z_bot - z_top) / (n - 1);
  Cursor fw_a, fw_b, hw_a, hw_b;
  for (int s = 0; s < n; ++s) {
    const double z = s == n - 1 ? z_bot : z_top + dz * s;
    double fw, hw;
    // Footwall window [z − throw, z]; hanging-wall window [z, z + throw] (Column::sgr_pct).
    const double a = z - throw_m, b = z + throw_m;
    if (!(z > a)) {
      fw = 100.0 * footwall_.vshale[fw_a.layer(footwall_, a)];
    } else {
      const double ib = fw_b.integral(footwall_, z), ia = fw_a.integral(footwall_, a);
      fw = 100.0 * (ib - ia) / (z - a);
    }
    if (!(b > z)) {
      hw = 100.0 * hanging_wall_.vshale[hw_a.layer(hanging_wall_, z)];
    } else {
      const double ib = hw_b.integral(hanging_wall_, b), ia = hw_a.integral(hanging_wall_, z);
      hw = 100.0 * (ib - ia) / (b - z);
    }
    sgr_pct[static_cast<std::size_t>(s)] = 0.5 * (fw + hw);
  }
}

}  // namespace smear::analytic
