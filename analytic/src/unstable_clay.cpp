#include "smear/analytic/unstable_clay.hpp"

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <utility>

#include "argument_checks.hpp"

namespace smear::analytic {
namespace {
double cot_deg(double deg) { return 1.0 / std::tan(deg * std::numbers::pi / 180.0); }
}  // namespace

double unstable_clay_volume_m2(double theta_clay_deg, double theta_sand_deg,
                               double clay_thickness_m) {
  // checked here so that an error names this overload's argument (helper qa)
  detail::require(detail::finite_at_least(clay_thickness_m, 0.0), "unstable_clay_volume_m2",
                  "clay_thickness_m", clay_thickness_m, "must be finite and >= 0");
  return unstable_clay_volume_m2(theta_clay_deg, theta_sand_deg, clay_thickness_m,
                                 clay_thickness_m);
}

double unstable_clay_volume_m2(double theta_clay_deg, double theta_sand_deg,
                               double footwall_thickness_m, double hanging_wall_thickness_m) {
  using detail::require;
  const char* fn = "unstable_clay_volume_m2";
  for (auto [name, theta] : {std::pair{"theta_clay_deg", theta_clay_deg},
                             std::pair{"theta_sand_deg", theta_sand_deg}})
    require(theta >= 45.0 && theta <= 90.0, fn, name, theta,
            "must be in [45, 90] (a failure plane angle of Eq. 3)");
  for (auto [name, t] : {std::pair{"footwall_thickness_m", footwall_thickness_m},
                         std::pair{"hanging_wall_thickness_m", hanging_wall_thickness_m}})
    require(detail::finite_at_least(t, 0.0), fn, name, t, "must be finite and >= 0");
  if (!(theta_clay_deg < theta_sand_deg)) return 0.0;
  const double contrast = cot_deg(theta_clay_deg) - cot_deg(theta_sand_deg);
  if (!(contrast > 0.0)) return 0.0;
  return 0.5 * contrast *
         (footwall_thickness_m * footwall_thickness_m +
          hanging_wall_thickness_m * hanging_wall_thickness_m);
}

}  // namespace smear::analytic
