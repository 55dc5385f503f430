#include "smear/calibrate/fit.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlopt.h>
#include <sstream>

#include "proportional_fit.hpp"

namespace smear::calibrate {

const char* to_string(FitStatus s) {
  switch (s) {
    case FitStatus::success: return "success";
    case FitStatus::invalid_options: return "invalid_options";
    case FitStatus::invalid_input: return "invalid_input";
    case FitStatus::too_few_cases: return "too_few_cases";
    case FitStatus::degenerate: return "degenerate";
    case FitStatus::optimizer_failure: return "optimizer_failure";
  }
  return "unknown";
}

std::optional<FitStatus> fit_status_from_string(std::string_view s) {
  for (FitStatus v : {FitStatus::success, FitStatus::invalid_options, FitStatus::invalid_input,
                      FitStatus::too_few_cases, FitStatus::degenerate,
                      FitStatus::optimizer_failure})
    if (s == to_string(v)) return v;
  return std::nullopt;
}

bool FitOptions::validate(std::string* error) const {
  std::ostringstream os;
  auto fail = [&](const char* field, auto value, const char* rule) {
    os << field << ": " << value << " " << rule;
    if (error) *error = os.str();
    return false;
  };
  const nlopt_algorithm alg = nlopt_algorithm_from_string(algorithm.c_str());
  if (static_cast<int>(alg) < 0 || alg >= NLOPT_NUM_ALGORITHMS)
    return fail("algorithm", "\"" + algorithm + "\"",
                "is not an NLopt algorithm name (e.g. LD_LBFGS, LD_MMA, LN_COBYLA, LN_BOBYQA)");
  if (!(std::isfinite(lower_bound) && lower_bound >= 0.0))
    return fail("lower_bound", lower_bound, "must be a finite number >= 0");
  if (!(std::isfinite(upper_bound) && upper_bound > lower_bound))
    return fail("upper_bound", upper_bound, "must be finite and > lower_bound");
  if (!(std::isfinite(initial_value) && initial_value > 0.0 && initial_value >= lower_bound &&
        initial_value <= upper_bound))
    return fail("initial_value", initial_value, "must be > 0 and inside [lower_bound, upper_bound]");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    return fail("relative_tolerance", relative_tolerance, "is outside (0, 1)");
  if (max_evaluations < 1) return fail("max_evaluations", max_evaluations, "must be >= 1");
  if (bootstrap_samples < 0) return fail("bootstrap_samples", bootstrap_samples, "must be >= 0");
  if (bootstrap_samples > 10000000)
    return fail("bootstrap_samples", bootstrap_samples, "must be <= 10000000");
  if (!(confidence > 0.0 && confidence < 1.0))
    return fail("confidence", confidence, "is outside (0, 1)");
  if (min_cases < 2) return fail("min_cases", min_cases, "must be >= 2");
  if (!(std::isfinite(floor_upper_bound) && floor_upper_bound > 0.0))
    return fail("floor_upper_bound", floor_upper_bound, "must be a finite number > 0");
  return true;
}

std::string FitSummary::brief_report() const {
  std::ostringstream os;
  os << std::setprecision(4);
  const char* name = model.rfind("Eq. 1", 0) == 0 ? "c" : "k";
  if (ok()) {
    os << name << " = " << k;
    if (has_interval)
      os << " [" << k_ci95[0] << ", " << k_ci95[1] << "] (" << confidence * 100.0 << "%)";
    else
      os << " (no interval)";
    if (grain_floor) {
      os << ", f = " << floor_diameters;
      if (has_interval) os << " [" << floor_ci95[0] << ", " << floor_ci95[1] << "]";
      os << " mean grain diameters";
    }
    if (std::isfinite(r2))
      os << ", R² = " << r2;
    else
      os << ", R² undefined";
    os << ", rmse = " << rmse << " m, n = " << n_cases << ": success";
  } else {
    os << model << ": " << to_string(status) << ": " << message;
  }
  return os.str();
}

std::string FitSummary::full_report() const {
  std::ostringstream os;
  os << std::setprecision(6);
  os << "Fit of " << model << "\n";
  os << "  " << brief_report() << "\n";
  if (!message.empty() && ok()) os << "  note: " << message << "\n";
  for (const auto& w : warnings) os << "  warning: " << w << "\n";
  os << "  algorithm: NLopt " << algorithm << ", result " << optimizer_result << "\n";
  if (grain_floor)
    os << "  closed form (least squares, QR): k " << k_closed_form << ", f " << floor_closed_form
       << "\n";
  else
    os << "  closed form (Σxy/Σx²): " << k_closed_form << "\n";
  os << "  cost (Σr²/Σy²): initial " << initial_cost << ", final " << final_cost << "\n";
  os << "  evaluations: " << evaluations << " (fit), " << bootstrap_evaluations << " ("
     << bootstrap_samples << " bootstrap refits)\n";
  os << "  bootstrap sd: " << k_bootstrap_sd << "\n";
  os << "  cases: " << n_cases << " (" << n_zero_regressor << " with a zero regressor)\n";
  os << "  timings: fit " << timings.fit_s << " s, bootstrap " << timings.bootstrap_s
     << " s, total " << timings.total_s << " s\n";
  if (!residuals.empty()) {
    os << "  index id x_m measured_m predicted_m residual_m\n";
    for (const auto& r : residuals)
      os << "  " << r.index << " " << (r.id.empty() ? "-" : r.id) << " " << r.regressor_m << " "
         << r.measured_m << " " << r.predicted_m << " " << r.residual_m << "\n";
  }
  return os.str();
}

namespace {
/// "case i" or "case i (id)", as the messages name a case.
// Cases are counted from 1 over all inputs together ("case 1 (row1)"); with several tables
// the id (a table's "id" column, else "row<N>" of its own file) tells the rows apart.
std::string case_label(std::size_t i, const SmearCase& c) {
  return "case " + std::to_string(i + 1) + (c.id.empty() ? "" : " (" + c.id + ")");
}
}  // namespace

FitSummary fit_k(const std::vector<SmearCase>& cases, const FitOptions& options) {
  FitSummary s;
  s.model = options.grain_floor ? "Eq. 5 + grain floor (k, f)" : "Eq. 5 (k)";
  s.grain_floor = options.grain_floor;
  s.algorithm = options.algorithm;
  s.n_cases = cases.size();
  std::string error;
  if (!options.validate(&error)) {
    s.status = FitStatus::invalid_options;
    s.message = error;
    return s;
  }
  std::vector<detail::Observation> obs;
  obs.reserve(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string problem = validate_case(cases[i]);
    if (!problem.empty()) {
      s.status = FitStatus::invalid_input;
      s.message = case_label(i, cases[i]) + ": " + problem;
      return s;
    }
    if (options.grain_floor && !(cases[i].grain_diameter_m > 0.0)) {
      s.status = FitStatus::invalid_input;
      std::ostringstream os;
      os << case_label(i, cases[i]) << ": grain_diameter_m is " << cases[i].grain_diameter_m
         << "; the fit with a grain floor needs the mean particle diameter (> 0) of every case "
            "(a table's grain_diameter_m column, or input.particles radius_min_m/radius_max_m "
            "in an SDEM result.json)";
      s.message = os.str();
      return s;
    }
    const double x = eq5_regressor_m(cases[i]);
    if (!std::isfinite(x)) {
      s.status = FitStatus::invalid_input;
      std::ostringstream os;
      os << case_label(i, cases[i]) << ": V/Lf = [cot θc - cot θs]·Tc²/Lf overflows (clay_thickness_m "
         << cases[i].clay_thickness_m << ", fault_trace_length_m " << cases[i].fault_trace_length_m
         << ")";
      s.message = os.str();
      return s;
    }
    obs.push_back({x, cases[i].smear_thickness_mean_m, cases[i].id,
                   options.grain_floor ? cases[i].grain_diameter_m : 0.0});
  }
  // Every V/Lf 0 although some case has φc < φs: Tc²/Lf underflowed, which the message of
  // the general check (every case has φc >= φs) would misstate.
  const bool all_zero = std::all_of(obs.begin(), obs.end(), [](const auto& o) { return o.x == 0.0; });
  const auto mechanical = std::find_if(cases.begin(), cases.end(), [](const SmearCase& c) {
    return c.phi_clay_deg < c.phi_sand_deg;
  });
  if (!obs.empty() && all_zero && mechanical != cases.end()) {
    const std::size_t i = static_cast<std::size_t>(mechanical - cases.begin());
    std::ostringstream os;
    os << "every V/Lf = [cot θc - cot θs]·Tc²/Lf is 0 in double precision although "
       << case_label(i, cases[i]) << " has phi_clay < phi_sand: "
       << "Tc²/Lf underflows (clay_thickness_m " << cases[i].clay_thickness_m
       << ", fault_trace_length_m " << cases[i].fault_trace_length_m << "); the constant is "
       << "undetermined";
    s.status = FitStatus::degenerate;
    s.message = os.str();
    return s;
  }
  FitSummary fitted = detail::fit_proportional(obs, options, options.grain_floor, "V/Lf");
  fitted.model = s.model;
  return fitted;
}

double closed_form_k(const std::vector<SmearCase>& cases) {
  double sxx = 0.0, sxy = 0.0;
  for (const auto& c : cases) {
    const double x = eq5_regressor_m(c);
    sxx += x * x;
    sxy += x * c.smear_thickness_mean_m;
  }
  return sxx > 0.0 ? sxy / sxx : std::nan("");
}

}  // namespace smear::calibrate
