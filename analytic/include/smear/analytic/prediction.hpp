// The fault-seal prediction: from a stratigraphy and a fault to per-bed smear figures and
// an along-fault station table. This header is the contract shared by the CLI
// (`smear predict`), the probabilistic sampler and library users.
//
// Conventions (docs/MODELS.md): SI units, angles in degrees in these structs, depth positive
// downwards, layers listed top to bottom.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace smear::analytic {

enum class Lithology { sand, clay };

/// One bed of a stratigraphic column, with every material property resolved (the input
/// layer fills missing values from Vcl defaults before it builds this).
struct Layer {
  std::string name;
  double thickness_m = 0.0;          ///< > 0
  Lithology lithology = Lithology::sand;
  double friction_angle_deg = 30.0;  ///< [0, 90)
  double cohesion_pa = 0.0;          ///< >= 0
  double vshale = 0.0;               ///< [0, 1], used by SGR
};

/// Footwall and hanging-wall sequences (the same unless the user gives both).
struct Stratigraphy {
  std::vector<Layer> footwall;
  std::vector<Layer> hanging_wall;
};

/// A normal fault cutting the stratigraphy.
struct Fault {
  double throw_m = 0.0;                ///< vertical offset, >= 0
  std::optional<double> dip_deg;       ///< (0, 90]; default: the sand failure angle θs (Eq. 3)
  double depth_top_m = 0.0;            ///< depth of the top of the column, >= 0
  double max_burial_m = 0.0;           ///< maximum burial depth, for the AFPD constant
  double ssf_critical = 4.0;           ///< critical shale smear factor, > 0
  int stations = 200;                  ///< number of along-fault stations, >= 2
  double water_density_kg_m3 = 1030.0;
  double hydrocarbon_density_kg_m3 = 700.0;
};

/// The constant k of Eq. 5 and where it came from.
struct Calibration {
  double k = 1.0;
  bool calibrated = false;
  std::string source;  ///< file or description of the fit; empty when uncalibrated
};

/// What lies against what at a point of the fault.
enum class Juxtaposition { sand_sand, sand_clay, clay_clay };
const char* to_string(Juxtaposition j);  ///< "sand-sand", "sand-clay", "clay-clay"

/// Figures for one clay source bed (keys of MODELS.md's `beds[]`).
struct BedPrediction {
  std::string name;
  double theta_clay_deg = 0.0;          ///< Eq. 3 for the clay
  double theta_sand_deg = 0.0;          ///< Eq. 3 for the bounding non-clay layers
  double unstable_volume_m2 = 0.0;      ///< Eq. 4 (2D: area per unit strike length), >= 0
  double fault_trace_length_m = 0.0;    ///< Lf = (throw + Tc)/sin(dip)
  double smear_thickness_mean_m = 0.0;  ///< Eq. 5 with the calibration's k
  double ssf = 0.0;                     ///< throw / Tc (Lindsay et al. 1993)
  bool continuous = false;              ///< ssf <= ssf_critical and a smear is predicted
  std::string note;                     ///< why no smear is predicted, when none is
};

/// One point of the along-fault station table (keys of MODELS.md's `stations[]`).
struct Station {
  double depth_m = 0.0;            ///< true depth of the station
  double distance_m = 0.0;         ///< along-fault distance from the first station
  double sgr_pct = 0.0;            ///< shale gouge ratio [%] (Yielding et al. 1997)
  double csp = 0.0;                ///< clay smear potential, Eq. 1, summed over cutoffs
  double smear_thickness_m = 0.0;  ///< modelled smear thickness profile
  Juxtaposition juxtaposition = Juxtaposition::sand_sand;
  double afpd_bar = 0.0;           ///< across-fault pressure difference (Bretan et al. 2003)
  double column_height_m = 0.0;    ///< supportable hydrocarbon column
};

struct Prediction {
  Calibration calibration;
  double dip_deg = 0.0;  ///< the dip used (given, or θs by default)
  std::vector<BedPrediction> beds;
  std::vector<Station> stations;
  std::vector<std::string> notes;  ///< modelling notes (e.g. "no clay source beds")
};

/// The whole prediction of docs/MODELS.md for one fault and stratigraphy.
Prediction predict(const Stratigraphy& strat, const Fault& fault, const Calibration& calibration);

}  // namespace smear::analytic
