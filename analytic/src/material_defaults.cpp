#include "smear/analytic/material_defaults.hpp"

namespace smear::analytic {

bool is_clay_by_vshale(double vshale, double cutoff) { return vshale >= cutoff; }

double friction_angle_from_vshale_deg(double vshale) {
  constexpr double granular_deg = 32.0, clay_deg = 10.0, lo = 0.20, hi = 0.50;
  if (vshale <= lo) return granular_deg;
  if (vshale >= hi) return clay_deg;
  return granular_deg - (granular_deg - clay_deg) * (vshale - lo) / (hi - lo);
}

double default_vshale(bool is_clay) { return is_clay ? 1.0 : 0.0; }

}  // namespace smear::analytic
