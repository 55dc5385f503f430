// `smear calibrate plan|run|fit`: calibration of k in Eq. 5 (Egholm et al., Geology 2008)
// against SDEM batches or a table of measurements (docs/calibration.md, docs/design/SDEM.md §5).
// Parses, validates, calls smear::calibrate, writes; the numerics live in the library.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "figures/figure_library.hpp"
#include "smear/calibrate/batch.hpp"
#include "smear/calibrate/csp.hpp"
#include "smear/calibrate/fit.hpp"
#include "smear/calibrate/process.hpp"
#include "smear/calibrate/sweep.hpp"
#include "smear/analytic/percentile.hpp"
#include "smear/analytic/smear_thickness.hpp"
#include "support/cli_checks.hpp"
#include "support/calibrate_io.hpp"
#include "support/json_input.hpp"
#include "support/predict_extras.hpp"
#include "support/sdem_case.hpp"
#include "data_dirs.hpp"

namespace smear::cli {
namespace {

namespace fs = std::filesystem;
namespace cal = smear::calibrate;
using ojson = nlohmann::ordered_json;

DataDirs data_dirs() { return {kInstalledDataDir, kSourceDataDir}; }

std::string duration_text(double s) {
  std::ostringstream os;
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) os << t / 3600 << "h" << std::setw(2) << std::setfill('0') << (t % 3600) / 60 << "m";
  else if (t >= 60) os << t / 60 << "m" << std::setw(2) << std::setfill('0') << t % 60 << "s";
  else os << t << "s";
  return os.str();
}

/// An output of `option` must not be the input `input` (named `input_option`): writing it
/// would replace what the run reads. Both paths are named.
void refuse_output_over_input(const std::string& option, const std::string& output,
                              const std::string& input_option, const std::string& input) {
  if (!output.empty() && !input.empty() && same_file(output, input))
    throw InputError(option + " " + output + ": is also an input of this run (" + input_option +
                     " " + input + "): choose another path");
}

/// The batch directory that `calibrate plan --out` creates (or fills): not empty, not an
/// existing file, under a directory in which it can be created, and with no file where
/// cases/, runs/ or logs/ go. Found before anything is written.
void require_batch_directory(const std::string& out) {
  if (out.empty()) throw InputError("--out: the batch directory path is empty");
  std::error_code ec;
  const fs::file_status st = fs::status(out, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError("--out " + out + ": exists and is not a directory (a batch is a directory; "
                     "choose a new path)");
  fs::path existing = fs::absolute(out, ec).lexically_normal();
  while (!fs::exists(existing, ec) && existing.has_parent_path() && existing != existing.parent_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing, ec))
    throw InputError("--out " + out + ": " + existing.string() + " is not a directory");
  // A real probe (access() says yes to root everywhere, /proc included).
  const fs::path probe = existing / (".smear-plan-probe-" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr)
    throw InputError("--out " + out + ": cannot create files in " + existing.string() + " (" +
                     std::strerror(errno) + ")");
  std::fclose(f);
  fs::remove(probe, ec);
  for (const char* sub : {"cases", "runs", "logs"}) {
    const fs::path p = fs::path(out) / sub;
    if (fs::exists(p, ec) && !fs::is_directory(p, ec))
      throw InputError("--out " + out + ": " + p.string() + " exists and is not a directory");
  }
}

// ---------------------------------------------------------------- plan
struct PlanOptions {
  std::string sweep, out;
};

void run_plan(const PlanOptions& o) {
  require_batch_directory(o.out);
  const SweepInput sweep = load_sweep_file(o.sweep, data_dirs());
  const cal::SweepPlan plan = cal::plan_sweep(sweep.base, sweep.spec);
  if (!plan.ok()) throw InputError(o.sweep + ": " + plan.error);

  const cal::BatchLayout layout{fs::path(o.out)};
  std::error_code ec;
  if (fs::exists(layout.manifest(), ec))
    throw InputError("--out " + o.out + ": already holds a planned batch (manifest.json); plan "
                     "into a new directory, or run it with `smear calibrate run " + o.out + "`");
  // Every case document is made and checked with the SDEM loader before anything is written.
  std::vector<std::pair<std::string, std::string>> documents;
  for (const auto& c : plan.cases) {
    const ojson doc = make_case_document(sweep, c);
    const std::string text = json_text(doc);
    load_sdem_case(JsonNode::parse(text, "cases/" + c.id + ".json"));
    documents.emplace_back(c.id, text);
  }
  // No file written may be one that is read (a sweep or base case kept inside the batch).
  std::vector<std::string> outputs{layout.manifest().string(), layout.sbatch().string()};
  for (const auto& [id, text] : documents) outputs.push_back(layout.case_file(id).string());
  for (const auto& f : outputs) {
    refuse_output_over_input("--out", f, "SWEEP.json", o.sweep);
    refuse_output_over_input("--out", f, "base case", sweep.base_case_file);
  }
  try {
    fs::create_directories(o.out + "/cases");
    fs::create_directories(o.out + "/runs");
    fs::create_directories(o.out + "/logs");
  } catch (const fs::filesystem_error& e) {
    throw InputError("--out " + o.out + ": cannot create the batch directories: " + e.code().message());
  }

  BatchManifest m;
  m.name = sweep.name;
  m.preset = sweep.preset;
  m.base_case_file = fs::absolute(sweep.base_case_file).lexically_normal().string();
  m.sweep_file = fs::absolute(sweep.sweep_file).lexically_normal().string();
  m.created = utc_now_iso8601();
  m.smear_version = version_string();
  m.base = sweep.base;
  m.cases = plan.cases;
  m.notes = plan.notes;
  const double box_height = sweep.base_case.at("box").at("height_m").get<double>();
  for (auto& n : m.notes)
    if (n.find("upper sand") != std::string::npos)
      n += "; box.height_m stays " + (std::ostringstream() << box_height).str() + " m";

  for (const auto& [id, text] : documents) write_file_atomic(layout.case_file(id).string(), text);
  const std::string exe = cal::self_executable().string();
  write_file_atomic(layout.sbatch().string(), make_sbatch(m, layout, exe, sweep.slurm));
  fs::permissions(layout.sbatch(), fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  write_file_atomic(layout.manifest().string(), json_text(manifest_to_json(m)));

  std::cout << "planned " << plan.cases.size() << " cases of batch \"" << m.name << "\" from "
            << (m.preset.empty() ? m.base_case_file : "preset " + m.preset) << " into " << o.out
            << "\n";
  for (const auto& n : m.notes) std::cout << "note: " << n << "\n";
  std::cout << "run locally:  smear calibrate run " << o.out << " --jobs 2\n"
            << "or on Slurm:  sbatch " << layout.sbatch().string() << "\n";
}

// ---------------------------------------------------------------- run
struct RunOptions {
  std::string batch, shard = "1/1", runner;
  int jobs = 1;
  int threads = 0;
  double timeout_s = 0;
  bool dry_run = false;
};

void write_failure(const cal::BatchLayout& layout, const std::string& id, const cal::CaseOutcome& out,
                   const std::string& log_tail) {
  fs::create_directories(layout.failure_file(id).parent_path());
  ojson j = {{"id", id},
             {"error", out.error},
             {"wall_time_s", out.wall_s},
             {"date", utc_now_iso8601()},
             {"log", layout.log_file(id).string()},
             {"log_tail", log_tail}};
  // the log's tail is the child's bytes, cut at a byte count: invalid UTF-8 (a character cut
  // in two, a runner's binary output) threw in dump() and left no record (option fuzz)
  write_file_atomic(layout.failure_file(id).string(),
                    j.dump(2, ' ', false, ojson::error_handler_t::replace) + "\n");
}

void run_batch(const RunOptions& o) {
  if (o.batch.empty()) throw InputError("batch directory: the path is empty");
  if (!(o.timeout_s >= 0.0 && o.timeout_s <= 1e7))  // CLI11's range check lets NaN through
    throw InputError("--timeout " + format_value(o.timeout_s) + ": must be in [0, 1e7] s (0: no limit)");
  if (!o.runner.empty()) {
    std::error_code ec;
    if (!fs::exists(o.runner, ec))
      throw InputError("--runner " + o.runner + ": no such file");
    if (!fs::is_regular_file(o.runner, ec))
      throw InputError("--runner " + o.runner + ": not a regular file (give an executable program)");
    if (::access(o.runner.c_str(), X_OK) != 0)
      throw InputError("--runner " + o.runner + ": not executable (" + std::strerror(errno) +
                       "; chmod +x it)");
  }
  const cal::BatchLayout layout{fs::path(o.batch)};
  const BatchManifest m = load_manifest(layout);
  std::string err;
  const auto shard = cal::parse_shard(o.shard, &err);
  if (!shard) throw InputError("--shard: " + err);
  const std::vector<std::string> ids = m.ids();
  const auto members = cal::shard_members(ids.size(), *shard);
  const auto todo = cal::missing_cases(layout, ids, members);
  std::cerr << "calibrate run: batch \"" << m.name << "\": " << ids.size() << " cases, shard "
            << shard->index << "/" << shard->count << " has " << members.size() << ", "
            << todo.size() << " without a result\n";
  if (o.dry_run) {
    for (std::size_t i : todo) std::cout << ids[i] << "\n";
    return;
  }
  if (todo.empty()) return;

  std::vector<std::string> runner;
  if (o.runner.empty()) {
    const fs::path exe = cal::self_executable();
    if (exe.empty()) throw std::runtime_error("cannot find the running smear (/proc/self/exe)");
  }
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  // OMP_NUM_THREADS: --threads, else the cores shared out among the jobs (at most 256, the
  // range of sdem run). Without --threads each run gets `--threads 0`, sdem run's own rule:
  // one thread below 20,000 discs, else OMP_NUM_THREADS (review: a tiny case on 2 threads of a
  // shared machine is many times slower than on 1).
  const int threads =
      o.threads > 0 ? o.threads : std::clamp(static_cast<int>(hw) / o.jobs, 1, 256);
  if (o.runner.empty()) {
    runner = {cal::self_executable().string(), "sdem", "run", "--resume", "--threads",
              o.threads > 0 ? std::to_string(threads) : std::string("0")};
  } else {
    runner = {o.runner};
  }
  fs::create_directories(layout.root / "runs");
  fs::create_directories(layout.root / "logs");
  // SIGINT/SIGTERM from here on: forwarded to the running cases (each in a process group of
  // its own), which are waited for; no new case starts; then exit 128 + the signal.
  cal::install_stop_handlers();

  auto run_case = [&](std::size_t i) {
    const std::string& id = ids[i];
    std::vector<std::string> argv = runner;
    argv.insert(argv.end(), {layout.case_file(id).string(), "--out", layout.run_dir(id).string()});
    cal::ProcessOptions po;
    po.log_file = layout.log_file(id);
    po.environment = {{"OMP_NUM_THREADS", std::to_string(threads)}};
    po.timeout_s = o.timeout_s;
    po.own_process_group = true;
    const cal::ProcessResult r = cal::run_process(argv, po);
    cal::CaseOutcome out;
    out.wall_s = r.wall_s;
    std::error_code ec;
    if (r.ok() && fs::is_regular_file(layout.result_file(id), ec)) {
      out.ok = true;
      fs::remove(layout.failure_file(id), ec);
    } else if (r.stop_signal != 0) {
      // Stopped, not failed: no failed/<id>.json; the next `calibrate run` does it again.
      out.error = r.started ? cal::describe(r) : r.error;
    } else {
      out.error = r.ok() ? "exited 0 but wrote no " + layout.result_file(id).string() : cal::describe(r);
      // this attempt's output only: the log keeps the earlier attempts before it
      write_failure(layout, id, out, cal::file_tail(layout.log_file(id), 1500, r.log_offset));
    }
    return out;
  };
  auto progress = [&](const cal::PoolProgress& p) {
    const bool stopped = !p.last.ok && cal::stop_signal() != 0;
    const std::string what = p.last.ok ? " done"
                             : stopped ? " " + p.last.error
                                       : " FAILED (" + p.last.error + ")";
    std::cerr << "calibrate run: [" << p.finished << "/" << p.total << "] " << ids[p.last_index]
              << what << " in " << duration_text(p.last.wall_s);
    if (stopped)
      std::cerr << "; elapsed " << duration_text(p.elapsed_s) << "\n";
    else
      std::cerr << "; " << p.failed << " failed; elapsed " << duration_text(p.elapsed_s)
                << ", about " << duration_text(p.remaining_s) << " left\n";
  };
  const cal::PoolReport report = cal::run_pool(todo, {o.jobs}, run_case, progress,
                                               [] { return cal::stop_signal() != 0; });
  if (const int sig = cal::stop_signal(); sig != 0) {
    std::cerr << "calibrate run: stopped by " << cal::signal_name(sig)
              << ": it was passed on to the running cases and they were waited for; "
              << report.succeeded << " done, " << report.not_started
              << " not started; `smear calibrate run " << o.batch
              << "` does the cases without a result (an interrupted `smear sdem run --resume` "
                 "goes on from its last checkpoint)\n";
    std::cerr.flush();
    std::cout.flush();
    std::exit(128 + sig);
  }
  std::cerr << "calibrate run: " << report.succeeded << " done, " << report.failed << " failed in "
            << duration_text(report.wall_s) << "\n";
  if (report.failed > 0) {
    std::cerr << "calibrate run: failures are recorded in " << (layout.root / "failed").string()
              << "/<id>.json (logs in " << (layout.root / "logs").string()
              << "); running the command again retries only the cases without a result\n";
    std::cerr.flush();
    std::cout.flush();
    std::exit(1);
  }
}

// ---------------------------------------------------------------- fit
struct FitCliOptions {
  std::string batch, out, plot, algorithm = cal::FitOptions{}.algorithm, measured_friction, lf;  // lf "" = model for a batch
  std::vector<std::string> tables, profile_tables;
  std::string write_cases, write_profiles;  // CSV copies of what is fitted ("" = none)
  bool grain_floor = false;
  int bootstrap = cal::FitOptions{}.bootstrap_samples;
  std::uint64_t seed = cal::FitOptions{}.seed;
  std::vector<std::string> notes;
  bool plot_given = false, friction_given = false;  // given on the command line, maybe as ""
  bool write_cases_given = false, write_profiles_given = false;
};

/// Fewest bootstrap resamples for a percentile interval (0: none): with fewer, the 2.5 % tails
/// of a 95 % interval hold a resample or two.
constexpr int kMinBootstrap = 100;

void run_fit(const FitCliOptions& o) {
  if (o.batch.empty() && o.tables.empty())
    throw InputError("nothing to fit: give a batch directory or --table CASES.csv (one or more "
                     "tables)");
  if (!o.batch.empty() && !o.tables.empty())
    throw InputError("give either a batch directory or --table CASES.csv (one or more tables), "
                     "not both");
  // the same cases twice would be counted twice and narrow the interval (found by helper qa)
  auto refuse_repeats = [](const char* option, const std::vector<std::string>& paths) {
    for (std::size_t i = 0; i < paths.size(); ++i) {
      if (paths[i].empty()) throw InputError(std::string(option) + ": the path is empty");
      for (std::size_t j = 0; j < i; ++j)
        if (same_file(paths[i], paths[j]))
          throw InputError(std::string(option) + " " + paths[i] + " is given twice (also as " +
                           paths[j] + ")");
    }
  };
  refuse_repeats("--table", o.tables);
  refuse_repeats("--profiles", o.profile_tables);
  if (!o.profile_tables.empty() && !o.batch.empty())
    throw InputError("--profiles goes with --table: a batch's profiles are read from its results");
  if (o.plot_given && o.plot.empty()) throw InputError("--plot: the output path is empty");
  if (o.write_cases_given && o.write_cases.empty())
    throw InputError("--write-cases: the output path is empty");
  if (o.write_profiles_given && o.write_profiles.empty())
    throw InputError("--write-profiles: the output path is empty");
  if (o.friction_given && o.measured_friction.empty())
    throw InputError("--measured-friction: the path is empty");
  if (o.out.empty()) throw InputError("--out: the output path is empty");
  if (!o.plot.empty()) figures::check_figure_output("--plot", o.plot);
  if (o.bootstrap != 0 && o.bootstrap < kMinBootstrap)
    throw InputError("--bootstrap " + std::to_string(o.bootstrap) + ": give 0 (no interval) or at least " +
                     std::to_string(kMinBootstrap) + " resamples (a 95% percentile interval from fewer "
                     "rests on one or two resamples in each tail)");
  if (o.bootstrap == 0 && !o.plot.empty())
    throw InputError("--plot " + o.plot + ": the figure draws the interval of k, and --bootstrap 0 "
                     "gives none: drop --plot or give --bootstrap >= " + std::to_string(kMinBootstrap));
  // Outputs: two different files, neither of them an input, both writable; all found before
  // anything is read or computed.
  const std::vector<std::pair<std::string, std::string>> outputs = {
      {"--out", o.out}, {"--plot", o.plot}, {"--write-cases", o.write_cases},
      {"--write-profiles", o.write_profiles}};
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[i].second.empty() && !outputs[j].second.empty() &&
          same_file(outputs[i].second, outputs[j].second))
        throw InputError(outputs[j].first + " " + outputs[j].second + " and " + outputs[i].first + " " +
                         outputs[i].second + " are the same file: give different paths");
  std::optional<BatchManifest> manifest;
  std::vector<std::pair<std::string, std::string>> inputs_read;  // (option, path)
  for (const auto& t : o.tables) inputs_read.emplace_back("--table", t);
  for (const auto& t : o.profile_tables) inputs_read.emplace_back("--profiles", t);
  if (!o.measured_friction.empty()) inputs_read.emplace_back("--measured-friction", o.measured_friction);
  if (!o.batch.empty()) {
    const cal::BatchLayout layout{fs::path(o.batch)};
    manifest = load_manifest(layout);
    inputs_read.emplace_back("batch manifest", layout.manifest().string());
    for (const auto& c : manifest->cases)
      inputs_read.emplace_back("result of case " + c.id, layout.result_file(c.id).string());
  }
  for (const auto& [opt, out] : outputs)
    for (const auto& [what, in] : inputs_read)
      if (!out.empty()) refuse_output_over_input(opt, out, what, in);
  for (const auto& [opt, out] : outputs)
    if (!out.empty()) require_writable_output(opt, out);

  cal::FitOptions options;
  options.algorithm = o.algorithm;
  options.bootstrap_samples = o.bootstrap;
  options.seed = o.seed;
  options.grain_floor = o.grain_floor;
  std::string err;
  if (!options.validate(&err)) throw InputError("fit options: " + err);

  // A batch is fitted with the Lf smear predict divides by, (throw + Tc)/sin dip, unless told
  // otherwise: a k fitted on the sandbox's measured Lf and applied by predict over the model
  // Lf was off by 3.3x on the tiny preset (found by helper qa). Tables carry their own Lf.
  const std::string lf = !o.lf.empty() ? o.lf : (o.tables.empty() ? "model" : "measured");
  if (lf == "measured" && o.tables.empty())
    std::cerr << "calibrate fit: note: --lf measured: k is fitted over the sandbox's measured Lf, "
                 "but smear predict divides by (throw + Tc)/sin dip; use this k only with that "
                 "measured Lf\n";
  // --lf picks one of a batch result's two Lf; a table has one, fault_trace_length_m (a
  // --write-cases table's extra fault_trace_length_measured_m column is not read): --lf
  // measured on a table was accepted and changed nothing (new-user review)
  if (!o.lf.empty() && !o.tables.empty())
    throw InputError("--lf " + o.lf + " chooses which Lf of a batch's results is fitted; a --table "
                     "carries its own, fault_trace_length_m, and is fitted with it (put the Lf you "
                     "want in that column)");
  std::vector<cal::SmearCase> cases;
  std::vector<double> measured_lf;
  std::vector<cal::SmearProfile> profiles;
  ojson provenance;
  std::optional<double> base_phic, base_tc, base_phis;
  std::optional<cal::SmearProfile> plot_profile;
  std::vector<double> planned_phic, planned_tc;
  if (!o.tables.empty()) {
    ojson inputs = ojson::array();
    for (const auto& t : o.tables) {
      const auto more = load_cases_csv(t, o.grain_floor);
      cases.insert(cases.end(), more.begin(), more.end());
      inputs.push_back(fs::path(t).lexically_normal().string());  // as given: the shipped files stay relative
    }
    provenance["inputs"] = inputs;
    provenance["source"] = o.tables.size() > 1 ? "tables" : "table";
    // the same id twice fits as two cases: said, since it is most often a table given twice
    // or a row pasted twice (it fitted silently; fuzz review)
    {
      std::map<std::string, int> count;
      for (const auto& c : cases)
        if (!c.id.empty()) ++count[c.id];
      int repeated = 0;
      std::string first;
      for (const auto& [id, n] : count)
        if (n > 1 && repeated++ == 0) first = "\"" + id + "\" (" + std::to_string(n) + " times)";
      if (repeated > 0)
        std::cerr << "smear calibrate fit: warning: " << repeated << " case id" << (repeated > 1 ? "s appear" : " appears")
                  << " more than once, first " << first
                  << ": each row counts as a case of its own (a table given twice?)\n";
    }
    if (!o.profile_tables.empty()) {
      ojson profile_inputs = ojson::array();
      std::map<std::string, std::string> id_file;  // a profile id -> the file it came from
      for (const auto& t : o.profile_tables) {
        const auto more = load_profiles_csv(t);
        for (const auto& p : more)
          if (const auto [it, fresh] = id_file.emplace(p.id, t); !fresh)
            throw InputError(t + ": profile id \"" + p.id + "\" is also in " + it->second +
                             " (two batches of one sweep share their ids: rename one file's ids)");
        profiles.insert(profiles.end(), more.begin(), more.end());
        profile_inputs.push_back(fs::path(t).lexically_normal().string());
      }
      provenance["profile_inputs"] = profile_inputs;
      plot_profile = profiles.front();  // panel D of --plot
    }
  } else {
    const cal::BatchLayout layout{fs::path(o.batch)};
    const BatchManifest& m = *manifest;
    ojson inputs = ojson::array(), missing = ojson::array(), excluded = ojson::array();
    std::vector<double> coverages;  // fault_trace_coverage of the fitted runs that have one
    std::error_code ec;
    for (const auto& c : m.cases) {
      const fs::path rf = layout.result_file(c.id);
      if (!fs::is_regular_file(rf, ec)) {
        missing.push_back(c.id);
        continue;
      }
      LoadedResult r = load_result_file(rf.string(), c.id);
      if (!r.usable) {
        excluded.push_back({{"id", c.id}, {"smear_status", r.status}, {"smear_message", r.message}});
        std::cerr << "calibrate fit: " << c.id << " left out: no smear measured (" << r.status
                  << (r.message.empty() ? "" : ": " + r.message) << ")\n";
        continue;
      }
      if (lf == "model") {
        if (!r.dip_deg || !(r.throw_m > 0))
          throw InputError(rf.string() + ": the model Lf (--lf model" +
                           std::string(o.lf.empty() ? ", the default for a batch" : "") +
                           ") needs \"throw_m\" > 0 and \"input\".\"fault\".\"dip_deg\" in the "
                           "result; give --lf measured to fit its measured Lf instead");
        measured_lf.push_back(r.smear_case.fault_trace_length_m);
        r.smear_case.fault_trace_length_m =
            analytic::fault_trace_length_m(r.throw_m, r.smear_case.clay_thickness_m, *r.dip_deg);
      }
      if (r.trace_coverage) coverages.push_back(*r.trace_coverage);
      cases.push_back(r.smear_case);
      planned_phic.push_back(c.phi_clay_deg);
      planned_tc.push_back(c.clay_thickness_m);
      if (r.profile) {
        if (!plot_profile || (c.phi_clay_deg == m.base.phi_clay_deg &&
                              c.clay_thickness_m == m.base.clay_thickness_m))
          plot_profile = r.profile;
        profiles.push_back(*r.profile);
      }
      inputs.push_back(fs::absolute(rf).lexically_normal().string());
    }
    if (!missing.empty())
      std::cerr << "calibrate fit: " << missing.size() << " of " << m.cases.size()
                << " cases have no result yet and are left out (run `smear calibrate run "
                << o.batch << "`)\n";
    if (cases.empty())
      throw InputError(o.batch + ": no case has a usable result yet (" + std::to_string(missing.size()) +
                       " without a result, " + std::to_string(excluded.size()) +
                       " with no smear measured; run `smear calibrate run " + o.batch + "`)");
    if (!coverages.empty()) {
      // How much of each smear the measurement saw (docs/sdem-cases.md, step 2): a trace
      // that stops short of the hanging-wall cutoff measures T̄cs on the traced part only.
      const auto [lo, hi] = std::minmax_element(coverages.begin(), coverages.end());
      const double min = *lo, max = *hi;
      const auto short_runs = static_cast<std::size_t>(
          std::count_if(coverages.begin(), coverages.end(), [](double v) { return v < 0.9; }));
      provenance["fault_trace_coverage"] = {{"runs", coverages.size()},
                                            {"min", min},
                                            {"median", analytic::percentile(coverages, 0.5)},
                                            {"max", max},
                                            {"runs_below_0.9", short_runs}};
      if (short_runs > 0)
        std::cerr << "calibrate fit: in " << short_runs << " of " << coverages.size()
                  << " runs the fault trace reaches less than 90 % of the height between the "
                     "cutoffs (the lowest fault_trace_coverage: " << format_value(min, 2)
                  << "): their smear_thickness_mean_m is measured on the traced part only; a "
                     "result measured without the basement face "
                     "(measurement.trace_basement_face false, or written before 14 Dec 2026) "
                     "stops where the face begins (docs/sdem-cases.md, smear measurement steps "
                     "1-2)\n";
    }
    provenance["source"] = "batch";
    provenance["batch"] = fs::absolute(o.batch).lexically_normal().string();
    provenance["batch_name"] = m.name;
    provenance["inputs"] = inputs;
    provenance["missing_cases"] = missing;
    provenance["excluded_cases"] = excluded;
    provenance["preset"] = m.preset;
    provenance["base_case_file"] = m.base_case_file;
    provenance["batch_created"] = m.created;
    provenance["batch_smear_version"] = m.smear_version;
    provenance["notes"] = m.notes;
    base_phic = m.base.phi_clay_deg;
    base_tc = m.base.clay_thickness_m;
    base_phis = m.base.phi_sand_deg;
  }
  std::vector<cal::SmearCase> assigned;
  if (!o.measured_friction.empty()) {
    const cal::FrictionMap map = load_friction_map(o.measured_friction);
    std::string why;
    auto mapped = cal::apply_friction_map(cases, map, &why);
    if (!mapped) throw InputError(o.measured_friction + ": " + why);
    assigned = cases;
    cases = std::move(*mapped);
    ojson points = ojson::array();
    for (std::size_t i = 0; i < map.assigned_deg.size(); ++i)
      points.push_back({{"assigned_deg", map.assigned_deg[i]}, {"measured_deg", map.measured_deg[i]}});
    provenance["friction_angles"] = {
        {"used", "biaxially measured angles of the SDEM material settings (docs/design/SDEM.md section 5), "
                 "interpolated linearly from the assigned ones"},
        {"file", fs::absolute(o.measured_friction).lexically_normal().string()},
        {"source", map.source},
        {"points", points}};
    if (base_phis) base_phis = map.measured(*base_phis);
  } else {
    provenance["friction_angles"] =
        "as given in the inputs (result.json phi_clay_deg / phi_sand_deg, or the table columns)";
  }
  provenance["fault_trace_length"] =
      lf == "model"
          ? "model: Lf = (throw + Tc)/sin(dip) from each run's throw, clay thickness and fault dip "
            "(docs/design/MODELS.md, the Lf smear predict uses); the measured Lf is kept per case"
          : o.tables.empty() ? "measured: fault_trace_length_m of each run's result.json"
                             : "as given: the fault_trace_length_m column of each table";
  if (!o.notes.empty()) provenance["user_notes"] = o.notes;
  provenance["date"] = utc_now_iso8601();
  provenance["smear_version"] = version_string();

  if (!o.write_profiles.empty() && profiles.empty())
    throw InputError("--write-profiles " + o.write_profiles + ": the inputs hold no smear profiles "
                     "(give a batch whose results have them, or --profiles): nothing written");
  const cal::FitSummary fit = cal::fit_k(cases, options);
  if (fit.ok()) std::cerr << fit.full_report();  // a failed fit's report is all zeros: its message says it
  if (!fit.ok()) {
    std::string where = o.batch;
    for (const auto& t : o.tables) where += (where.empty() ? "" : ", ") + t;
    if (fit.status == cal::FitStatus::optimizer_failure)
      throw std::runtime_error("fit failed: " + fit.message);
    throw InputError(where + ": cannot fit k: " + std::string(cal::to_string(fit.status)) + ": " +
                     fit.message);
  }
  if (!o.plot.empty() && (!fit.has_interval || !std::isfinite(fit.r2)))
    throw InputError("--plot " + o.plot + ": the figure needs R² and the interval of k, and this fit "
                     "has " + (std::isfinite(fit.r2) ? "no interval" : "no R²") + " (" +
                     (fit.warnings.empty() ? std::string("see above") : fit.warnings.front()) +
                     "): nothing written; fit without --plot");
  std::optional<cal::FitSummary> csp;
  if (!profiles.empty()) {
    csp = cal::fit_csp_constant(profiles, options);
    std::cerr << csp->brief_report() << "\n";
    // asked for with --profiles, c must come out (a batch's profiles are a by-product)
    if (!o.profile_tables.empty() && !csp->ok())
      throw InputError("--profiles: cannot fit c of Eq. 1: " + std::string(cal::to_string(csp->status)) +
                       ": " + csp->message + ": nothing written");
  }
  const ojson doc = calibration_to_json(fit, cases, assigned.empty() ? nullptr : &assigned,
                                         measured_lf.empty() ? nullptr : &measured_lf,
                                         csp ? &*csp : nullptr, options, provenance);
  // calibration.json goes to a temporary first and into place after the figure, so a failure
  // of either leaves neither.
  AtomicOutput json_out(o.out);
  json_out.write(json_text(doc));
  // The CSV copies of what was fitted (--write-cases, --write-profiles): into place with
  // calibration.json, and none of them without it.
  std::vector<std::unique_ptr<AtomicOutput>> tables_out;
  std::vector<std::string> written;
  // where the rows come from, and the user's --note lines
  std::string source = o.batch.empty() ? std::string() : "the batch " + o.batch;
  for (const auto& t : o.tables) source += (source.empty() ? "the table " : ", ") + t;
  for (std::size_t i = 0; i < o.profile_tables.size(); ++i)
    source += (i == 0 ? "; profiles from " : ", ") + o.profile_tables[i];
  std::vector<std::string> origin = {std::string("Written by `smear calibrate fit` (smear ") +
                                     version_string() + ", " + provenance["date"].get<std::string>() +
                                     ") from " + source + "."};
  for (const auto& n : o.notes) origin.push_back(n);
  if (!o.write_cases.empty()) {
    std::vector<std::string> comments = origin;
    if (!measured_lf.empty())
      comments.push_back("fault_trace_length_m is the model Lf = (throw + Tc)/sin(dip) the fit used "
                         "(--lf model); the sandbox's measured Lf is fault_trace_length_measured_m.");
    comments.push_back("grain_diameter_m: mean particle diameter of each run (0 = not known), "
                       "for --grain-floor.");
    if (!assigned.empty())
      comments.push_back("The angles are the assigned ones: fit this table with --measured-friction " +
                         o.measured_friction + " to get the same k.");
    tables_out.push_back(std::make_unique<AtomicOutput>(o.write_cases));
    tables_out.back()->write(cases_to_csv(assigned.empty() ? cases : assigned,
                                          measured_lf.empty() ? nullptr : &measured_lf, comments));
    written.push_back(o.write_cases);
  }
  if (!o.write_profiles.empty()) {
    tables_out.push_back(std::make_unique<AtomicOutput>(o.write_profiles));
    std::vector<std::string> comments = origin;
    comments.push_back("Smear profiles for c of Eq. 1, one station per line: d_over_lf from the "
                       "footwall cutoff, thickness_m of clay across the fault there; "
                       "fault_trace_length_m is the run's measured Lf.");
    comments.push_back("Read back with `smear calibrate fit --table CASES.csv --profiles THIS.csv`.");
    tables_out.back()->write(profiles_to_csv(profiles, comments));
    written.push_back(o.write_profiles);
  }
  if (!o.plot.empty()) {
    figures::CalibrationPlotInput pin;
    pin.cases = cases;
    pin.fit = fit;
    pin.base_phi_clay_deg = base_phic;
    pin.base_clay_thickness_m = base_tc;
    pin.base_phi_sand_deg = base_phis;
    pin.planned_phi_clay_deg = planned_phic;
    pin.planned_clay_thickness_m = planned_tc;
    if (csp && csp->ok()) {
      pin.profile = plot_profile;
      pin.csp_c = csp->k;
    }
    figures::figure_library().calibration_plot(o.plot, pin);
  }
  // The report first: a print that fails (a full disk) fails the run before any file is in
  // place. Then every output together; a failure removes the figure and whatever was renamed.
  std::cout << fit.brief_report() << "\n";
  if (csp && csp->ok()) std::cout << "CSP (Eq. 1): " << csp->brief_report() << "\n";
  std::cout << "wrote " << o.out;
  if (!o.plot.empty()) std::cout << ", " << o.plot;
  for (const auto& w : written) std::cout << ", " << w;
  std::cout << "\n" << std::flush;
  std::vector<AtomicOutput*> files;
  for (auto& t : tables_out) files.push_back(t.get());
  files.push_back(&json_out);
  try {
    if (!std::cout) throw OutputError("standard output: write failed");
    AtomicOutput::commit_all(files);
  } catch (...) {
    if (!o.plot.empty()) remove_committed_figure(o.plot);  // no figure without its calibration.json
    throw;
  }
}

void add_calibrate_command(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "calibrate", "Calibrate k of Eq. 5 against SDEM batches or measured cases (plan, run, fit)");
  cmd->require_subcommand(1);

