#include "proportional_fit.hpp"

#include <gsl/gsl_rng.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <nlopt.hpp>

namespace smear::calibrate::detail {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The objective Σ (a·x + b·z − y)² / S, S = Σy² (or 1), over a resample given by weights
/// (weights[i] = how often observation i was drawn), with its exact gradient. b and z take
/// part only with `with_z` (then the parameter vector is (a, b)).
struct Objective {
  const std::vector<Observation>* obs = nullptr;
  const std::vector<double>* weight = nullptr;
  bool with_z = false;
  double scale = 1.0;
  int evaluations = 0;

  double operator()(const double* p, double* grad) {
    ++evaluations;
    const double a = p[0], b = with_z ? p[1] : 0.0;
    double f = 0.0, ga = 0.0, gb = 0.0;
    for (std::size_t i = 0; i < obs->size(); ++i) {
      const double w = weight ? (*weight)[i] : 1.0;
      if (w == 0.0) continue;
      const Observation& o = (*obs)[i];
      const double r = a * o.x + b * o.z - o.y;
      f += w * r * r;
      ga += w * 2.0 * r * o.x;
      gb += w * 2.0 * r * o.z;
    }
    if (grad) {
      grad[0] = ga / scale;
      if (with_z) grad[1] = gb / scale;
    }
    return f / scale;
  }
};

double nlopt_callback(unsigned n, const double* p, double* grad, void* data) {
  (void)n;
  return (*static_cast<Objective*>(data))(p, grad);
}

struct MinimizeResult {
  bool ok = false;
  double a = 0.0, b = 0.0;
  double cost = 0.0;
  std::string result;  // NLopt result name, or the exception text
};

MinimizeResult minimize(Objective& objective, nlopt::algorithm algorithm, const FitOptions& o,
                        double start_a, double start_b) {
  MinimizeResult out;
  try {
    const unsigned dim = objective.with_z ? 2 : 1;
    nlopt::opt opt(algorithm, dim);
    std::vector<double> lo{o.lower_bound}, hi{o.upper_bound};
    const double span = o.upper_bound - o.lower_bound;
    std::vector<double> step{std::min(0.25 * std::max(std::abs(start_a), 1e-6), 0.5 * span)};
    std::vector<double> p{std::clamp(start_a, o.lower_bound, o.upper_bound)};
    if (objective.with_z) {
      lo.push_back(0.0);
      hi.push_back(o.floor_upper_bound);
      step.push_back(std::min(0.25 * std::max(std::abs(start_b), 1e-3), 0.5 * o.floor_upper_bound));
      p.push_back(std::clamp(start_b, 0.0, o.floor_upper_bound));
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(&nlopt_callback, &objective);
    opt.set_xtol_rel(o.relative_tolerance);
    opt.set_maxeval(o.max_evaluations);
    opt.set_initial_step(step);
    double cost = 0.0;
    const nlopt::result r = opt.optimize(p, cost);
    out.a = p[0];
    out.b = objective.with_z ? p[1] : 0.0;
    out.cost = cost;
    out.result = nlopt_result_to_string(static_cast<nlopt_result>(r));
    out.ok = r > 0;
  } catch (const nlopt::roundoff_limited& e) {
    out.result = std::string("roundoff limited: ") + e.what();
  } catch (const nlopt::forced_stop& e) {
    out.result = std::string("forced stop: ") + e.what();
  } catch (const std::bad_alloc&) {
    out.result = "out of memory";
  } catch (const std::exception& e) {
    out.result = e.what();
  }
  return out;
}

/// Percentile interval at `confidence` of sorted estimates.
std::array<double, 2> percentile_interval(std::vector<double>& e, double confidence) {
  std::sort(e.begin(), e.end());
  const double tail = 0.5 * (1.0 - confidence);
  return {gsl_stats_quantile_from_sorted_data(e.data(), 1, e.size(), tail),
          gsl_stats_quantile_from_sorted_data(e.data(), 1, e.size(), 1.0 - tail)};
}

}  // namespace

FitSummary fit_proportional(const std::vector<Observation>& obs, const FitOptions& o, bool with_z) {
  const auto t0 = Clock::now();
  FitSummary s;
  s.algorithm = o.algorithm;
  s.confidence = o.confidence;
  s.n_cases = obs.size();
  s.grain_floor = with_z;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();

  const std::size_t needed = static_cast<std::size_t>(o.min_cases) + (with_z ? 1 : 0);
  if (obs.size() < needed) {
    s.status = FitStatus::too_few_cases;
    s.message = std::to_string(obs.size()) + " case(s) given, at least " + std::to_string(needed) +
                " are needed to fit " + (with_z ? "k, the grain floor" : "the constant") +
                " and the uncertainty";
    return s;
  }
  double sxx = 0.0, sxy = 0.0, syy = 0.0, szz = 0.0, sxz = 0.0, szy = 0.0;
  for (const auto& ob : obs) {
    sxx += ob.x * ob.x;
    sxy += ob.x * ob.y;
    syy += ob.y * ob.y;
    szz += ob.z * ob.z;
    sxz += ob.x * ob.z;
    szy += ob.z * ob.y;
    if (ob.x == 0.0) ++s.n_zero_regressor;
  }
  if (!(sxx > 0.0)) {
    s.status = FitStatus::degenerate;
    s.message = "every regressor is 0 (for Eq. 5: every case has phi_clay >= phi_sand, so "
                "V = 0 by Eq. 4): the constant is undetermined";
    return s;
  }
  // Normal equations; with z, the 2×2 system must be well conditioned (x not ∝ z).
  const double det = sxx * szz - sxz * sxz;
  if (with_z && !(det > 1e-10 * sxx * szz)) {
    s.status = FitStatus::degenerate;
    s.message = "V/Lf and the grain diameter are proportional over the cases (e.g. one case "
                "per grain size, or one parameter set at several grain sizes): k and the floor "
                "cannot be told apart";
    return s;
  }
  s.k_closed_form = with_z ? (sxy * szz - szy * sxz) / det : sxy / sxx;
  if (with_z) s.floor_closed_form = (sxx * szy - sxz * sxy) / det;

  const nlopt_algorithm alg_c = nlopt_algorithm_from_string(o.algorithm.c_str());
  const auto algorithm = static_cast<nlopt::algorithm>(alg_c);

  Objective objective;
  objective.obs = &obs;
  objective.with_z = with_z;
  objective.scale = syy > 0.0 ? syy : 1.0;
  const double start[2] = {o.initial_value, with_z ? 1.0 : 0.0};
  s.initial_cost = objective(start, nullptr);
  objective.evaluations = 0;
  const auto t_fit = Clock::now();
  const MinimizeResult main = minimize(objective, algorithm, o, start[0], start[1]);
  s.timings.fit_s = seconds_since(t_fit);
  s.evaluations = objective.evaluations;
  s.optimizer_result = main.result;
  if (!main.ok) {
    s.status = FitStatus::optimizer_failure;
    s.message = "NLopt (" + o.algorithm + ") failed: " + main.result;
    s.k = nan;
    s.timings.total_s = seconds_since(t0);
    return s;
  }
  s.k = main.a;
  s.floor_diameters = main.b;
  s.final_cost = main.cost;

  // Statistics and residuals.
  double mean_y = 0.0;
  for (const auto& ob : obs) mean_y += ob.y;
  mean_y /= static_cast<double>(obs.size());
  double ss_res = 0.0, ss_tot = 0.0;
  s.residuals.reserve(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    CaseResidual r;
    r.index = i;
    r.id = obs[i].id;
    r.regressor_m = obs[i].x;
    r.measured_m = obs[i].y;
    r.predicted_m = s.k * obs[i].x + s.floor_diameters * obs[i].z;
    r.residual_m = r.measured_m - r.predicted_m;
    ss_res += r.residual_m * r.residual_m;
    ss_tot += (obs[i].y - mean_y) * (obs[i].y - mean_y);
    s.residuals.push_back(std::move(r));
  }
  s.rmse = std::sqrt(ss_res / static_cast<double>(obs.size()));
  s.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : nan;

  if (!(s.k > 0.0)) {
    s.status = FitStatus::degenerate;
    s.message = with_z ? "the fitted k is 0: the grain floor alone explains the measured smears"
                       : "the fitted constant is 0: no case shows a smear (every measured "
                         "thickness is 0)";
    s.timings.total_s = seconds_since(t0);
    return s;
  }

  // Percentile bootstrap over the observations.
  s.k_ci95 = {s.k, s.k};
  s.floor_ci95 = {s.floor_diameters, s.floor_diameters};
  if (o.bootstrap_samples > 0) {
    const auto t_boot = Clock::now();
    std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937),
                                                         &gsl_rng_free);
    gsl_rng_set(rng.get(), static_cast<unsigned long>(o.seed));
    const std::size_t n = obs.size();
    std::vector<double> weight(n);
    std::vector<double> estimates, floors;
    estimates.reserve(static_cast<std::size_t>(o.bootstrap_samples));
    objective.weight = &weight;
    objective.evaluations = 0;
    const long max_draws = 20L * o.bootstrap_samples;
    std::string failure;
    for (long draw = 0;
         draw < max_draws && estimates.size() < static_cast<std::size_t>(o.bootstrap_samples);
         ++draw) {
      std::fill(weight.begin(), weight.end(), 0.0);
      double bxx = 0.0, byy = 0.0, bzz = 0.0, bxz = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t i = gsl_rng_uniform_int(rng.get(), static_cast<unsigned long>(n));
        weight[i] += 1.0;
        bxx += obs[i].x * obs[i].x;
        byy += obs[i].y * obs[i].y;
        bzz += obs[i].z * obs[i].z;
        bxz += obs[i].x * obs[i].z;
      }
      if (!(bxx > 0.0)) continue;  // a resample of V = 0 cases only: undetermined, redraw
      if (with_z && !(bxx * bzz - bxz * bxz > 1e-10 * bxx * bzz)) continue;  // k, f confounded
      objective.scale = byy > 0.0 ? byy : 1.0;
      const MinimizeResult b = minimize(objective, algorithm, o, s.k, s.floor_diameters);
      if (!b.ok) {
        failure = b.result;
        break;
      }
      estimates.push_back(b.a);
      floors.push_back(b.b);
    }
    s.bootstrap_evaluations = objective.evaluations;
    s.timings.bootstrap_s = seconds_since(t_boot);
    if (!failure.empty()) {
      s.status = FitStatus::optimizer_failure;
      s.message = "NLopt (" + o.algorithm + ") failed in a bootstrap refit: " + failure;
      s.timings.total_s = seconds_since(t0);
      return s;
    }
    s.bootstrap_samples = static_cast<int>(estimates.size());
    if (estimates.size() >= 2) {
      s.k_bootstrap_sd = gsl_stats_sd(estimates.data(), 1, estimates.size());
      s.k_ci95 = percentile_interval(estimates, o.confidence);
      if (with_z) s.floor_ci95 = percentile_interval(floors, o.confidence);
    }
    if (estimates.size() < static_cast<std::size_t>(o.bootstrap_samples))
      s.message = "only " + std::to_string(estimates.size()) + " of " +
                  std::to_string(o.bootstrap_samples) +
                  (with_z ? " bootstrap resamples could separate k from the floor"
                          : " bootstrap resamples had a nonzero regressor");
  }
  s.status = FitStatus::success;
  s.timings.total_s = seconds_since(t0);
  return s;
}

}  // namespace smear::calibrate::detail
