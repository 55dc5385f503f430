// `smear sdem measure RUN_DIR --out FILE.json [--snapshot K] [measurement options] [--plot P]`:
// measures the smear again in a snapshot of a finished `smear sdem run`, with the run's
// measurement options or others, without running the simulation again (docs/sdem-cases.md,
// "Measuring a run again").
//
// Reads RUN_DIR/result.json (the case under "input", the source bed's thickness as run, the
// settled height and porosity, each snapshot's throw) and RUN_DIR/snapshot-K-throw-*.vtp
// (sdem::read_vtp), calls sdem::measure_sandbox_state, the function the run measured with,
// and writes a document shaped like result.json: the run's result.json with its smear keys,
// "throw_m", "measurement" and "final" replaced by the re-measurement's, plus a
// "remeasured" block saying what was measured and what the run's own result said. So
// `smear calibrate fit` reads it like a result.json. Nothing is written on bad input (exit 2).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "commands/sdem_group.hpp"
#include "figures/figure_library.hpp"
#include "smear/sdem/sandbox.hpp"
#include "smear/sdem/vtk_reader.hpp"
#include "support/cli_checks.hpp"
#include "support/json_input.hpp"
#include "support/sdem_case.hpp"
#include "support/sdem_result.hpp"

namespace smear::cli {
namespace {

namespace fs = std::filesystem;

struct MeasureOptions {
  std::string run_dir, out, plot;
  long long snapshot = -1;  ///< -1: the last snapshot
  std::optional<std::size_t> stations;
  std::optional<double> far_min, far_max;
  std::string trace_basement_face;  ///< "", "true" or "false"
};

/// The snapshot file of index `k` in `dir`: the one snapshot-K-throw-*.vtp (InputError when
/// there is none or more than one).
fs::path snapshot_file(const fs::path& dir, std::size_t k) {
  const std::string head = "snapshot-" + std::to_string(k) + "-throw-";
  std::vector<fs::path> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(head) && name.ends_with(".vtp") && !it->is_directory(ec)) found.push_back(it->path());
  }
  if (found.empty())
    throw InputError(dir.string() + ": no " + head + "*.vtp: the run's snapshot " + std::to_string(k) +
                     " is not there (smear sdem run writes one per entry of snapshot_throws_m)");
  if (found.size() > 1)
    throw InputError(dir.string() + ": " + std::to_string(found.size()) + " files " + head +
                     "*.vtp; keep the run's own one");
  return found.front();
}

