// Least-squares calibration of the proportionality constant k of Eq. 5 (Egholm et al.,
// Geology 2008): T̄cs = k · [cot θc − cot θs] · Tc² / Lf.
//
// The fit minimises Σ (T̄cs,i − k·xi)², xi = V_i/Lf_i (eq5_regressor_m), with NLopt, and
// gives k's confidence interval by a percentile bootstrap over the cases (seeded GSL RNG,
// so a fit is reproducible).
//
// With FitOptions::grain_floor the model is T̄cs = k·V/Lf + f·d̄ (this project's extension
// of Eq. 5, docs/calibration.md): a simulated fault zone is at least a grain or two wide,
// so SDEM runs show a smear floor proportional to their mean particle diameter d̄, which
// a line through the origin would fold into k. f (dimensionless, in diameters) is fitted
// with k; at field scale d̄ is negligible against a smear, so predictions use k alone. Bad input and numerical failure are reported in
// FitSummary::status and ::message; nothing here throws for bad data.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smear/calibrate/case.hpp"

namespace smear::calibrate {

/// How a fit ended.
enum class FitStatus {
  success,            ///< k, its interval and the statistics are valid
  invalid_options,    ///< FitOptions::validate failed (message names the field)
  invalid_input,      ///< a case (or profile point) is out of range (message names it)
  too_few_cases,      ///< fewer than FitOptions::min_cases usable cases
  degenerate,         ///< the data do not determine the constant (e.g. every V = 0)
  optimizer_failure,  ///< NLopt failed or threw (message holds its reason)
};
const char* to_string(FitStatus s);  ///< "success", "invalid_options", ...
std::optional<FitStatus> fit_status_from_string(std::string_view s);

/// Options of fit_k / fit_csp_constant. Every default is the one used by `smear calibrate fit`.
struct FitOptions {
  /// NLopt algorithm, by NLopt's name (nlopt_algorithm_from_string): "LD_LBFGS" (default;
  /// gradient-based, the objective's gradient is exact), "LD_MMA", "LN_COBYLA", "LN_BOBYQA"...
  std::string algorithm = "LD_LBFGS";
  /// Starting value of the constant (dimensionless), > 0. 1 is the uncalibrated k of docs/design/MODELS.md.
  double initial_value = 1.0;
  /// Bounds of the constant, 0 <= lower < upper. A smear cannot be negative, so k >= 0.
  double lower_bound = 0.0;
  double upper_bound = 1.0e6;
  /// NLopt's relative tolerance on the constant (xtol_rel), in (0, 1).
  double relative_tolerance = 1.0e-12;
  /// Most objective evaluations per NLopt run, >= 1.
  int max_evaluations = 1000;
  /// Bootstrap resamples for the confidence interval; 0 gives no interval. >= 0.
  int bootstrap_samples = 2000;
  /// Seed of the GSL mt19937 generator that draws the bootstrap resamples.
  std::uint64_t seed = 1;
  /// Two-sided level of the percentile interval, in (0, 1). 0.95 gives k_ci95.
  double confidence = 0.95;
  /// Fewest usable cases for a fit, >= 2 (one case fixes k but not its uncertainty or R²).
  /// The grain-floor fit needs one more than this.
  int min_cases = 2;
  /// Fit T̄cs = k·V/Lf + f·d̄ (every case needs grain_diameter_m > 0) instead of Eq. 5
  /// through the origin. Only fit_k reads it.
  bool grain_floor = false;
  /// Upper bound of f [mean particle diameters]; the lower bound is 0.
  double floor_upper_bound = 1.0e3;

