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
#include <cstdlib>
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

/// True when `path` is one of the files a run writes in `dir` (result.json, profile.png, a
/// snapshot, anything in checkpoint/): an output of this command must not replace it.
bool is_a_run_file(const fs::path& dir, const std::string& path) {
  std::error_code ec;
  const fs::path run = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  const fs::path out = fs::path(resolved_output_path(path));
  const std::string name = out.filename().string();
  if (out.parent_path() == run)
    return name == "result.json" || name == "profile.png" || name == "checkpoint" ||
           (name.starts_with("snapshot-") && name.find("-throw-") != std::string::npos);
  const fs::path in_ckpt = out.lexically_relative(run / "checkpoint");
  return !in_ckpt.empty() && *in_ckpt.begin() != "..";
}

/// |a − b| within `rel` of |b| (the run's own numbers, written and read back).
bool agrees(double a, double b, double rel) { return std::abs(a - b) <= rel * std::abs(b); }

void measure_command(const MeasureOptions& o) {
  const fs::path dir(o.run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(o.run_dir + ": not a directory; give the --out directory of a `smear sdem run`");
  const std::string result_path = (dir / "result.json").string();
  if (!fs::exists(fs::symlink_status(result_path, ec)))
    throw InputError(result_path + ": no such file: " + o.run_dir +
                     " holds no finished run (result.json is written at its end)");
  // a regular file only: a FIFO there blocked the read forever (helper review)
  if (!fs::is_regular_file(result_path, ec))
    throw InputError(result_path + ": not a regular file; a finished run's result.json is one");
  if (o.out.empty()) throw InputError("--out: empty path; give the file to write");
  for (const auto& [option, path] : {std::pair<std::string, std::string>{"--out", o.out}, {"--plot", o.plot}})
    if (!path.empty() && is_a_run_file(dir, path))
      throw InputError(option + " " + path + " is one of the run's own files (result.json, profile.png, "
                       "a snapshot, checkpoint/); write the re-measurement elsewhere");
  if (!o.plot.empty() && same_file(o.plot, o.out))
    throw InputError("--plot and --out name the same file " + o.out);
  require_writable_output("--out", o.out);
  if (!o.plot.empty()) {
    figures::check_figure_output("--plot", o.plot);  // .png/.svg/.pdf and the library, before the work
    require_writable_output("--plot", o.plot);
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
  const auto run_measurement = result.at("input").find("measurement");
  auto origin = [&](const char* key, bool given) {
    if (given) return std::string("--") + (std::string(key) == "far_min" ? "far-min" : "far-max");
    if (run_measurement && run_measurement->has(key)) return "the run's input.measurement." + std::string(key);
    return "the default " + std::string(key);
  };
  if (o.stations) m.stations = *o.stations;
  if (o.far_min) m.far_min = *o.far_min;
  if (o.far_max) m.far_max = *o.far_max;
  if (!o.trace_basement_face.empty()) m.trace_footwall_face = o.trace_basement_face == "true";
  if (!(m.far_max > m.far_min))
    throw InputError(origin("far_min", bool(o.far_min)) + " = " + format_value(m.far_min) + " is not below " +
                     origin("far_max", bool(o.far_max)) + " = " + format_value(m.far_max) +
                     ": the far-field window needs far_min < far_max (far_min in [0, 10], far_max in (far_min, 20])");

  // the settled packing's numbers, checked against the case as the run derived them (a run
  // scales every layer by settled height / Σ thickness; helper review: 1e300 reached the
  // measurement's allocations)
  const double layer_scale = result.number("layer_scale", Range::positive());
  const double settled_height = result.number("settled_height_m", Range::positive());
  if (!agrees(settled_height, config.layers_thickness_m() * layer_scale, 1e-9))
    result.at("settled_height_m").fail("is " + format_value(settled_height) + " m, not the layers' " +
                                       format_value(config.layers_thickness_m()) + " m x layer_scale " +
                                       format_value(layer_scale) + " of this run");
  const int source = config.source_layer();
  const double tc_case = config.layers[static_cast<std::size_t>(source >= 0 ? source : int(config.layers.size() / 2))]
                             .thickness_m * layer_scale;
  const double tc = result.number("clay_thickness_m", Range::positive());
  if (!agrees(tc, tc_case, 1e-9))
    result.at("clay_thickness_m").fail("is " + format_value(tc) + " m, not the source bed's " +
                                       format_value(tc_case) + " m (its thickness x layer_scale) of this run");
  const double settled_porosity = result.number("settled_porosity", Range::half_open(0, 1));
  // a run ends at the first whole step past its target throw (0.0500094 m for 0.05 in the
  // tiny preset; a step's throw is speed x dt x sin(dip), a few mm for a fast fault)
  const double dt = result.number("dt_s", Range::positive());
  const double run_throw = result.number(
      "throw_m", Range::closed(0, config.target_throw_m + 2.0 * config.fault_speed_m_s * dt + 1e-9));
  if (result.has("snapshots") && !result.at("snapshots").is_array())
    result.at("snapshots").fail("is not an array (result.json lists one entry per snapshot)");
  if (!result.has("snapshots") || result.at("snapshots").raw().empty())
    throw InputError(result_path + ": snapshots: the run wrote no snapshot (its snapshot_throws_m is empty), so "
                     "there is no state to measure; run it again with snapshot_throws_m listing the throw");
  const auto snaps = result.array("snapshots", 1);
  std::size_t k = snaps.size() - 1;
  if (o.snapshot >= 0) {
    if (static_cast<std::size_t>(o.snapshot) >= snaps.size())
      throw InputError("--snapshot " + std::to_string(o.snapshot) + ": the run has snapshots 0 to " +
                       std::to_string(snaps.size() - 1) + " (result.json: snapshots)");
    k = static_cast<std::size_t>(o.snapshot);
  }
  const double throw_m = snaps[k].number("throw_m", Range::closed(0, run_throw * (1 + 1e-12)));
  const long long particles = snaps[k].integer("particles", 1, 1LL << 40);
  const fs::path vtp = snapshot_file(dir, k);
  {
    // the file's name carries the throw to 0.1 cm (snapshot-K-throw-XX.Xcm.vtp)
    const std::string name = vtp.filename().string();
    const char* b = name.c_str() + name.find("-throw-") + 7;
    char* e = nullptr;
    const double named_cm = std::strtod(b, &e);
    if (e == b || std::string(e) != "cm.vtp" || !(std::abs(named_cm - 100 * throw_m) <= 0.05 + 1e-6))
      throw InputError(vtp.string() + ": its name does not carry the throw of result.json's snapshots[" +
                       std::to_string(k) + "], " + format_value(100 * throw_m, 4) + " cm: not this run's snapshot");
  }
  sdem::ParticleState state;
  try {
    state = sdem::read_vtp(vtp.string());
  } catch (const std::runtime_error& e) {
    throw InputError(std::string(e.what()));
  }
  if (static_cast<std::size_t>(particles) != state.size())
    throw InputError(vtp.string() + ": " + std::to_string(state.size()) + " particles, but result.json's snapshots[" +
                     std::to_string(k) + "] has " + std::to_string(particles) + ": not this run's snapshot");
  constexpr double kPi = 3.14159265358979323846;
  const double slip = throw_m / std::sin(config.fault_dip_deg * kPi / 180.0);
  {
    // every disc of the case's size distribution inside the box the run can have filled:
    // the box, the hanging wall moved by the slip, the sediment above (generous margins)
    const double w = config.box_width_m, h = std::max(config.box_height_m, settled_height);
    const double x_lo = -w, x_hi = 2 * w + slip, y_lo = -throw_m - h, y_hi = 3 * h;
    for (std::size_t i = 0; i < state.size(); ++i) {
      const bool inside = state.x[i] >= x_lo && state.x[i] <= x_hi && state.y[i] >= y_lo && state.y[i] <= y_hi;
      const bool sized = state.radius[i] >= config.radius_min_m * (1 - 1e-6) &&
                         state.radius[i] <= config.radius_max_m * (1 + 1e-6);
      if (!inside || !sized)
        throw InputError(vtp.string() + ": point " + std::to_string(i) + " at (" + format_value(state.x[i]) + ", " +
                         format_value(state.y[i]) + ") m with radius " + format_value(state.radius[i]) + " m is " +
                         (inside ? "not of the case's radii [" + format_value(config.radius_min_m) + ", " +
                                       format_value(config.radius_max_m) + "] m"
                                 : "outside [" + format_value(x_lo) + ", " + format_value(x_hi) + "] x [" +
                                       format_value(y_lo) + ", " + format_value(y_hi) + "] m, where this run's discs lie") +
                         ": not this run's snapshot, or damaged");
    }
  }
  const sdem::SandboxSnapshotStats stats =
      sdem::measure_sandbox_state(config, state, slip, tc, settled_height, settled_porosity);
  const bool final_state = throw_m == run_throw;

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
      {"measurement", doc.contains("measurement") ? doc["measurement"] : nlohmann::json(nullptr)},
      {"notes", doc.contains("notes") ? doc["notes"] : nlohmann::json::array()}};
  // the run's notes stay with the run; this measurement's coverage note replaces the run's
  // (a full re-measured trace kept "the fault trace reaches only 72 %"; review)
  nlohmann::json notes = nlohmann::json::array();
  for (const auto& n : original["notes"])
    if (!n.is_string() || !is_partial_trace_note(n.get<std::string>())) notes.push_back(n);
  if (const std::string partial = partial_trace_note(stats.smear); !partial.empty()) notes.push_back(partial);
  doc["notes"] = notes;
  // the state's keys are the snapshot's (a non-final one: its throw, particles, statistics)
  doc.update(sdem_smear_json(stats.smear));
  doc["throw_m"] = stats.throw_m;
  doc["particles"] = stats.particles;
  doc["measurement"] = sdem_measurement_options_json(m);
  doc["final"] = sdem_snapshot_json(stats, config);
  doc["remeasured"] = {{"snapshot", k},
                       {"snapshot_file", vtp.filename().string()},
                       {"final_state", final_state},
                       {"run_result", fs::absolute(result_path, ec).lexically_normal().string()},
                       {"run", original}};

  sdem::SandboxResult for_plot;
  for_plot.throw_m = stats.throw_m;
  for_plot.smear = stats.smear;
  AtomicOutput json_out(o.out);
  json_out.write(json_text(doc));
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
  const auto& st = original["smear_status"];
  if (st.is_string() && st.get<std::string>() != "ok")
    std::cout << "\n  the run measured in it: " << st.get<std::string>();
  else if (lf.is_number() && tm.is_number())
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
  // with the options the run recorded, a snapshot of this run measures as the run did (to
  // 1e-9 for snapshots of 9 digits); otherwise say so: the snapshot may be another run's
  // (same particle count), or the measurement changed since the run (helper review)
  if (original["measurement"] == sdem_measurement_options_json(m)) {
    const auto& rs = original["smear_status"];
    const bool same_status = rs.is_string() && rs.get<std::string>() == sdem::to_string(s.status);
    auto close = [](const nlohmann::json& a, double b) {
      return a.is_number() && std::abs(a.get<double>() - b) <= 1e-6 * std::max(std::abs(b), 1e-12);
    };
    if (!same_status || (s.status == sdem::SmearStatus::ok &&
                         !(close(original["fault_trace_length_m"], s.fault_trace_length_m) &&
                           close(original["smear_thickness_mean_m"], s.thickness_mean_m))))
      std::cerr << "smear sdem measure: note: with the options the run recorded, this differs from what the "
                   "run measured in snapshot "
                << k << " (remeasured.run): the snapshot is not this run's, or the measurement itself "
                        "changed since the run\n";
  }
  if (!final_state)
    std::cerr << "smear sdem measure: note: snapshot " << k << " is at a throw of " << format_value(100 * throw_m, 4)
              << " cm, not the run's final " << format_value(100 * run_throw, 4)
              << " cm; the document describes that state (remeasured.final_state false)"
              << (o.snapshot < 0 ? ": the run's snapshot_throws_m stops short of its throw" : "") << "\n";
  if (!o.plot.empty() && !plotted) {
    // an earlier measurement's figure must not pass for this one's (helper review)
    remove_committed_figure(o.plot);
    std::cerr << "smear sdem measure: note: no profile to plot (" << sdem::to_string(s.status) << "), "
              << o.plot << " not written\n";
  }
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
  cmd->add_option("--stations", o->stations, "Stations between the cutoffs (default: the run's, CASE.json measurement.stations)")
      ->check(whole_number_in(1, 1000));
  cmd->add_option("--far-min", o->far_min, "Far-field window start, in Tc (default: the run's measurement.far_min)")
      ->check(number_in(0, 10));
  cmd->add_option("--far-max", o->far_max, "Far-field window end, in Tc (default: the run's measurement.far_max)")
      ->check(number_in(0, 20, true));
  cmd->add_option("--trace-basement-face", o->trace_basement_face,
                  "true or false: continue the trace down the basement face (default: the run's "
                  "measurement.trace_basement_face)")
      ->check(CLI::IsMember({"true", "false"}));
  cmd->add_option("--plot", o->plot, "Smear profile figure of the re-measurement (.png, .svg, .pdf)");
  cmd->callback([o] { measure_command(*o); });
}

CommandRegistration registration{"sdem measure", 42, &add_sdem_measure};

}  // namespace
}  // namespace smear::cli
