#include "smear/analytic/smear_thickness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "argument_checks.hpp"

namespace smear::analytic {

double fault_trace_length_m(double throw_m, double clay_thickness_m, double dip_deg) {
  using detail::require;
  require(detail::finite_at_least(throw_m, 0.0), "fault_trace_length_m", "throw_m", throw_m,
          "must be finite and >= 0");
  require(detail::finite_at_least(clay_thickness_m, 0.0), "fault_trace_length_m",
          "clay_thickness_m", clay_thickness_m, "must be finite and >= 0");
  // both may be 0 on their own, not together (the trace would have no length)
  require(throw_m + clay_thickness_m > 0.0, "fault_trace_length_m", "throw_m + clay_thickness_m",
          throw_m + clay_thickness_m, "must be > 0 (a zero throw needs a clay bed of some thickness)");
  require(dip_deg > 0.0 && dip_deg <= 90.0, "fault_trace_length_m", "dip_deg", dip_deg,
          "must be in (0, 90]");
  return (throw_m + clay_thickness_m) / std::sin(dip_deg * std::numbers::pi / 180.0);
}

double mean_smear_thickness_m(double k, double unstable_volume_m2, double fault_trace_length_m) {
  using detail::require;
  require(detail::finite_above(k, 0.0), "mean_smear_thickness_m", "k", k, "must be finite and > 0");
  require(detail::finite_at_least(unstable_volume_m2, 0.0), "mean_smear_thickness_m",
          "unstable_volume_m2", unstable_volume_m2, "must be finite and >= 0");
  require(detail::finite_above(fault_trace_length_m, 0.0), "mean_smear_thickness_m",
          "fault_trace_length_m", fault_trace_length_m, "must be finite and > 0");
  return k * unstable_volume_m2 / fault_trace_length_m;
}

SmearProfile SmearProfile::make(double mean_thickness_m, double fault_trace_length_m,
                                double clay_thickness_m) {
  SmearProfile p;
  p.trace_length_m = fault_trace_length_m;
  if (!(fault_trace_length_m > 0.0) || !(mean_thickness_m > 0.0)) return p;
  p.cap_m = std::min(0.5 * clay_thickness_m, 0.5 * fault_trace_length_m);
  if (!(p.cap_m > 0.0)) p.cap_m = 0.5 * fault_trace_length_m;
  const double shape_integral = 2.0 * (1.0 + std::log(fault_trace_length_m / p.cap_m));
  p.amplitude_m2 = mean_thickness_m * fault_trace_length_m / shape_integral;
  return p;
}

}  // namespace smear::analytic
