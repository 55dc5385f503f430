// The fault-seal prediction: from a stratigraphy and a fault to per-bed smear figures and
// an along-fault station table. This header is the contract shared by the CLI
// (`smear predict`), the probabilistic sampler and library users.
//
// Conventions (docs/models.md): SI units, angles in degrees in these structs, depth positive
// downwards, layers listed top to bottom.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "smear/analytic/lithology.hpp"

namespace smear::analytic {

/// One bed of a stratigraphic column, with every material property resolved. The defaults
/// below are plain numbers, not the Vcl defaults of docs/models.md: a caller that has only
/// a lithology or a Vcl fills vshale and friction_angle_deg with default_vshale() and
/// friction_angle_from_vshale_deg() (material_defaults.hpp), as the CLI's loader does.
struct Layer {
  std::string name;
  double thickness_m = 0.0;  ///< > 0
  Lithology lithology = Lithology::sand;
  double friction_angle_deg = 30.0;  ///< [0, 90)
  double cohesion_pa = 0.0;          ///< >= 0
  double vshale = 0.0;               ///< [0, 1], used by SGR
};

/// Footwall and hanging-wall sequences. Both must be given: for matching walls, the same
/// list twice (the CLI's loader copies `layers` into both).
/// The footwall column's top lies at Fault::depth_top_m, the hanging wall's at
/// depth_top_m + throw_m (the throw is the offset of the top horizon). Clay beds are matched
/// across the fault by name (by position when both walls list the same names in order).
struct Stratigraphy {
  std::vector<Layer> footwall;
  std::vector<Layer> hanging_wall;
  /// Notes from building the layers (e.g. which defaults were taken); copied into
  /// Prediction::notes.
  std::vector<std::string> input_notes;
};

/// A normal fault cutting the stratigraphy.
struct Fault {
  double throw_m = 0.0;           ///< vertical offset, >= 0
  std::optional<double> dip_deg;  ///< (0, 90]; default: the sand failure angle θs (Eq. 3)
  double depth_top_m = 0.0;       ///< depth of the top of the column, >= 0
  double max_burial_m = 0.0;      ///< maximum burial depth [m], >= 0; AFPD's C uses
                                  ///< max(this, station depth) (docs/models.md choice 10)
  double ssf_critical = 4.0;      ///< critical shale smear factor, > 0
  int stations = 200;             ///< number of along-fault stations, >= 2
  double water_density_kg_m3 = 1030.0;
  double hydrocarbon_density_kg_m3 = 700.0;  ///< < water_density_kg_m3
};

/// The constant k of Eq. 5 and where it came from.
struct Calibration {
  double k = 1.0;  ///< k of Eq. 5 [-], > 0
  bool calibrated = false;
  std::string source;  ///< file or description of the fit; empty when uncalibrated
  std::optional<std::array<double, 2>> k_ci95;  ///< 95 % interval of k, when fitted
  double csp_c = 1.0;  ///< the constant c of Eq. 1, >= 0 (1 unless the calibration gives one)
  std::string method;  ///< how k was fitted (calibration file's "method"), may be empty
  std::optional<double> r2;        ///< coefficient of determination of the fit, when given
  std::optional<long long> n_cases;  ///< number of cases the fit used, when given
};

/// Figures for one clay source bed (keys of docs/design/MODELS.md's `beds[]`).
struct BedPrediction {
  std::string name;
  double theta_clay_deg = 0.0;          ///< Eq. 3 for the clay
  double theta_sand_deg = 0.0;          ///< Eq. 3 for the bounding non-clay layers
  double unstable_volume_m2 = 0.0;      ///< Eq. 4 (2D: area per unit strike length), >= 0
  double fault_trace_length_m = 0.0;    ///< Lf = (bed throw + T_hw)/sin(dip) [m]; (throw + Tc)/
                                        ///< sin(dip) when the walls match; 0 for a reverse offset
  double smear_thickness_mean_m = 0.0;  ///< Eq. 5 with the calibration's k [m]
  double ssf = 0.0;                     ///< bed throw / Tc [-] (Lindsay et al. 1993)
  bool continuous = false;              ///< ssf <= ssf_critical and a smear is predicted
  std::string note;                     ///< why no smear is predicted, when none is
  // Extras (beyond docs/design/MODELS.md's keys):
  double phi_clay_deg = 0.0;                ///< φc used (thickness-weighted over both walls)
  double phi_sand_deg = 0.0;                ///< φs: thickness-weighted non-clay φ in the window
  double clay_thickness_m = 0.0;            ///< Tc: mean of the footwall and hanging-wall thickness
  double throw_m = 0.0;                     ///< offset of the bed top across the fault
  double footwall_cutoff_top_m = 0.0;       ///< depth of the top of the footwall cutoff
  double hanging_wall_cutoff_base_m = 0.0;  ///< depth of the base of the hanging-wall cutoff
};

/// One point of the along-fault station table (keys of docs/design/MODELS.md's `stations[]`).
struct Station {
  double depth_m = 0.0;            ///< true depth of the station [m]
  double distance_m = 0.0;         ///< along-fault distance from the first station [m]
  double sgr_pct = 0.0;            ///< shale gouge ratio [%] (Yielding et al. 1997)
  double csp = 0.0;                ///< clay smear potential, Eq. 1, summed over cutoffs [m]
  double smear_thickness_m = 0.0;  ///< modelled smear thickness profile [m]
  Juxtaposition juxtaposition = Juxtaposition::sand_sand;
  double afpd_bar = 0.0;         ///< across-fault pressure difference [bar] (Bretan et al. 2003)
  double column_height_m = 0.0;  ///< supportable hydrocarbon column [m]
};

struct Prediction {
  Calibration calibration;
  double dip_deg = 0.0;        ///< the dip used (given, or θs by default)
  bool dip_from_sand = false;  ///< true when the dip was not given and θs was used
  std::vector<BedPrediction> beds;
  std::vector<Station> stations;
  std::vector<std::string> notes;  ///< modelling notes (e.g. "no clay source beds")
};

/// The whole prediction of docs/models.md for one fault and stratigraphy.
///
/// Purpose: per clay source bed, Eqs. 3–5 of Egholm et al. with the SSF (Lindsay et al.
///   1993); per along-fault station, SGR (Yielding et al. 1997), CSP (Eq. 1, summed over
///   every bed and both cutoffs), the modelled smear thickness profile, the juxtaposition,
///   AFPD and column height (Bretan et al. 2003).
/// Steps:
///   1. Columns: footwall top at depth_top_m, hanging wall top at depth_top_m + throw_m;
///      cumulative tables (Column) for Vsh, non-clay thickness and φ.
///   2. Fault dip: the given dip, or θs = 45° + φ̄s/2 (Eq. 3) with φ̄s the thickness-weighted
///      mean φ of all non-clay layers of both walls over the station interval.
///   3. Each clay bed: θc (Eq. 3); θs from the thickness-weighted mean φ of the non-clay
///      layers of both walls inside its throw window (the depth interval from the top of
///      its footwall cutoff to the base of its hanging-wall cutoff); V (Eq. 4, 0 when
///      φc >= φs); Lf; T̄cs = k·V/Lf (Eq. 5); SSF and continuity.
///   4. Stations evenly spaced in depth from the footwall top to the deepest column base.
/// Inputs: strat (both walls non-empty, every layer resolved), fault, calibration.
/// Output: Prediction; cases with no smear (no clay beds, φc >= φs, zero throw) are not
///   errors: the bed's `note` and `notes` say why. Throws std::invalid_argument, naming the
///   field, its value and the rule, when a wall has no layers or a value is outside the
///   range documented on Layer, Fault and Calibration (thickness > 0, φ in [0, 90), Vsh in
///   [0, 1], throw >= 0, dip in (0, 90], stations >= 2, ρw > ρhc, k > 0, …): a programmer
///   error, since the CLI loader rejects such input first.
/// Cost: O(beds · stations + layers · log layers); one allocation per output vector.
/// Thread safety: a pure function of its arguments (no global or static state), so it may
/// be called from any number of threads at once.
Prediction predict(const Stratigraphy& strat, const Fault& fault, const Calibration& calibration);

}  // namespace smear::analytic
