#include "smear/calibrate/csp.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "proportional_fit.hpp"

namespace smear::calibrate {

double csp_regressor_m(double d_over_lf, double clay_thickness_m, double fault_trace_length_m) {
  const double cap = 0.5 * clay_thickness_m;
  const double d_fw = std::max(d_over_lf * fault_trace_length_m, cap);
  const double d_hw = std::max((1.0 - d_over_lf) * fault_trace_length_m, cap);
  return clay_thickness_m * clay_thickness_m * (1.0 / d_fw + 1.0 / d_hw);
}

FitSummary fit_csp_constant(const std::vector<SmearProfile>& profiles, const FitOptions& options) {
  FitSummary s;
  s.model = "Eq. 1 (CSP c)";
  s.algorithm = options.algorithm;
  std::string error;
  if (!options.validate(&error)) {
    s.status = FitStatus::invalid_options;
    s.message = error;
    return s;
  }
  std::vector<detail::Observation> obs;
  for (std::size_t p = 0; p < profiles.size(); ++p) {
    const SmearProfile& prof = profiles[p];
    const std::string where =
        "profile " + std::to_string(p) + (prof.id.empty() ? "" : " (" + prof.id + ")");
    auto fail = [&](const std::string& what, double value, const char* rule) {
      std::ostringstream os;
      os << where << ": " << what << ": " << value << " " << rule;
      s.status = FitStatus::invalid_input;
      s.message = os.str();
      return s;
    };
    if (!(std::isfinite(prof.clay_thickness_m) && prof.clay_thickness_m > 0.0))
      return fail("clay_thickness_m", prof.clay_thickness_m, "must be a finite number > 0");
    if (!(std::isfinite(prof.fault_trace_length_m) && prof.fault_trace_length_m > 0.0))
      return fail("fault_trace_length_m", prof.fault_trace_length_m, "must be a finite number > 0");
    for (std::size_t i = 0; i < prof.points.size(); ++i) {
      const ProfilePoint& pt = prof.points[i];
      const std::string at = "points[" + std::to_string(i) + "]";
      if (!(std::isfinite(pt.d_over_lf) && pt.d_over_lf >= 0.0 && pt.d_over_lf <= 1.0))
        return fail(at + ".d_over_lf", pt.d_over_lf, "is outside [0, 1]");
      if (!(std::isfinite(pt.thickness_m) && pt.thickness_m >= 0.0))
        return fail(at + ".thickness_m", pt.thickness_m, "must be a finite number >= 0");
      obs.push_back({csp_regressor_m(pt.d_over_lf, prof.clay_thickness_m, prof.fault_trace_length_m),
                     pt.thickness_m, prof.id});
    }
  }
  if (obs.empty()) {
    s.status = FitStatus::too_few_cases;
    s.message = "no profile stations given";
    return s;
  }
  FitSummary fitted = detail::fit_proportional(obs, options, false, "Tc²(1/d_fw + 1/d_hw)");
  fitted.model = s.model;
  return fitted;
}

}  // namespace smear::calibrate
