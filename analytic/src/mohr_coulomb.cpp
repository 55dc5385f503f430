#include "smear/analytic/mohr_coulomb.hpp"

#include <cmath>
#include <numbers>

#include "argument_checks.hpp"

namespace smear::analytic {

double mohr_coulomb_shear_strength(double normal_stress_pa, double friction_angle_deg,
                                   double cohesion_pa) {
  using detail::require;
  require(std::isfinite(normal_stress_pa), "mohr_coulomb_shear_strength", "normal_stress_pa",
          normal_stress_pa, "must be finite");
  require(friction_angle_deg >= 0.0 && friction_angle_deg < 90.0, "mohr_coulomb_shear_strength",
          "friction_angle_deg", friction_angle_deg, "must be in [0, 90)");
  require(detail::finite_at_least(cohesion_pa, 0.0), "mohr_coulomb_shear_strength", "cohesion_pa",
          cohesion_pa, "must be finite and >= 0");
  return std::tan(friction_angle_deg * std::numbers::pi / 180.0) * normal_stress_pa + cohesion_pa;
}

double failure_plane_angle_deg(double friction_angle_deg) {
  detail::require(friction_angle_deg >= 0.0 && friction_angle_deg < 90.0, "failure_plane_angle_deg",
                  "friction_angle_deg", friction_angle_deg, "must be in [0, 90)");
  return 45.0 + friction_angle_deg / 2.0;
}

}  // namespace smear::analytic