  auto plan = std::make_shared<PlanOptions>();
  auto* p = cmd->add_subcommand("plan", "Write one SDEM case file per run of a sweep, a manifest "
                                        "and a Slurm array job (BATCH/submit.sbatch)");
  p->add_option("sweep", plan->sweep, "SWEEP.json (docs/calibration.md)")->required();
  p->add_option("--out", plan->out, "batch directory to create")->required();
  p->callback([plan] { run_plan(*plan); });

  auto run = std::make_shared<RunOptions>();
  auto* r = cmd->add_subcommand("run", "Run the cases of a batch that have no result yet, each as "
                                       "`smear sdem run CASE --out BATCH/runs/<id>`");
  r->add_option("batch", run->batch, "batch directory (from `smear calibrate plan`)")->required();
  r->add_option("--jobs,-j", run->jobs, "cases run at the same time (default 1)")->check(whole_number_in(1, 256));
  r->add_option("--shard", run->shard, "run only shard I/N, e.g. 2/4 (1-based: case i is in shard i mod N + 1)")
      ->type_name("I/N");
  r->add_option("--threads", run->threads,
                "--threads and OMP_NUM_THREADS of each run (default: OMP_NUM_THREADS cores / jobs, "
                "and sdem run's own rule, 1 thread below 20,000 discs)")
      ->check(whole_number_in(1, 256));
  r->add_option("--timeout", run->timeout_s, "wall-clock limit per case [s] (default: none)")
      ->check(number_in(0.0, 1e7));
  r->add_option("--runner", run->runner,
                "program run instead of `smear sdem run --resume`, as PROGRAM CASE.json --out DIR");
  r->add_flag("--dry-run", run->dry_run, "list the cases that would run");
  r->callback([run] { run_batch(*run); });

