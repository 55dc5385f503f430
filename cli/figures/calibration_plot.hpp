// The calibration figure of `smear calibrate fit --plot`, after Egholm et al. (Geology 2008)
// Fig. 4: measured mean smear thickness (open circles) and the fitted Eq. 5 line (A) against
// the clay friction angle at the base clay thickness, (B) against the clay thickness at the
// base friction angle; (C) measured against predicted for every case; (D) where a profile is
// given, thickness along the fault with the fitted CSP curve (Eq. 1, the paper's Fig. 4C).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "smear/calibrate/csp.hpp"
#include "smear/calibrate/fit.hpp"

namespace smear::cli::figures {

struct CalibrationPlotInput {
  std::vector<calibrate::SmearCase> cases;
  calibrate::FitSummary fit;  ///< the k fit of these cases (must be ok())
  /// The base case of the sweep; when absent, the most frequent value among the cases.
  std::optional<double> base_phi_clay_deg, base_clay_thickness_m, base_phi_sand_deg;
  /// The planned φc and Tc of each case (a batch's manifest), used to pick the series of
  /// panels A and B when the measured values differ from the planned ones (an SDEM run
  /// rescales its layers to the settled height). Empty: the cases' own values.
  std::vector<double> planned_phi_clay_deg, planned_clay_thickness_m;
  std::optional<calibrate::SmearProfile> profile;  ///< for panel D
  std::optional<double> csp_c;                     ///< fitted c of Eq. 1 for panel D
  std::string title;
};

/// How many cases panels A (series in φc) and B (series in Tc) show.
struct CalibrationPlotCounts {
  std::size_t panel_a = 0, panel_b = 0;
};

/// Measured values that belong to one design level, for inputs without planned values (a
/// `--table`): sorted, a value within 12% of the first value of the current group joins it
/// (an SDEM run's layer rescaling moves a measured Tc by a few %, design levels differ by
/// more). Returns each value's group mean, in input order.
std::vector<double> design_levels(const std::vector<double>& values, double relative_tolerance = 0.12);

/// Draws the figure to `path` (.png, .svg or .pdf, written atomically).
CalibrationPlotCounts draw_calibration_plot(const std::string& path, const CalibrationPlotInput& in);

}  // namespace smear::cli::figures
