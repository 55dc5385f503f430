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

}  // namespace smear::analytic
