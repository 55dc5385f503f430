// Sample percentiles of Monte-Carlo results.
//
// Definition (Hyndman & Fan 1996, "Sample quantiles in statistical packages", The American
// Statistician 50(4), definition 7; the default of R and NumPy): for n sorted values
// x[0] <= ... <= x[n-1] and a probability p in [0, 1], h = (n - 1)·p and
//   Q(p) = x[floor(h)] + (h - floor(h))·(x[floor(h) + 1] - x[floor(h)]).
// P10, P50 and P90 are Q(0.10), Q(0.50) and Q(0.90): P10 is the value that 10 % of the samples
// fall below (non-exceedance). Note: petroleum reserves reporting often uses the reverse
// (P90 = the low case); smear always has P10 <= P50 <= P90. When all samples are equal, every
// percentile is exactly that value.
#pragma once

#include <span>

namespace smear::analytic {

struct Percentiles {
  double p10 = 0.0;
  double p50 = 0.0;
  double p90 = 0.0;
};

/// Q(p) of `values` (definition 7 above). Reorders `values` (O(n), std::nth_element).
/// Throws std::invalid_argument for an empty span, a NaN value or p outside [0, 1].
double percentile(std::span<double> values, double p);

/// P10, P50 and P90 of `values` (definition 7). Reorders `values`; O(n).
Percentiles p10_p50_p90(std::span<double> values);

}  // namespace smear::analytic
