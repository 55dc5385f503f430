// DIR/result.json of `smear sdem run` (docs/sdem-cases.md, result.json): the keys the calibration reads,
// plus the run's metadata and the case echoed under "input".
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "smear/sdem/sandbox.hpp"

namespace smear::cli {

/// The result document. `input` is the case as given; `threads` the --threads value.
nlohmann::json sdem_result_json(const sdem::SandboxResult& result, const sdem::SandboxCase& config,
                                const nlohmann::json& input);

/// The smear keys of result.json (docs/sdem-cases.md): Lf, coverage, mean and minimum
/// thickness, continuity, status and message, the profile, the cutoffs and the trace.
nlohmann::json sdem_smear_json(const sdem::SmearMeasurement& m);

/// result.json's "measurement" block: the options the smear was measured with.
nlohmann::json sdem_measurement_options_json(const sdem::SmearMeasurementOptions& o);

/// The note for a measured smear whose trace covers under 90 % of the height between the
/// cutoffs (result.json "notes", sdem run's stderr), "" otherwise.
std::string partial_trace_note(const sdem::SmearMeasurement& m);
/// Whether a note of result.json "notes" is partial_trace_note's (whatever its percentage).
bool is_partial_trace_note(const std::string& note);

/// One snapshot's statistics as JSON (also used in result.json "snapshots").
nlohmann::json sdem_snapshot_json(const sdem::SandboxSnapshotStats& s, const sdem::SandboxCase& c);

}  // namespace smear::cli