  /// True when every field is in range; otherwise false and `*error` (if given) names the
  /// field, its value and the rule, e.g. "bootstrap_samples: -1 must be >= 0".
  bool validate(std::string* error = nullptr) const;
};

/// Measured versus fitted for one case (or one profile point for the CSP fit).
struct CaseResidual {
  std::size_t index = 0;     ///< position in the input (cases, or flattened profile points)
  std::string id;            ///< the case's id (profile id for the CSP fit)
  double regressor_m = 0.0;  ///< x: V/Lf for Eq. 5, Tc²(1/d_fw + 1/d_hw) for Eq. 1 [m]
  double measured_m = 0.0;   ///< y [m]
  double predicted_m = 0.0;  ///< constant · x (+ f·d̄ with a grain floor) [m]
  double residual_m = 0.0;   ///< measured − predicted [m]
  double floor_m = 0.0;      ///< the grain floor's part f·d̄ of predicted_m [m] (0 without)
};

struct FitTimings {
  double fit_s = 0.0;        ///< the main NLopt run
  double bootstrap_s = 0.0;  ///< all bootstrap refits
  double total_s = 0.0;
};

/// What a fit did and found (Ceres-style summary).
struct FitSummary {
  FitStatus status = FitStatus::invalid_input;
  std::string message;  ///< why it failed, or notes on a success
  std::string model;    ///< "Eq. 5 (k)" or "Eq. 1 (CSP c)"
  std::string algorithm;
  double k = 0.0;  ///< the fitted constant (k of Eq. 5; c of Eq. 1 for fit_csp_constant)
  /// Percentile-bootstrap interval at FitOptions::confidence; {k, k} when there is none
  /// (has_interval false).
  std::array<double, 2> k_ci95{0.0, 0.0};
  /// True when k_ci95 (and floor_ci95) come from a bootstrap of at least 2 resamples. False
  /// with bootstrap_samples 0, and when every case has the same regressor (the resamples are
  /// then all the same data, and a zero-width "interval" would be no uncertainty at all).
  bool has_interval = false;
  double confidence = 0.95;
  double k_bootstrap_sd = 0.0;  ///< standard deviation of the bootstrap estimates
  double k_closed_form = 0.0;   ///< Σxy/Σx², the exact least-squares answer, as a check
                                ///< (with a grain floor: the unbounded least-squares k
                                ///< of y = k·x + f·z, by Householder QR of [x z])
  /// Grain-floor fit only (grain_floor true): f [mean particle diameters], its percentile
  /// bootstrap interval and the unbounded least-squares value, as for k.
  bool grain_floor = false;
  double floor_diameters = 0.0;
  std::array<double, 2> floor_ci95{0.0, 0.0};
  double floor_closed_form = 0.0;
  /// Coefficient of determination 1 − SSres/SStot with SStot about the mean of y (so a
  /// through-origin model can score below 0). NaN when it is undefined: every y equal
  /// (SStot 0 up to rounding), or fewer than 2 distinct regressors in a fit through the
  /// origin (the data then fix k as a ratio but test nothing); `warnings` says which.
  double r2 = 0.0;
  double rmse = 0.0;  ///< √(SSres/n) [m]
  std::size_t n_cases = 0;
  std::size_t n_zero_regressor = 0;  ///< cases with V = 0 (φc >= φs): predicted 0
  std::vector<CaseResidual> residuals;
  double initial_cost = 0.0;  ///< normalised objective Σr²/Σy² at the start
  double final_cost = 0.0;    ///< and at the end
  int evaluations = 0;        ///< objective evaluations of the main fit
  int bootstrap_samples = 0;  ///< resamples that were fitted
  int bootstrap_evaluations = 0;
  std::string optimizer_result;  ///< NLopt's result code name, e.g. "XTOL_REACHED"
  /// What a user must know about a successful fit: R² undefined and why, no interval and why.
  std::vector<std::string> warnings;
  FitTimings timings;

  bool ok() const { return status == FitStatus::success; }
  /// One line: "k = 1.23 [1.10, 1.35] (95%), R² = 0.97, rmse = 1.2e-3 m, n = 20: success"
  /// (with a grain floor, ", f = 1.6 [1.4, 1.8] mean grain diameters" after the interval of
  /// k; "(no interval)"
  /// and "R² undefined" where there is none).
  std::string brief_report() const;
  /// Several lines: the brief report, options used, costs, evaluations, timings, residuals.
  std::string full_report() const;
};

/// Fits k of Eq. 5 to measured cases by least squares (NLopt), with a bootstrap interval.
/// Inputs: cases with φc, φs [deg], Tc, Lf, T̄cs [m] (and d̄ [m] for the grain floor).
/// Output: k (dimensionless; with options.grain_floor also f, in diameters) and its
/// statistics. Degenerate inputs (fewer than min_cases cases, every V = 0 or V/Lf
/// underflowing to 0, a V/Lf that overflows, NaN or negative thickness, Lf <= 0, a k at
/// FitOptions::upper_bound) give a status and message, never an exception. Every case at
/// the same V/Lf, or every thickness the same, is a success with R² undefined (NaN) and a
/// warning; the former also without an interval.
FitSummary fit_k(const std::vector<SmearCase>& cases, const FitOptions& options = {});

/// The closed-form least-squares slope through the origin, Σ xi·T̄cs,i / Σ xi² with
/// xi = V_i/Lf_i (Eq. 5). NaN when every xi is 0. Used as the check on fit_k.
double closed_form_k(const std::vector<SmearCase>& cases);

}  // namespace smear::calibrate
