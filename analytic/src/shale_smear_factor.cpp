#include "smear/analytic/shale_smear_factor.hpp"

#include "argument_checks.hpp"

namespace smear::analytic {

double shale_smear_factor(double throw_m, double clay_thickness_m) {
  detail::require(detail::finite_at_least(throw_m, 0.0), "shale_smear_factor", "throw_m", throw_m,
                  "must be finite and >= 0");
  detail::require(detail::finite_above(clay_thickness_m, 0.0), "shale_smear_factor",
                  "clay_thickness_m", clay_thickness_m, "must be finite and > 0");
  return throw_m / clay_thickness_m;
}

bool smear_is_continuous(double ssf, double ssf_critical) { return ssf <= ssf_critical; }

}  // namespace smear::analytic
