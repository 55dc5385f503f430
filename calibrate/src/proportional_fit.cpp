#include "proportional_fit.hpp"

#include <Eigen/Dense>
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
#include <sstream>
#include <stdexcept>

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
  bool usage_error = false;  // NLopt refused the algorithm or its settings (invalid_argument)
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
  } catch (const std::invalid_argument& e) {
    out.result = e.what();
    out.usage_error = true;
  } catch (const std::exception& e) {
    out.result = e.what();
  }
  return out;
}

/// The exact minimiser of the objective within the bounds (a convex quadratic: the normal
/// equations when their solution is inside the box, else the best 1-D solution along an
/// edge), used to check what NLopt returns.
struct ExactSolution {
  double a = 0.0, b = 0.0, cost = 0.0;
};
/// Second moments Σ w·u·v of the observations' x, y, z, weighted by `weight` (resample
/// counts; none: every weight 1).
struct Moments {
  double xx = 0.0, xy = 0.0, yy = 0.0, zz = 0.0, xz = 0.0, zy = 0.0;
};
Moments weighted_moments(const std::vector<Observation>& obs, const std::vector<double>* weight) {
  Moments m;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double w = weight ? (*weight)[i] : 1.0;
    const Observation& ob = obs[i];
    m.xx += w * ob.x * ob.x;
    m.xy += w * ob.x * ob.y;
    m.yy += w * ob.y * ob.y;
    m.zz += w * ob.z * ob.z;
    m.xz += w * ob.x * ob.z;
    m.zy += w * ob.z * ob.y;
  }
  return m;
}

ExactSolution exact_solution(Objective& objective, const FitOptions& o) {
  const Moments m = weighted_moments(*objective.obs, objective.weight);
  const double sxx = m.xx, sxy = m.xy, szz = m.zz, sxz = m.xz, szy = m.zy;
  const double fub = o.floor_upper_bound;
  auto best_a = [&](double b) {
    return sxx > 0.0 ? std::clamp((sxy - b * sxz) / sxx, o.lower_bound, o.upper_bound) : o.lower_bound;
  };
  auto best_b = [&](double a) { return szz > 0.0 ? std::clamp((szy - a * sxz) / szz, 0.0, fub) : 0.0; };
  std::vector<std::array<double, 2>> candidates;
  if (!objective.with_z) {
    candidates.push_back({best_a(0.0), 0.0});
  } else {
    const double det = sxx * szz - sxz * sxz;
    if (det > 0.0) {
      const double a = (sxy * szz - szy * sxz) / det, b = (sxx * szy - sxz * sxy) / det;
      if (a >= o.lower_bound && a <= o.upper_bound && b >= 0.0 && b <= fub) candidates.push_back({a, b});
    }
    for (double a : {o.lower_bound, o.upper_bound}) candidates.push_back({a, best_b(a)});
    for (double b : {0.0, fub}) candidates.push_back({best_a(b), b});
  }
  const int evaluations = objective.evaluations;  // the check is not NLopt's work
  ExactSolution best;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const double cost = objective(candidates[c].data(), nullptr);
    if (c == 0 || cost < best.cost) best = {candidates[c][0], candidates[c][1], cost};
  }
  objective.evaluations = evaluations;
  return best;
}

/// Whether NLopt's answer is the exact minimiser: the same parameters to 1e-4, or (with z,
/// where k and f may trade off along a flat valley) the same cost.
bool agrees(const MinimizeResult& r, const ExactSolution& e, bool with_z) {
  auto close = [](double u, double v, double floor) {
    return std::abs(u - v) <= 1e-4 * std::max(std::abs(u), std::abs(v)) + floor;
  };
  if (close(r.a, e.a, 0.0) && (!with_z || close(r.b, e.b, 1e-8))) return true;
  return with_z && r.cost <= e.cost * (1.0 + 1e-9) + 1e-300;
}

