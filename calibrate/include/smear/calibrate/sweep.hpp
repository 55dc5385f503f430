// Planning a calibration batch: the set of SDEM cases that vary the clay friction angle φc
// and the clay thickness Tc (optionally φs and the throw) around a base case, following
// the design of Egholm et al. (Geology 2008) Fig. 4A (φc at the base Tc) and Fig. 4B (Tc at
// the base φc). The plan is numbers only; the CLI turns it into case files.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace smear::calibrate {

/// What the sweep varies in the base case (read from its case file by the CLI).
struct BaseCase {
  double phi_clay_deg = 5.0;             ///< φc [deg]
  double phi_sand_deg = 35.0;            ///< φs [deg]
  double clay_thickness_m = 0.10;        ///< Tc [m]
  double upper_sand_thickness_m = 0.10;  ///< the layer above the clay [m]
  double throw_m = 0.42;                 ///< total throw of the run [m]
  std::uint64_t seed = 1;                ///< packing seed
};

enum class SweepDesign {
  one_at_a_time,  ///< "paper": each parameter varied alone around the base (Fig. 4A, 4B)
  grid,           ///< "grid": every combination of the listed values
};
const char* to_string(SweepDesign d);  ///< "paper", "grid"
bool sweep_design_from_string(std::string_view s, SweepDesign* out);

/// The sweep. Empty lists take the defaults below.
struct SweepSpec {
  SweepDesign design = SweepDesign::one_at_a_time;
  /// φc values [deg]; default 5, 10, 15, 20, 25, 30 (the paper's Fig. 4A range).
  std::vector<double> phi_clay_deg;
  /// Tc values [m]; default base Tc × {0.5, 0.75, 1, 1.25, 1.5} (Fig. 4B).
  std::vector<double> clay_thickness_m;
  /// φs values [deg]; default: the base value only.
  std::vector<double> phi_sand_deg;
  /// Throw values [m]; default: the base value only.
  std::vector<double> throw_m;
  /// Runs per parameter set, with packing seeds base, base + 1, ...; >= 1.
  int replicates = 1;
  /// Thinnest upper sand allowed when Tc grows (the box height is kept, so the upper sand
  /// gives up what the clay gains) [m]; the adjusted thickness must be > this.
  double min_upper_sand_thickness_m = 0.0;
};

/// The default φc list of the paper-style sweep [deg].
std::vector<double> default_phi_clay_deg();
/// The default Tc multipliers of the base Tc.
std::vector<double> default_clay_thickness_factors();

/// One run of the batch.
struct PlannedCase {
  std::string id;                   ///< unique, file-name safe, e.g. "c003-phic15-tc100mm"
  std::vector<std::string> series;  ///< "phi_clay", "clay_thickness", "phi_sand", "throw", "grid"
  double phi_clay_deg = 0.0;
  double phi_sand_deg = 0.0;
  double clay_thickness_m = 0.0;
  double upper_sand_thickness_m = 0.0;  ///< adjusted so upper sand + clay is the base's
  double throw_m = 0.0;
  std::uint64_t seed = 0;
  int replicate = 0;
};

struct SweepPlan {
  std::vector<PlannedCase> cases;
  std::vector<std::string> notes;  ///< e.g. the upper-sand adjustment
  std::string error;               ///< non-empty when the sweep is invalid (names the value)
  bool ok() const { return error.empty(); }
};

/// Plans the batch: cases in a fixed order (series by series, values in the given order),
/// identical parameter sets merged (the base case belongs to several series).
SweepPlan plan_sweep(const BaseCase& base, const SweepSpec& spec);

}  // namespace smear::calibrate
