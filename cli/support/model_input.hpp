// JSON loaders for the analytic model's inputs (docs/predict.md and docs/calibration.md):
// stratigraphy.json -> analytic::Stratigraphy, fault.json -> analytic::Fault, calibration
// files -> analytic::Calibration. Every failure is an InputError naming the file, the JSON
// path and the allowed range; unknown keys are errors.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "smear/analytic/prediction.hpp"
#include "support/json_input.hpp"

namespace smear::cli {

/// Reads one (possibly uncertain) number. The default reads a plain JSON number with
/// `node.as_number(range)`; the probabilistic mode passes a reader that also accepts
/// `{"dist": ...}` objects and returns a sample. A reader must throw InputError (via
/// node.fail) for anything it does not accept.
using NumberReader = std::function<double(const JsonNode& node, const Range& range)>;

/// The default NumberReader: a plain number inside `range`.
const NumberReader& plain_number_reader();

/// Allowed ranges, shared by the loaders, their docs and the probabilistic reader.
namespace input_range {
// from 1 µm: a thinner bed is none, and SSF = throw/Tc of a subnormal Tc overflowed to
// infinity (written as null; helper qa). The same floor as CASES.csv's clay_thickness_m.
inline Range thickness_m() { return Range::closed(1.0e-6, 1.0e5); }
inline Range friction_angle_deg() { return Range::half_open(0.0, 90.0); }
inline Range cohesion_pa() { return Range::closed(0.0, 1.0e10); }
inline Range vshale() { return Range::closed(0.0, 1.0); }
inline Range throw_m() { return Range::closed(0.0, 1.0e5); }
/// docs/design/MODELS.md: 0 < dip <= 90 (a dip so small that 1/sin(dip) overflows is refused by the
/// fault loader).
inline Range dip_deg() { return Range::open_closed(0.0, 90.0); }
inline Range depth_m() { return Range::closed(0.0, 1.0e5); }
inline Range ssf_critical() { return Range::open_closed(0.0, 1.0e3); }
/// Pore water: fresh water to dense brine, widely; the floor also refuses g/cm3 given for
/// kg/m3 (1.03), and it keeps h = AFPD/((ρw − ρhc) g) finite (a water density of 1e-305
/// made it infinite: "inf" in the CSV, null in the JSON; contract audit).
inline Range water_density_kg_m3() { return Range::closed(500.0, 2000.0); }
/// Hydrocarbon: gas to heavy oil, and below the water density (load_fault checks that).
inline Range hydrocarbon_density_kg_m3() { return Range::open_closed(0.0, 2000.0); }
inline constexpr long long stations_min = 2, stations_max = 100000;
}  // namespace input_range

/// stratigraphy.json: {"layers": [...]} (both walls), or "footwall" and "hanging_wall"
/// lists (growth faults), or "layers" plus one of them (which replaces that wall).
/// Optional root keys: "name", "description", "clay_cutoff_vshale" (default 0.4).
/// Layer keys: "name" (default "layer N"), "thickness_m" (required), "lithology"
/// ("sand"|"clay"), "friction_angle_deg", "cohesion_pa" (default 0), "vshale"; a layer
/// needs "lithology" or "vshale". Missing values come from analytic/material_defaults.hpp
/// and are listed in Stratigraphy::input_notes.
analytic::Stratigraphy load_stratigraphy(const JsonNode& root,
                                         const NumberReader& read = plain_number_reader());

/// fault.json: "throw_m" (required), "dip_deg", "depth_top_m", "max_burial_m",
/// "ssf_critical", "stations", "water_density_kg_m3", "hydrocarbon_density_kg_m3",
/// "name", "description".
analytic::Fault load_fault(const JsonNode& root, const NumberReader& read = plain_number_reader());

/// A calibration document (docs/calibration.md, the calibration file, schema "smear-calibration/1"); `source` names it.
analytic::Calibration load_calibration(const JsonNode& root, const std::string& source);
/// Reads and validates a calibration file.
analytic::Calibration load_calibration_file(const std::string& path);

/// The default calibration file of docs/calibration.md, the calibration file, first found of:
///   <directory of the running smear>/../share/smear/calibration/default.json,
///   <installed_data_dir>/calibration/default.json, <source_data_dir>/calibration/default.json.
/// Empty directories are skipped. nullopt when none exists.
std::optional<std::string> find_default_calibration(const std::string& installed_data_dir,
                                                    const std::string& source_data_dir);

/// The calibration a command uses (docs/calibration.md, the calibration file): k = 1 when `uncalibrated`, else the file
/// `explicit_path` when given, else the default file (find_default_calibration), else k = 1.
analytic::Calibration choose_calibration(const std::string& explicit_path, bool uncalibrated,
                                         const std::string& installed_data_dir,
                                         const std::string& source_data_dir);

}  // namespace smear::cli