void measure_command(const MeasureOptions& o) {
  const fs::path dir(o.run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(o.run_dir + ": not a directory; give the --out directory of a `smear sdem run`");
  const std::string result_path = (dir / "result.json").string();
  if (!fs::exists(fs::symlink_status(result_path, ec)))
    throw InputError(result_path + ": no such file: " + o.run_dir +
                     " holds no finished run (result.json is written at its end)");
  if (o.out.empty()) throw InputError("--out: empty path; give the file to write");
  if (same_file(o.out, result_path))
    throw InputError("--out " + o.out + " is the run's own result.json; write the re-measurement elsewhere");
  if (!o.plot.empty() && same_file(o.plot, o.out))
    throw InputError("--plot and --out name the same file " + o.out);
  require_writable_output("--out", o.out);
  if (!o.plot.empty()) {
    require_writable_output("--plot", o.plot);
    figures::figure_library();  // before the work, not after it
  }

  const JsonNode result = JsonNode::load_file(result_path);
  result.require_object();
  const std::string schema = result.string_or("schema", "");
  if (schema != "smear-sdem-result/1")
    result.at("schema").fail("is \"" + schema + "\", not \"smear-sdem-result/1\" (a result.json of smear sdem run)");
  auto loaded = load_sdem_case(result.at("input"));
  sdem::SandboxCase& config = loaded.config;
  // the options given here, on top of the run's (its case's "measurement" block or defaults)
  auto& m = config.measurement;
  if (o.stations) m.stations = *o.stations;
  if (o.far_min) m.far_min = *o.far_min;
  if (o.far_max) m.far_max = *o.far_max;
  if (!o.trace_basement_face.empty()) m.trace_footwall_face = o.trace_basement_face == "true";
  if (!(m.far_max > m.far_min))
    throw InputError("--far-min " + format_value(m.far_min) + " and --far-max " + format_value(m.far_max) +
                     ": the far-field window needs far_min < far_max");

  const double tc = result.number("clay_thickness_m", Range::positive());
  const double settled_height = result.number("settled_height_m", Range::positive());
  const double settled_porosity = result.number("settled_porosity", Range::half_open(0, 1));
  const auto snaps = result.array("snapshots", 1);
  std::size_t k = snaps.size() - 1;
  if (o.snapshot >= 0) {
    if (static_cast<std::size_t>(o.snapshot) >= snaps.size())
      throw InputError("--snapshot " + std::to_string(o.snapshot) + ": the run has snapshots 0 to " +
                       std::to_string(snaps.size() - 1) + " (result.json: snapshots)");
    k = static_cast<std::size_t>(o.snapshot);
  }
  const double throw_m = snaps[k].number("throw_m", Range::non_negative());
  const fs::path vtp = snapshot_file(dir, k);
  sdem::ParticleState state;
  try {
    state = sdem::read_vtp(vtp.string());
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  if (state.size() == 0) throw InputError(vtp.string() + ": the snapshot holds no particles");
  if (const auto want = snaps[k].find("particles"); want && want->is_number()) {
    const long long n = want->as_integer(0, 1LL << 40);
    if (static_cast<std::size_t>(n) != state.size())
      throw InputError(vtp.string() + ": " + std::to_string(state.size()) + " particles, but result.json's snapshots[" +
                       std::to_string(k) + "] has " + std::to_string(n) + ": not this run's snapshot");
  }

  constexpr double kPi = 3.14159265358979323846;
  const double slip = throw_m / std::sin(config.fault_dip_deg * kPi / 180.0);
  const sdem::SandboxSnapshotStats stats =
      sdem::measure_sandbox_state(config, state, slip, tc, settled_height, settled_porosity);

  nlohmann::json doc = result.raw();
  // what the run measured in the same snapshot (result.json: snapshots[k]), for comparison
  const nlohmann::json& run_snapshot = snaps[k].raw();
  auto run_value = [&](const char* key) {
    return run_snapshot.contains(key) ? run_snapshot[key] : nlohmann::json(nullptr);
  };
  const nlohmann::json original = {
      {"throw_m", throw_m},
      {"fault_trace_length_m", run_value("fault_trace_length_m")},
      {"fault_trace_coverage", run_value("fault_trace_coverage")},
      {"smear_thickness_mean_m", run_value("smear_thickness_mean_m")},
      {"smear_thickness_min_m", run_value("smear_thickness_min_m")},
      {"continuous", run_value("continuous")},
      {"smear_status", run_value("smear_status")},
      {"measurement", doc.contains("measurement") ? doc["measurement"] : nlohmann::json(nullptr)}};
  doc.update(sdem_smear_json(stats.smear));
  doc["throw_m"] = stats.throw_m;
  doc["measurement"] = sdem_measurement_options_json(m);
  nlohmann::json final_stats = sdem_snapshot_json(stats, config);
  doc["final"] = final_stats;
  doc["remeasured"] = {{"snapshot", k},
                       {"snapshot_file", vtp.filename().string()},
                       {"run_result", result_path},
                       {"run", original}};

  sdem::SandboxResult for_plot;
  for_plot.throw_m = stats.throw_m;
  for_plot.smear = stats.smear;
  AtomicOutput json_out(o.out);
  json_out.write(doc.dump(2) + "\n");
  // the figure writes itself into place (as calibrate fit's); removed again if the result fails
  const bool plotted = !o.plot.empty() && !stats.smear.profile.empty();
  if (plotted) figures::figure_library().sandbox_profile_plot(for_plot, o.plot);
  const auto& s = stats.smear;
  std::cout << "smear sdem measure: snapshot " << k << " (throw " << format_value(100 * stats.throw_m, 4)
            << " cm, " << state.size() << " particles): ";
  if (s.status == sdem::SmearStatus::ok)
    std::cout << "Lf " << format_value(s.fault_trace_length_m, 4) << " m, mean smear thickness "
              << format_value(s.thickness_mean_m, 4) << " m, " << (s.continuous ? "continuous" : "not continuous")
              << ", trace coverage " << format_value(s.trace_coverage, 3);
  else
    std::cout << sdem::to_string(s.status) << ": " << s.message;
  const auto& lf = original["fault_trace_length_m"];
  const auto& tm = original["smear_thickness_mean_m"];
  if (lf.is_number() && tm.is_number())
    std::cout << "\n  the run measured in it: Lf " << format_value(lf.get<double>(), 4) << " m, mean smear thickness "
              << format_value(tm.get<double>(), 4) << " m";
  std::cout << "\nwrote " << o.out;
  if (plotted) std::cout << ", " << o.plot;
  std::cout << "\n" << std::flush;
  try {
    if (!std::cout) throw OutputError("standard output: write failed");
    json_out.commit();
  } catch (...) {
    if (plotted) remove_committed_figure(o.plot);  // no figure without its result
    throw;
  }
  if (!o.plot.empty() && !plotted)
    std::cerr << "smear sdem measure: note: no profile to plot (" << sdem::to_string(s.status) << "), "
              << o.plot << " not written\n";
}

void add_sdem_measure(CLI::App& root) {
  CLI::App* group = sdem_group(root);
  auto* cmd = group->add_subcommand(
      "measure", "Measure the smear again in a finished run's snapshot (other options, no new simulation)");
  auto o = std::make_shared<MeasureOptions>();
  cmd->add_option("run", o->run_dir, "The --out directory of a finished `smear sdem run`")->required();
  cmd->add_option("--out", o->out, "Re-measured result (shaped like result.json; calibrate fit reads it)")
      ->required();
  cmd->add_option("--snapshot", o->snapshot, "Snapshot index K (snapshot-K-throw-*.vtp; default: the last)")
      ->check(whole_number_in(0, 1000000));
  cmd->add_option("--stations", o->stations, "Stations between the cutoffs (CASE.json measurement.stations)")
      ->check(whole_number_in(1, 1000));
  cmd->add_option("--far-min", o->far_min, "Far-field window start, in Tc (measurement.far_min)")
      ->check(number_in(0, 10));
  cmd->add_option("--far-max", o->far_max, "Far-field window end, in Tc (measurement.far_max)")
      ->check(number_in(0, 20, true));
  cmd->add_option("--trace-basement-face", o->trace_basement_face,
                  "true or false: continue the trace down the basement face (measurement.trace_basement_face)")
      ->check(CLI::IsMember({"true", "false"}));
  cmd->add_option("--plot", o->plot, "Smear profile figure of the re-measurement (.png, .svg, .pdf)");
  cmd->callback([o] { measure_command(*o); });
}

CommandRegistration registration{"sdem measure", 42, &add_sdem_measure};

}  // namespace
}  // namespace smear::cli
