// Internal: least-squares fit of y = a·x (a line through the origin) with NLopt and a
// percentile bootstrap. Shared by fit_k (Eq. 5) and fit_csp_constant (Eq. 1).
#pragma once

#include <string>
#include <vector>

#include "smear/calibrate/fit.hpp"

namespace smear::calibrate::detail {

struct Observation {
  double x = 0.0;
  double y = 0.0;
  std::string id;
};

/// Fits `a` in y = a·x. Expects validated options and finite observations (x >= 0, y >= 0);
/// checks the count and degeneracy itself. Fills every field of the summary but `model`.
FitSummary fit_proportional(const std::vector<Observation>& obs, const FitOptions& options);

}  // namespace smear::calibrate::detail
