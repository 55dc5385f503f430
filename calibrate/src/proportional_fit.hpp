// Internal: least-squares fit of y = a·x (a line through the origin), or of y = a·x + b·z
// (a second regressor, the grain floor of fit_k), with NLopt and a percentile bootstrap.
// Shared by fit_k (Eq. 5) and fit_csp_constant (Eq. 1).
#pragma once

#include <string>
#include <vector>

#include "smear/calibrate/fit.hpp"

namespace smear::calibrate::detail {

struct Observation {
  double x = 0.0;
  double y = 0.0;
  std::string id;
  double z = 0.0;  ///< second regressor (with_z only)
};

/// Fits `a` in y = a·x, or (with_z) `a` and `b` in y = a·x + b·z, b in [0,
/// options.floor_upper_bound]. Expects validated options and finite observations (x, z >= 0,
/// y >= 0); checks the count and degeneracy itself. Fills every field of the summary but
/// `model` (b goes to floor_diameters). `x_name` names x in messages ("V/Lf").
FitSummary fit_proportional(const std::vector<Observation>& obs, const FitOptions& options,
                            bool with_z = false, const std::string& x_name = "the regressor");

}  // namespace smear::calibrate::detail