/// minimize(), checked against the exact minimiser. Where NLopt fails or stops elsewhere on
/// badly scaled data (within the input ranges V/Lf spans 1e-34 to 1e16 m, so the start at
/// k = 1 can be 1e20 times off and the gradient vanish there), a second try in units where x
/// and z have the size of y: x' = cx·x, z' = cz·z, fitting a' = a/cx and b' = b/cz within the
/// bounds scaled alike; where that does not reach it either (cases whose regressors differ by
/// 1e40, the least-squares answer then lying below the rounding of the cost), the exact
/// minimiser is returned and the result says so. Data NLopt handles as they are take the first
/// path only, so their results do not change. Only an algorithm NLopt refuses
/// (invalid_argument, e.g. AUGLAG without a local optimiser) is a failure.
MinimizeResult minimize_scaled(Objective& objective, nlopt::algorithm algorithm, const FitOptions& o,
                               double start_a, double start_b) {
  MinimizeResult first = minimize(objective, algorithm, o, start_a, start_b);
  if (first.usage_error) return first;
  const ExactSolution exact = exact_solution(objective, o);
  if (first.ok && agrees(first, exact, objective.with_z)) return first;
  std::string why = first.ok ? "stopped (" + first.result + ") away from the least-squares solution"
                             : first.result;
  auto use_exact = [&] {
    MinimizeResult e;
    e.ok = true;
    e.a = exact.a;
    e.b = exact.b;
    e.cost = exact.cost;
    e.result = "exact least-squares solution (NLopt " + why + ")";
    return e;
  };
  const Moments m = weighted_moments(*objective.obs, objective.weight);
  const double sxx = m.xx, syy = m.yy, szz = m.zz;
  const double cx = sxx > 0.0 && syy > 0.0 ? std::sqrt(syy / sxx) : 1.0;
  const double cz = szz > 0.0 && syy > 0.0 ? std::sqrt(syy / szz) : 1.0;
  if (!(std::isfinite(cx) && cx > 0.0 && std::isfinite(cz) && cz > 0.0)) return use_exact();
  std::vector<Observation> scaled = *objective.obs;
  for (auto& ob : scaled) {
    ob.x *= cx;
    ob.z *= cz;
  }
  Objective second = objective;
  second.obs = &scaled;
  second.evaluations = 0;
  FitOptions so = o;
  so.lower_bound = o.lower_bound / cx;
  so.upper_bound = o.upper_bound / cx;
  so.floor_upper_bound = o.floor_upper_bound / cz;
  MinimizeResult r = minimize(second, algorithm, so, std::clamp(1.0, so.lower_bound, so.upper_bound),
                              std::clamp(1.0, 0.0, so.floor_upper_bound));
  objective.evaluations += second.evaluations;
  r.a = std::clamp(r.a * cx, o.lower_bound, o.upper_bound);
  r.b = std::clamp(r.b * cz, 0.0, o.floor_upper_bound);
  if (!r.ok || !agrees(r, exact, objective.with_z)) {
    why += "; rescaled: " + (r.ok ? "stopped (" + r.result + ") away from it too" : r.result);
    return use_exact();
  }
  r.result += " (rescaled; first try: " + why + ")";
  return r;
}

/// Percentile interval at `confidence` of sorted estimates.
std::array<double, 2> percentile_interval(std::vector<double>& e, double confidence) {
  std::sort(e.begin(), e.end());
  const double tail = 0.5 * (1.0 - confidence);
  return {gsl_stats_quantile_from_sorted_data(e.data(), 1, e.size(), tail),
          gsl_stats_quantile_from_sorted_data(e.data(), 1, e.size(), 1.0 - tail)};
}

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

