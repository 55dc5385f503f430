#include "smear/analytic/clay_smear_potential.hpp"

#include <algorithm>

#include "argument_checks.hpp"

namespace smear::analytic {

double csp_distance_cap_m(double clay_thickness_m) { return 0.5 * clay_thickness_m; }

double clay_smear_potential(double c, double clay_thickness_m, double distance_m) {
  using detail::require;
  require(detail::finite_at_least(c, 0.0), "clay_smear_potential", "c", c, "must be finite and >= 0");
  require(detail::finite_above(clay_thickness_m, 0.0), "clay_smear_potential", "clay_thickness_m",
          clay_thickness_m, "must be finite and > 0");
  require(!std::isnan(distance_m) && distance_m >= 0.0, "clay_smear_potential", "distance_m",
          distance_m, "must be >= 0");
  const double d = std::max(distance_m, csp_distance_cap_m(clay_thickness_m));
  return c * clay_thickness_m * clay_thickness_m / d;
}

}  // namespace smear::analytic
