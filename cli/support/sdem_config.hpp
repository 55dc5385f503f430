// JSON mapping for `smear sdem settle CONFIG.json` and the biaxial result file.
//
// CONFIG.json (every key optional except "box" and "particles"; unknown keys are errors):
// {
//   "box":       {"width_m": 0.1, "height_m": 0.05},            // fill height of the packing
//   "particles": {"radius_min_m": 0.0002, "radius_max_m": 0.002,
//                 "size_distribution": "inverse_square",          // or "uniform"
//                 "target_count": 0,                              // 0 = fill height_m
//                 "density_kg_m3": 3000, "seed": 1},
//   "material":  {"friction_angle_deg": 5, "cohesion_pa": 0,
//                 "normal_stiffness_pa": 1e7, "tangential_stiffness_ratio": 0.5},
//   "settling":  {"max_time_s": 4, "kinetic_ratio": 1e-7, "consecutive_checks": 3},
//   "engine":    {"time_step_safety": 0.2, "damping": "local_mean", "damping_coefficient": 0.7,
//                 "contact_damping_ratio": 0, "density_scaling": 1, "regulation": true,
//                 "smoothing_passes": 4, "correction_passes": 1, "threads": 0}
// }
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "smear/sdem/biaxial.hpp"
#include "smear/sdem/packing.hpp"
#include "smear/sdem/simulation.hpp"
#include "support/json_input.hpp"

namespace smear::cli {

struct SettleConfig {
  sdem::PackingOptions packing;
  sdem::Material material;
  sdem::SettleOptions settling;
  sdem::SimulationOptions engine;
};

/// Reads and validates CONFIG.json; throws InputError naming file, JSON path and range.
SettleConfig load_settle_config(const std::string& path);
/// The same for a parsed document (errors name root.file()).
SettleConfig load_settle_config(const JsonNode& root);

/// Refuses, at `at`, a contact stiffness `kn_pa` too soft for a column of height
/// `column_height_m` of discs of density `density_kg_m3` under gravity `g` [m/s²]: at the
/// base a contact of a disc of radius r carries about ρ·g·H·2r, an overlap of 2ρgH/kn
/// radii, so kn < 20·ρ·g·H (a tenth of a radius) is refused. `default_name` is prefixed to
/// the value when kn is a default (e.g. "the default material.normal_stiffness_pa ", or
/// ""), `height_source` says where H came from (the message's closing parenthesis).
void require_column_stiffness(const JsonNode& at, const std::string& default_name, double kn_pa,
                              double density_kg_m3, double g, double column_height_m,
                              const std::string& height_source);
/// Only the "settling" block of CONFIG.json (settle --from: the state brings the rest);
/// the other blocks may be absent and are not read.
sdem::SettleOptions load_settling_block(const std::string& path);

/// Fills `engine` from an "engine" object (keys as above).
void read_engine_options(const JsonNode& node, sdem::SimulationOptions& engine);

/// The classic DEM contact laws of an "engine" object, off by default: "rotations" (bool),
/// "contact_friction" μ in [0, 10] and "rolling_resistance" η in [0, 10], which needs
/// rotations. Shared by CONFIG.json and the sandbox's CASE.json.
void read_contact_laws(const JsonNode& node, sdem::SimulationOptions& engine);

/// What R.json and stderr say about the envelope fit over `runs` (two runs or more): r² of
/// two points is 1 whatever they are, and confining stresses less than a factor 1.5 apart
/// leave c and φ of the envelope ill-determined (σ3 10,000 and 10,001 Pa fitted c = 2106 Pa
/// for an assigned c = 0; helper qa).
std::vector<std::string> envelope_warnings(const std::vector<sdem::BiaxialResult>& runs);
/// Notes on R.json's top-level numbers: what they summarise over several runs, and for one
/// run whose field did not localise, that its shear_band_angle_deg is no band angle.
std::vector<std::string> biaxial_summary_notes(const std::vector<sdem::BiaxialResult>& runs);

/// R.json's "settings" of a biaxial test (what, with φ, c and σ3, decides its result).
nlohmann::json biaxial_settings_json(const sdem::BiaxialOptions& options);
/// One finished biaxial test as `smear sdem biaxial --resume` keeps it (OUT.partial/), every
/// field of the result, exact (NaN as null), and back.
nlohmann::json biaxial_run_state(const sdem::BiaxialResult& result);
sdem::BiaxialResult biaxial_run_from_state(const nlohmann::json& state);

/// R.json of `smear sdem biaxial` (schema "smear-biaxial/1"); `resumed_tests` of the runs
/// were taken from a stopped run's kept tests (--resume), which R.json then says.
std::string biaxial_result_json(const sdem::BiaxialOptions& options,
                                const std::vector<sdem::BiaxialResult>& runs,
                                const sdem::EnvelopeFit* envelope, double wall_time_s,
                                std::size_t resumed_tests = 0);

/// The curves of an R.json file for plotting: per run (σ3, ε, σ1, σ3, εv).
struct BiaxialCurves {
  double friction_angle_assigned_deg = 0;
  double cohesion_assigned_pa = 0;  ///< absent in the file: 0
  std::vector<double> confining_pa;
  std::vector<std::vector<double>> strain, ratio, volumetric;
};
BiaxialCurves load_biaxial_curves(const std::string& path);

}  // namespace smear::cli
