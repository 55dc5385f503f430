#include "smear/calibrate/case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "smear/analytic/mohr_coulomb.hpp"

namespace smear::calibrate {

double eq5_regressor_m(const SmearCase& c) {
  const double deg = std::numbers::pi / 180.0;
  const double tc = analytic::failure_plane_angle_deg(c.phi_clay_deg) * deg;
  const double ts = analytic::failure_plane_angle_deg(c.phi_sand_deg) * deg;
  const double v = (1.0 / std::tan(tc) - 1.0 / std::tan(ts)) * c.clay_thickness_m * c.clay_thickness_m;
  return std::max(0.0, v) / c.fault_trace_length_m;
}

}  // namespace smear::calibrate