FitSummary fit_proportional(const std::vector<Observation>& obs, const FitOptions& o, bool with_z,
                            const std::string& x_name) {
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
  const Moments m = weighted_moments(obs, nullptr);
  const double sxx = m.xx, sxy = m.xy, syy = m.yy, szz = m.zz, sxz = m.xz;
  s.n_zero_regressor = static_cast<std::size_t>(
      std::count_if(obs.begin(), obs.end(), [](const Observation& ob) { return ob.x == 0.0; }));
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
  // Through the origin, one value of x > 0 (every case alike, or one parameter set repeated)
  // fixes the constant as a ratio, mean(y)/x, but tests nothing: R² is undefined, and every
  // bootstrap resample is the same data, so there is no interval either.
  // Cases at x = 0 (V = 0) are predicted 0 whatever the constant, so they do not count.
  bool single_x = false;
  if (!with_z) {
    double x_min = std::numeric_limits<double>::infinity(), x_max = 0.0;
    for (const auto& ob : obs) {
      if (ob.x == 0.0) continue;
      x_min = std::min(x_min, ob.x);
      x_max = std::max(x_max, ob.x);
    }
    single_x = x_max - x_min <= 1e-9 * x_max;
  }
  if (with_z) {
    // The unbounded least-squares (k, f) of y = k·x + f·z, from a Householder QR of the
    // design matrix [x z] rather than the 2×2 normal equations (whose determinant, checked
    // above, squares the design's condition number).
    const auto n = static_cast<Eigen::Index>(obs.size());
    Eigen::MatrixXd design(n, 2);
    Eigen::VectorXd y(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Observation& ob = obs[static_cast<std::size_t>(i)];
      design(i, 0) = ob.x;
      design(i, 1) = ob.z;
      y(i) = ob.y;
    }
    const Eigen::Vector2d kf = design.householderQr().solve(y);
    s.k_closed_form = kf(0);
    s.floor_closed_form = kf(1);
  } else {
    s.k_closed_form = sxy / sxx;  // Σxy/Σx²: one regressor, nothing to condition
  }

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
  const MinimizeResult main = minimize_scaled(objective, algorithm, o, start[0], start[1]);
  s.timings.fit_s = seconds_since(t_fit);
  s.evaluations = objective.evaluations;
  s.optimizer_result = main.result;
  if (!main.ok && main.usage_error) {
    // NLopt refused the algorithm for this problem (e.g. GD_STOGO, which needs other
    // settings): a bad option, not an internal failure (helper qa)
    s.status = FitStatus::invalid_options;
    s.message = "algorithm: NLopt refused " + o.algorithm + " for this bound-constrained fit (" +
                main.result + "); use a local algorithm such as LD_LBFGS, LD_MMA, LN_COBYLA or LN_BOBYQA";
    s.k = nan;
    s.timings.total_s = seconds_since(t0);
    return s;
  }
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
    r.floor_m = s.floor_diameters * obs[i].z;
    r.predicted_m = s.k * obs[i].x + r.floor_m;
    r.residual_m = r.measured_m - r.predicted_m;
    ss_res += r.residual_m * r.residual_m;
    ss_tot += (obs[i].y - mean_y) * (obs[i].y - mean_y);
    s.residuals.push_back(std::move(r));
  }
  s.rmse = std::sqrt(ss_res / static_cast<double>(obs.size()));
  // SStot at the rounding level of y (identical measurements whose mean is not exactly one
  // of them) is 0: R² would be noise (R² = -1e4 was seen for three identical runs).
  const bool constant_y = !(ss_tot > 1e-24 * syy);
  s.r2 = single_x || constant_y ? nan : 1.0 - ss_res / ss_tot;
  double x_single = 0.0;
  for (const auto& ob : obs) x_single = std::max(x_single, ob.x);
  if (single_x)
    s.warnings.push_back(std::string(s.n_zero_regressor > 0 ? "every case with " + x_name + " > 0"
                                                           : "every case") +
                         " has the same " + x_name + " (" + number_text(x_single) +
                         " m): the constant is only the ratio of the mean measured thickness to it, "
                         "R² is undefined and no confidence interval is given; cases at two or more " +
                         x_name + " values are needed to test the model");
  else if (constant_y)
    s.warnings.push_back("every measured thickness is the same (" + number_text(obs.front().y) +
                         " m): R² (1 - SSres/SStot) is undefined, SStot being 0");

  if (s.k >= o.upper_bound * (1.0 - 1e-9)) {
    s.status = FitStatus::degenerate;
    s.message = "the fitted constant reached its upper bound " + number_text(o.upper_bound) +
                " (closed form " + number_text(s.k_closed_form) + "): the measured thicknesses are "
                "far larger than " + x_name + " allows; check the units (metres) of the inputs";
    s.timings.total_s = seconds_since(t0);
    return s;
  }
  if (!(s.k > 0.0)) {
    s.status = FitStatus::degenerate;
    s.message = with_z ? "the fitted k is 0: the grain floor alone explains the measured smears"
                : syy > 0.0 ? "the fitted constant is 0: every case with " + x_name +
                                  " > 0 has a measured thickness of 0 (the smears measured are "
                                  "all at " + x_name + " = 0)"
                            : std::string("the fitted constant is 0: no case shows a smear (every "
                                          "measured thickness is 0)");
    s.timings.total_s = seconds_since(t0);
    return s;
  }

  // Percentile bootstrap over the observations.
  s.k_ci95 = {s.k, s.k};
  s.floor_ci95 = {s.floor_diameters, s.floor_diameters};
  if (o.bootstrap_samples > 0 && !single_x) {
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
      const MinimizeResult b = minimize_scaled(objective, algorithm, o, s.k, s.floor_diameters);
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
    // n cases have only C(2n − 1, n) distinct resamples (3 for 2 cases, 126 for 5): the
    // percentile interval of so few is coarse, however many are drawn (reported without a
    // word before; session-16 note)
    if (n < 6 && estimates.size() >= 2) {
      double distinct = 1.0;
      for (std::size_t j = 1; j <= n; ++j) distinct = distinct * double(n - 1 + j) / double(j);
      s.warnings.push_back("only " + std::to_string(n) + " cases: the bootstrap can draw at most " +
                           std::to_string(std::llround(distinct)) +
                           " distinct resamples of them, so the confidence interval is coarse; "
                           "6 or more cases give a usable one");
    }
    if (estimates.size() >= 2) {
      s.k_bootstrap_sd = gsl_stats_sd(estimates.data(), 1, estimates.size());
      s.k_ci95 = percentile_interval(estimates, o.confidence);
      if (with_z) s.floor_ci95 = percentile_interval(floors, o.confidence);
      s.has_interval = true;
    } else {
      s.warnings.push_back("fewer than 2 bootstrap resamples could be fitted: no confidence "
                           "interval is given");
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