  auto fit = std::make_shared<FitCliOptions>();
  auto* f = cmd->add_subcommand("fit", "Fit k (Eq. 5) by least squares with NLopt, with a "
                                       "bootstrap interval; write calibration.json");
  f->add_option("batch", fit->batch, "batch directory with results");
  f->add_option("--table", fit->tables,
                "CSV with phi_clay_deg, phi_sand_deg, clay_thickness_m, fault_trace_length_m, "
                "smear_thickness_mean_m (and grain_diameter_m for --grain-floor); repeat to fit "
                "several tables together");
  f->add_option("--profiles", fit->profile_tables,
                "with --table: CSV of measured smear profiles (id, clay_thickness_m, "
                "fault_trace_length_m, d_over_lf, thickness_m; one station per line) for c of "
                "Eq. 1 (csp_c); repeatable");
  auto* cases_opt = f->add_option("--write-cases", fit->write_cases,
                "also write the fitted cases as CASES.csv (what --table reads back)");
  auto* profiles_opt = f->add_option("--write-profiles", fit->write_profiles,
                "also write the smear profiles behind csp_c as PROFILES.csv (what --profiles "
                "reads back)");
  f->add_flag("--grain-floor", fit->grain_floor,
              "fit T_cs = k*V/Lf + f*d (d: each run's mean particle diameter) instead of Eq. 5 "
              "through the origin; k is then free of the simulations' grain-size floor");
  f->add_option("--out", fit->out, "calibration.json to write (schema smear-calibration/1, docs/calibration.md; smear predict --calibration reads it)")->required();
  auto* plot_opt = f->add_option("--plot", fit->plot, "Fig. 4-style figure (.png, .svg, .pdf)");
  f->add_option("--bootstrap", fit->bootstrap,
                "bootstrap resamples for k_ci95: 0 (no interval) or 100 to 10000000")
      ->check(whole_number_in(0, 10000000))
      ->capture_default_str();
  f->add_option("--seed", fit->seed, "seed of the bootstrap")
      ->check(kSeed)
      ->type_name("S")
      ->capture_default_str();
  f->add_option("--algorithm", fit->algorithm, "NLopt algorithm (LD_LBFGS, LD_MMA, LN_COBYLA, ...)")
      ->capture_default_str();
  f->add_option("--note", fit->notes, "a line for the provenance (repeatable)");
  f->add_option("--lf", fit->lf,
                "Lf of a batch's SDEM results: \"model\" ((throw + Tc)/sin dip, the Lf smear "
                "predict divides by; the default) or \"measured\" (result.json's traced Lf)")
      ->check(CLI::Validator(
          [](std::string& v) {  // an empty --lf passed as "not given" (commit review)
            return v == "model" || v == "measured" ? std::string()
                                                   : "\"" + v + "\": must be \"measured\" or \"model\"";
          },
          "model|measured"));
  auto* friction_opt = f->add_option("--measured-friction", fit->measured_friction,
                "JSON of biaxially measured friction angles per assigned angle (docs/design/SDEM.md §5); "
                "Eq. 5 then uses the measured angles");
  f->callback([fit, plot_opt, friction_opt, cases_opt, profiles_opt] {
    fit->plot_given = plot_opt->count() > 0;
    fit->friction_given = friction_opt->count() > 0;
    fit->write_cases_given = cases_opt->count() > 0;
    fit->write_profiles_given = profiles_opt->count() > 0;
    run_fit(*fit);
  });
}

CommandRegistration registration{"calibrate", 30, &add_calibrate_command};

}  // namespace
}  // namespace smear::cli
