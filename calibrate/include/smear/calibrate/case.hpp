// One measured smear case used to calibrate k of Eq. 5 (Egholm et al.).
#pragma once

namespace smear::calibrate {

/// A measurement: materials, geometry and the measured mean smear thickness.
struct SmearCase {
  double phi_clay_deg = 0.0;
  double phi_sand_deg = 0.0;
  double clay_thickness_m = 0.0;
  double fault_trace_length_m = 0.0;
  double smear_thickness_mean_m = 0.0;
};

/// The Eq. 5 regressor V/Lf = [cot θc − cot θs]·Tc²/Lf [m] of one case, so that the
/// model is T̄cs = k·(V/Lf). Zero when φc ≥ φs (no mechanical smear).
double eq5_regressor_m(const SmearCase& c);

}  // namespace smear::calibrate
