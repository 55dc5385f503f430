// `smear triangle`: the triangle (juxtaposition) diagram of a 1-D stratigraphy for throws
// 0..M (Knipe 1997), with SGR and smear-thickness contours (cli/figures/triangle_plot.hpp).
// Parses, validates, calls the library, writes; nothing else.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "figures/figure_library.hpp"
#include "support/cli_checks.hpp"
#include "support/json_input.hpp"
#include "support/model_input.hpp"
#include "support/uncertain_input.hpp"
#include "data_dirs.hpp"

namespace smear::cli {
namespace {

struct TriangleOptions {
  std::string strat, fault, out, calibration;
  double max_throw_m = 0;
  std::size_t throws = 241;
  bool uncalibrated = false;
};

void run_triangle(const TriangleOptions& o) {
  namespace fs = std::filesystem;
  figures::check_figure_output("--out", o.out);
  // Before any work: its directory exists and is writable, and it is not a directory (these
  // used to surface only when the finished figure was moved into place, as exit 1).
  require_writable_output("--out", o.out);
  if (!(o.max_throw_m > 0) || !std::isfinite(o.max_throw_m) || o.max_throw_m > 1e5) {
    // every digit: "--max-throw 100000.001" read "--max-throw 100000 is outside" (helper qa)
    char v[32];
    const auto end = std::to_chars(v, v + sizeof v, o.max_throw_m).ptr;  // shortest exact
    throw InputError("--max-throw " + std::string(v, end) + " is outside (0, 100000] m");
  }
  const JsonNode strat_root = JsonNode::load_file(o.strat);
  const auto strat = load_stratigraphy(strat_root, deterministic_number_reader());
  // The diagram pairs every footwall layer with every hanging-wall layer: 10^5 layers ran for
  // hours (found by helper qa), 5,000 for minutes and 20 GB; 1,000 take 9 s and 0.8 GB. A
  // readable diagram has far fewer.
  constexpr std::size_t kMaxTriangleLayers = 1000;
  for (const auto* wall : {&strat.footwall, &strat.hanging_wall}) {
    if (wall->size() > kMaxTriangleLayers) {
      throw InputError(o.strat + ": " + std::to_string(wall->size()) +
                       " layers in a wall: smear triangle draws at most " +
                       std::to_string(kMaxTriangleLayers) +
                       " per wall (smear predict takes up to any number)");
    }
  }
  for (const std::string* in : {&o.strat, &o.fault, &o.calibration}) {
    if (!in->empty() && same_file(o.out, *in)) {
      throw InputError("--out " + o.out + ": is also an input of this run (" + *in +
                       "): choose another path");
    }
  }
  analytic::Fault fault;
  if (!o.fault.empty()) fault = load_fault(JsonNode::load_file(o.fault), deterministic_number_reader());
  const analytic::Calibration calibration =
      choose_calibration(o.calibration, o.uncalibrated, kInstalledDataDir, kSourceDataDir);
  figures::TrianglePlotInput in;
  in.strat = &strat;
  in.fault = &fault;
  in.mark_fault_throw = !o.fault.empty() && fault.throw_m <= o.max_throw_m;
  if (!o.fault.empty() && fault.throw_m > o.max_throw_m) {
    std::cerr << "smear triangle: note: the fault's throw " << fault.throw_m
              << " m is beyond --max-throw " << o.max_throw_m
              << " m, so it is not marked; give --max-throw >= " << fault.throw_m << " to see it\n";
  }
  in.calibration = &calibration;
  in.max_throw_m = o.max_throw_m;
  in.throws = o.throws;
  in.depths = 481;
  // the stratigraphy's own "name" when it has one, else the file's name
  in.title = strat_root.find("name") ? strat_root.string("name") : fs::path(o.strat).filename().string();
  figures::figure_library().triangle_plot(o.out, in);
}

void add_triangle_command(CLI::App& root) {
  auto opts = std::make_shared<TriangleOptions>();
  auto* cmd = root.add_subcommand(
      "triangle",
      "Triangle (juxtaposition) diagram of a stratigraphy for throws 0..M (Knipe 1997) with "
      "SGR and smear-thickness contours");
  cmd->add_option("--strat", opts->strat, "Stratigraphy JSON (docs/predict.md)")
      ->required()
      ->check(kNonEmptyPath)
      ->type_name("S.json");
  cmd->add_option("--max-throw", opts->max_throw_m, "Largest throw of the diagram [m]")
      ->required()
      ->check(number_in(0.0, 1e5, true))  // at parse time, naming the value (option fuzz)
      ->type_name("M");
  cmd->add_option("--out", opts->out, "Figure file: .png, .svg or .pdf")->required()->type_name("tri.png");
  cmd->add_option("--fault", opts->fault,
                  "Fault JSON: depth of the column top, dip, SSFc, and its throw as a marker")
      ->check(kNonEmptyPath)
      ->type_name("F.json");
  cmd->add_option("--throws", opts->throws, "Throw samples of the contour grid (default 241)")
      ->check(whole_number_in(21, 2000))
      ->type_name("N");
  auto* cal = cmd->add_option("--calibration", opts->calibration,
                              "Calibration JSON giving k of Eq. 5 (default as smear predict: the installed, else the source tree's data/calibration/default.json, else k = 1)")
                  ->check(kNonEmptyPath)
      ->type_name("C.json");
  cmd->add_flag("--uncalibrated", opts->uncalibrated, "Use k = 1")->excludes(cal);
  cmd->footer(
      "Example:\n"
      "  smear triangle --strat data/examples/multibed_stratigraphy.json --max-throw 120 \\\n"
      "                 --fault data/examples/multibed_fault.json --out tri.png\n"
      "Exit codes: 0 done, 2 bad input, 1 internal failure. Figures: docs/figures.md.");
  cmd->callback([opts] { run_triangle(*opts); });
}

CommandRegistration registration{"triangle", 20, &add_triangle_command};

}  // namespace
}  // namespace smear::cli
