#include "smear/analytic/mohr_coulomb.hpp"

#include <cmath>
#include <numbers>

namespace smear::analytic {

double mohr_coulomb_shear_strength(double normal_stress_pa, double friction_angle_deg,
                                   double cohesion_pa) {
  return std::tan(friction_angle_deg * std::numbers::pi / 180.0) * normal_stress_pa + cohesion_pa;
}

double failure_plane_angle_deg(double friction_angle_deg) { return 45.0 + friction_angle_deg / 2.0; }

}  // namespace smear::analytic
