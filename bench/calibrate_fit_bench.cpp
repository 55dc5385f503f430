// Benchmark: fit of k (Eq. 5) to 100 synthetic cases with the default 2000-resample
// bootstrap (FitOptions defaults). Target: < 1 s per fit.
//   build-*/bench/calibrate_fit_bench [cases] [bootstrap_samples] [repeats]
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "smear/calibrate/fit.hpp"

int main(int argc, char** argv) {
  namespace cal = smear::calibrate;
  const int n = argc > 1 ? std::atoi(argv[1]) : 100;
  cal::FitOptions options;
  if (argc > 2) options.bootstrap_samples = std::atoi(argv[2]);
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;

  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2026);
  std::vector<cal::SmearCase> cases;
  for (int i = 0; i < n; ++i) {
    cal::SmearCase c;
    c.phi_clay_deg = 5.0 + 25.0 * gsl_rng_uniform(rng);
    c.phi_sand_deg = 35.0;
    c.clay_thickness_m = 0.05 + 0.10 * gsl_rng_uniform(rng);
    c.fault_trace_length_m = (0.42 + c.clay_thickness_m) / std::sin(65.0 * std::numbers::pi / 180);
    c.smear_thickness_mean_m = 1.5 * cal::eq5_regressor_m(c) * (1.0 + 0.05 * gsl_ran_gaussian(rng, 1));
    cases.push_back(c);
  }
  gsl_rng_free(rng);

  std::vector<double> times;
  cal::FitSummary s;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    s = cal::fit_k(cases, options);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!s.ok()) {
      std::fprintf(stderr, "fit failed: %s\n", s.brief_report().c_str());
      return 1;
    }
  }
  std::sort(times.begin(), times.end());
  std::printf("calibrate_fit_bench: %d cases, %d bootstrap resamples, NLopt %s\n", n,
              options.bootstrap_samples, options.algorithm.c_str());
  std::printf("  %s\n", s.brief_report().c_str());
  std::printf("  evaluations: %d (fit) + %d (bootstrap)\n", s.evaluations, s.bootstrap_evaluations);
  std::printf("  wall time per fit: median %.4f s, min %.4f s, max %.4f s over %d repeats "
              "(target < 1 s)\n",
              times[times.size() / 2], times.front(), times.back(), repeats);
  return 0;
}
