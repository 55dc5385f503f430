#include "smear/analytic/shale_smear_factor.hpp"

namespace smear::analytic {

double shale_smear_factor(double throw_m, double clay_thickness_m) {
  return throw_m / clay_thickness_m;
}

bool smear_is_continuous(double ssf, double ssf_critical) { return ssf <= ssf_critical; }

}  // namespace smear::analytic
