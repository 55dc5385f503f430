#include "smear/analytic/fault_seal_pressure.hpp"

#include <cmath>
#include <numbers>

#include "argument_checks.hpp"

namespace smear::analytic {

double afpd_burial_constant(double max_burial_m) {
  if (max_burial_m < 3000.0) return 0.5;
  if (max_burial_m <= 3500.0) return 0.25;
  return 0.0;
}

double across_fault_pressure_difference_bar(double sgr_pct, double max_burial_m) {
  // 10^x computed as exp(x·ln 10): same value, cheaper than pow in the station loop.
  return std::exp((sgr_pct / 27.0 - afpd_burial_constant(max_burial_m)) * std::numbers::ln10);
}

double column_height_m(double afpd_bar, double water_density_kg_m3,
                       double hydrocarbon_density_kg_m3) {
  using detail::require;
  require(detail::finite_at_least(hydrocarbon_density_kg_m3, 0.0), "column_height_m",
          "hydrocarbon_density_kg_m3", hydrocarbon_density_kg_m3, "must be finite and >= 0");
  require(std::isfinite(water_density_kg_m3) && water_density_kg_m3 > hydrocarbon_density_kg_m3,
          "column_height_m", "water_density_kg_m3", water_density_kg_m3,
          "must be finite and above hydrocarbon_density_kg_m3");
  require(!std::isnan(afpd_bar) && afpd_bar >= 0.0, "column_height_m", "afpd_bar", afpd_bar,
          "must be >= 0");
  return afpd_bar * 1.0e5 /
         ((water_density_kg_m3 - hydrocarbon_density_kg_m3) * standard_gravity_m_s2);
}

}  // namespace smear::analytic
