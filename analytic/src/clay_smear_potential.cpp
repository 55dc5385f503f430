#include "smear/analytic/clay_smear_potential.hpp"

#include <algorithm>

namespace smear::analytic {

double csp_distance_cap_m(double clay_thickness_m) { return 0.5 * clay_thickness_m; }

double clay_smear_potential(double c, double clay_thickness_m, double distance_m) {
  const double d = std::max(distance_m, csp_distance_cap_m(clay_thickness_m));
  return c * clay_thickness_m * clay_thickness_m / d;
}

}  // namespace smear::analytic
