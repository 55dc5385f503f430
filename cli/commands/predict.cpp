// `smear predict`: stratigraphy + fault (+ calibration) -> the analytic clay smear prediction
// (docs/predict.md). Parses, validates, calls analytic::predict, writes; nothing else.
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "support/cli_checks.hpp"
#include "support/json_input.hpp"
#include "support/model_input.hpp"
#include "support/predict_extras.hpp"  // issue 6 (helper geologist): --samples, --plot
#include "support/prediction_output.hpp"
#include "data_dirs.hpp"

namespace smear::cli {
namespace {

struct PredictOptions {
  std::string strat, fault, calibration, out, csv;
  bool uncalibrated = false;
  PredictExtras extras;  // issue 6: --samples/--seed/--threads/--plot (support/predict_extras.hpp)
};

/// An output must not overwrite an input of the same run (found by helper qa: `--out S.json`
/// silently replaced the stratigraphy).
void require_not_an_input(const std::string& option, const std::string& out,
                          const PredictOptions& o) {
  if (out.empty()) return;
  for (const std::string* in : {&o.strat, &o.fault, &o.calibration}) {
    if (!in->empty() && same_file(out, *in)) {
      throw InputError(option + " " + out + ": is also an input of this run (" + *in +
                       "): choose another output path");
    }
  }
}

void run_predict(const PredictOptions& o) {
  require_not_an_input("--out", o.out, o);
  require_not_an_input("--csv", o.csv, o);
  require_not_an_input("--plot", o.extras.plot, o);
  if (!o.out.empty()) require_writable_output("--out", o.out);
  if (!o.csv.empty()) require_writable_output("--csv", o.csv);
  if (!o.out.empty() && !o.csv.empty() && same_file(o.out, o.csv)) {
    throw InputError("--out and --csv name the same file: " + o.out);
  }
  for (const std::string* other : {&o.out, &o.csv}) {
    if (!o.extras.plot.empty() && !other->empty() && same_file(o.extras.plot, *other)) {
      throw InputError("--plot and --out/--csv name the same file: " + o.extras.plot);
    }
  }
  // Issue 6: plain numbers, or with --samples distributions (then the base case at the means).
  const LoadedModel model = load_predict_model(o.extras, o.strat, o.fault);
  const auto& strat = model.strat;
  const auto& fault = model.fault;
  const auto calibration =
      choose_calibration(o.calibration, o.uncalibrated, kInstalledDataDir, kSourceDataDir);
  const auto prediction = analytic::predict(strat, fault, calibration);

  nlohmann::ordered_json doc = prediction_to_json(prediction, fault);
  // Issue 6: with --samples, p10_/p50_/p90_ keys and probability_continuous.
  const auto distribution = add_probabilistic_keys(o.extras, model, calibration, prediction, doc);
  const std::string json = json_text(doc);  // as prediction_json_text
  // Both outputs go to temporary files first and are renamed into place together.
  std::optional<AtomicOutput> json_out, csv_out;
  auto write_tmp = [](AtomicOutput& out, const std::string& path, const std::string& text) {
    std::FILE* f = std::fopen(out.tmp().c_str(), "wb");
    if (f == nullptr) throw InputError(path + ": cannot open for writing");
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": write failed");
  };
  if (!o.out.empty()) {
    json_out.emplace(o.out);
    write_tmp(*json_out, o.out, json);
  }
  if (!o.csv.empty()) {
    csv_out.emplace(o.csv);
    // With --samples: p10_/p50_/p90_sgr_pct columns (helper qa).
    write_tmp(*csv_out, o.csv,
              stations_csv_text(prediction, distribution ? &*distribution : nullptr));
  }
  // The figure first (it is written atomically itself): if drawing fails, the temporary
  // JSON/CSV files are removed and no output is left behind (found by helper qa).
  write_predict_plot(o.extras, model, prediction, distribution);  // issue 6: --plot
  try {
    if (o.out.empty()) {
      // printed before the files are renamed into place, so that a failed print leaves none
      std::cout << json << std::flush;
      if (!std::cout) throw OutputError("standard output: write failed");
    }
    AtomicOutput::commit_all({json_out ? &*json_out : nullptr, csv_out ? &*csv_out : nullptr});
    // a poor calibration is said on the terminal too, not only inside the JSON (new-user
    // review: a 2-case fit with R2 0.04 passed without a word)
    if (const auto w = doc["calibration"].find("warning"); w != doc["calibration"].end())
      std::cerr << "smear predict: warning: " << w->get<std::string>() << " (" << calibration.source << ")\n";
  } catch (...) {
    // no figure without its result (it stayed behind a failed --out; helper review)
    if (!o.extras.plot.empty()) remove_committed_figure(o.extras.plot);
    throw;
  }
}

void add_predict_command(CLI::App& root) {
  auto opts = std::make_shared<PredictOptions>();
  auto* cmd = root.add_subcommand(
      "predict",
      "Analytic clay smear prediction (Egholm et al. Eqs. 1-5, SSF, SGR, AFPD) for a "
      "stratigraphy and a fault");
  cmd->add_option("--strat", opts->strat, "Stratigraphy JSON (docs/predict.md)")
      ->required()
      ->check(kNonEmptyPath)
      ->type_name("S.json");
  cmd->add_option("--fault", opts->fault, "Fault JSON (docs/predict.md)")
      ->required()
      ->check(kNonEmptyPath)
      ->type_name("F.json");
  auto* cal = cmd->add_option("--calibration", opts->calibration,
                              "Calibration JSON (schema smear-calibration/1) giving k of Eq. 5; "
                              "default: the first found of <dir of smear>/../share/smear/"
                              "calibration/default.json (an installed tree, wherever it was "
                              "moved), <install prefix>/share/smear/calibration/default.json and "
                              "the source tree's data/calibration/default.json (build tree), "
                              "else k = 1; the "
                              "result's calibration.source names the file used")
                  ->check(kNonEmptyPath)
      ->type_name("C.json");
  cmd->add_flag("--uncalibrated", opts->uncalibrated,
                "Use k = 1 (\"calibrated\": false) even if a default calibration exists")
      ->excludes(cal);
  cmd->add_option("--out", opts->out, "Write the JSON result here (default: standard output)")
      ->check(kNonEmptyPath)
      ->type_name("R.json");
  cmd->add_option("--csv", opts->csv, "Also write the station table as CSV")
      ->check(kNonEmptyPath)
      ->type_name("stations.csv");
  add_predict_extras(*cmd, opts->extras);  // issue 6: --samples, --seed, --threads, --plot
  cmd->footer(
      "Example:\n"
      "  smear predict --strat data/examples/stratigraphy.json \\\n"
      "                --fault data/examples/fault.json --uncalibrated --csv stations.csv\n"
      "  -> beds[0]: theta_clay_deg 51.0, theta_sand_deg 62.5, unstable_volume_m2 28.92,\n"
      "     fault_trace_length_m 63.85, smear_thickness_mean_m 0.4530, ssf 5.0,\n"
      "     continuous false\n"
      "Exit codes: 0 done, 2 bad input (message names file, JSON path and allowed range),\n"
      "1 internal failure. Inputs and outputs: docs/predict.md.");
  cmd->callback([opts] { run_predict(*opts); });
}

CommandRegistration registration{"predict", 10, &add_predict_command};

}  // namespace
}  // namespace smear::cli
