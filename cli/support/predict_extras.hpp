// What issue 6 adds to `smear predict` (owner: helper "geologist"): the probabilistic mode
// (--samples N, --seed S, --threads T) and the along-fault profile figure (--plot FILE).
// cli/commands/predict.cpp calls these four functions and nothing else of this file:
//
//   add_predict_extras(*cmd, opts->extras);                       // the options
//   const LoadedModel model = load_predict_model(o.extras, o.strat, o.fault);
//   ... prediction = analytic::predict(model.strat, model.fault, calibration) ...
//   auto doc = prediction_to_json(prediction, model.fault);
//   const auto dist = add_probabilistic_keys(o.extras, model, calibration, prediction, doc);
//   ... write doc, CSV ...
//   write_predict_plot(o.extras, model, prediction, dist);
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "smear/analytic/uncertainty.hpp"
#include "support/uncertain_input.hpp"

namespace smear::cli {

struct PredictExtras {
  std::size_t samples = 0;  ///< 0: deterministic (distribution objects are then an error)
  std::uint64_t seed = 1;
  int threads = 1;          ///< 0: all hardware threads; the result does not depend on it
  std::string plot;         ///< profile figure (.png/.svg/.pdf); empty: none
};

/// --samples, --seed, --threads, --plot.
void add_predict_extras(CLI::App& cmd, PredictExtras& extras);

/// The model to predict: plain numbers only without --samples; with --samples numbers or
/// distributions, `strat`/`fault` being the base case (every uncertain input at its mean).
/// Also checks --plot's extension and directory before anything is computed.
struct LoadedModel {
  analytic::Stratigraphy strat;
  analytic::Fault fault;
  std::optional<UncertainModel> uncertain;  ///< set with --samples
};
LoadedModel load_predict_model(const PredictExtras& extras, const std::string& strat_path,
                               const std::string& fault_path);

/// With --samples: runs the Monte-Carlo prediction and adds to `doc` (prediction_to_json of
/// `prediction`, the base case) per bed p10_/p50_/p90_smear_thickness_mean_m and
/// probability_continuous, per station p10_/p50_/p90_sgr_pct, and an "uncertainty" block
/// (samples, seed, percentile definition, inputs, notes). Without: does nothing, nullopt.
/// Progress goes to stderr when the run takes more than a few seconds.
std::optional<analytic::PredictionDistribution> add_probabilistic_keys(
    const PredictExtras& extras, const LoadedModel& model, const analytic::Calibration& calibration,
    const analytic::Prediction& prediction, nlohmann::ordered_json& doc);

/// With --plot: draws the along-fault profile (profile_plot.hpp). Without: does nothing.
void write_predict_plot(const PredictExtras& extras, const LoadedModel& model,
                        const analytic::Prediction& prediction,
                        const std::optional<analytic::PredictionDistribution>& distribution);

}  // namespace smear::cli
