// `smear sdem run CASE.json --out DIR [--threads N] [--resume]`: the paper's sandbox fault
// experiment (docs/sdem-cases.md). Parses and validates the case, runs
// smear::sdem::run_sandbox, and writes DIR/result.json, PNG snapshots (material, speed,
// mean stress, a fault-zone close-up) and a VTK .vtp file per snapshot. Progress with the
// time left goes to stderr. Checkpoints live in DIR/checkpoint/.
//
// DIR is checked before the run (result.json and profile.png can be created there); a run
// removes temporaries a killed run left (.NAME.tmp-PID of the atomic writers) in DIR and
// DIR/checkpoint, and a run that starts from the beginning removes the previous run's
// result.json, profile.png and snapshot files, so that no earlier result survives a run
// that is then stopped. A checkpoint that cannot be resumed from is bad input (exit 2).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "figures/figure_library.hpp"
#include "support/cli_checks.hpp"
#include "commands/sdem_group.hpp"
#include "smear/sdem/sandbox.hpp"
#include "smear/sdem/vtk_writer.hpp"
#include "support/json_input.hpp"
#include "support/sdem_case.hpp"
#include "support/sdem_result.hpp"
#include "support/temporary_files.hpp"
#include "smear/analytic/mohr_coulomb.hpp"

namespace smear::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kDefaultPictureWidthPt = 900;

/// `word` as one shell word: as it is when it holds only safe characters, else in single
/// quotes (a path with spaces broke the resume command when pasted; review).
std::string shell_word(std::string word) {
  // a relative path that starts with '-' would read as an option, quoted or not
  if (!word.empty() && word[0] == '-') word = "./" + word;
  const bool safe = !word.empty() && std::all_of(word.begin(), word.end(), [](unsigned char ch) {
    return std::isalnum(ch) || std::strchr("_./-+,:=@%", ch) != nullptr;
  });
  if (safe) return word;
  std::string quoted = "'";
  for (const char ch : word) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return quoted + "'";
}

/// The shortest text that reads back as `v` (600.1, not 600.10000000000002).
std::string shortest_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

struct RunOptions {
  std::string case_file, out;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
  bool no_pictures = false;
  double picture_width_pt = kDefaultPictureWidthPt;
};

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s > 3.6e8) return "more than 100000h";  // lround would overflow
  long t = long(std::lround(s));
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

/// "time left 1m05s", "time left at least 1m05s" or "time left not known yet".
std::string time_left_text(const sdem::SandboxProgress& p) {
  switch (p.time_left_kind) {
    case sdem::TimeLeftKind::at_least: return "time left at least " + hms(std::floor(p.time_left_s));
    case sdem::TimeLeftKind::estimate: return "time left " + hms(p.time_left_s);
    case sdem::TimeLeftKind::unknown: break;
  }
  return "time left not known yet";
}

/// The progress line of one report (without the "smear sdem run: " prefix).
std::string progress_text(const sdem::SandboxProgress& p) {
  char line[320];
  if (p.phase == "depositing") {
    std::snprintf(line, sizeof line, "depositing: %zu of %zu discs placed, %s so far", p.deposited,
                  p.particles, hms(p.wall_time_s).c_str());
  } else if (p.phase == "settling") {
    std::snprintf(line, sizeof line,
                  "settling: %.3f s simulated (at least %.3f, at most %.3f s), %zu particles, %.0f steps/s",
                  p.settling_time_s, p.settling_min_time_s, p.settling_max_time_s, p.particles,
                  p.steps_per_s);
  } else {
    std::snprintf(line, sizeof line, "%s: throw %.2f/%.2f cm, %zu particles, %.0f steps/s",
                  p.phase.c_str(), 100 * p.throw_m, 100 * p.target_throw_m, p.particles, p.steps_per_s);
  }
  return std::string(line) + ", " + time_left_text(p);
}

/// A temporary of the atomic writers (and of the output probe), or the VTK writer's
/// "snapshot-….vtp.tmp" left by a run killed while writing a snapshot (helper review).
bool is_writer_temporary(const std::string& name) {
  return (name.starts_with("snapshot-") && name.ends_with(".vtp.tmp")) ||
         AtomicOutput::is_temporary_name(name);
}

/// A snapshot output: snapshot-K-throw-XX.Xcm.vtp or snapshot-K-throw-XX.Xcm-FIELD.png.
bool is_snapshot_output(const std::string& name) {
  const std::string head = "snapshot-";
  if (name.compare(0, head.size(), head) != 0) return false;
  std::size_t k = head.size();
  while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k]))) ++k;
  if (k == head.size() || name.compare(k, 7, "-throw-") != 0) return false;
  auto ends_with = [&](const std::string& tail) {
    return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends_with(".vtp") || ends_with(".png");
}

/// Removes the entries of `dir` (not directories, not recursively) whose name passes `match`.
void remove_files_matching(const fs::path& dir, bool (*match)(const std::string&)) {
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (match(it->path().filename().string()) && !it->is_directory(type_ec)) doomed.push_back(it->path());
  }
  for (const auto& p : doomed) {
    std::error_code rm_ec;
    fs::remove(p, rm_ec);
  }
}

bool is_previous_result(const std::string& name) {
  return name == "result.json" || name == "profile.png" || is_snapshot_output(name);
}

/// Checks before anything runs that the outputs can be written in DIR (exit 2, not a
/// failure after hours of simulation): DIR is (or can be made) a directory in which files
/// can be created, result.json and (with pictures) profile.png are not directories, no
/// snapshot name is taken by a directory, and DIR/checkpoint is a directory if it exists.
void check_output_dir(const RunOptions& o) {
  if (o.out.empty()) throw InputError("--out: empty path; give the output directory");
  // the figure library before the run, not after hours of it (review)
  if (!o.no_pictures) figures::figure_library();
  const fs::path dir(o.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError("--out " + o.out + ": cannot create directory" + (ec ? ": " + ec.message() : ""));
  std::vector<std::string> outputs{"result.json"};
  if (!o.no_pictures) outputs.push_back("profile.png");
  for (const auto& name : outputs)
    if (fs::is_directory(dir / name, ec))
      throw InputError("--out " + o.out + ": " + (dir / name).string() +
                       " is a directory, so the run's " + name +
                       " could not be written; remove it or choose another --out");
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (is_snapshot_output(it->path().filename().string()) && it->is_directory(type_ec))
      throw InputError("--out " + o.out + ": " + it->path().string() +
                       " is a directory, so a snapshot could not be written; remove it or choose another --out");
  }
  const fs::path ckpt = dir / "checkpoint";
  if (o.resume && fs::exists(fs::symlink_status(ckpt, ec)) && !fs::is_directory(ckpt, ec))
    throw InputError("--resume: " + ckpt.string() + " is not a directory, so it holds no checkpoint; "
                     "run again without --resume to start from the beginning");
  // the probe is the writers' own temporary name, so one left by a kill is removed like theirs
  require_creatable_output("--out", (dir / "result.json").string());
}

void run_command(const RunOptions& o) {
  auto loaded = load_sdem_case_file(o.case_file);
  const sdem::SandboxCase& config = loaded.config;
  check_output_dir(o);
  std::error_code ec;
  const fs::path dir(o.out);
  const fs::path ckpt = dir / "checkpoint";
  {
    // The case file must not be one of the files this run writes or removes (found by
    // helper qa: `sdem run OD/result.json --out OD` replaced the case with the result).
    const fs::path case_abs = fs::weakly_canonical(o.case_file, ec);
    const fs::path dir_abs = fs::weakly_canonical(dir, ec);
    const std::string name = case_abs.filename().string();
    const bool output_name = is_previous_result(name) || is_writer_temporary(name);
    const fs::path in_ckpt = case_abs.lexically_relative(dir_abs / "checkpoint");
    const bool inside_ckpt = !in_ckpt.empty() && *in_ckpt.begin() != "..";
    if ((case_abs.parent_path() == dir_abs && output_name) || (inside_ckpt && !o.resume))
      throw InputError(o.case_file + ": the case file is a file this run writes or removes in --out " +
                       o.out + "; copy it elsewhere or choose another --out");
  }
  const std::string case_text = loaded.input.dump();
  const bool have_driver_state = fs::exists(fs::symlink_status(ckpt / "driver.txt", ec));
  if (o.resume) {
    // a regular file only (a FIFO there blocked the resume forever; helper qa)
    if (const auto st = fs::status(ckpt / "case.json", ec); fs::exists(st) && !fs::is_regular_file(st))
      throw InputError("--resume: " + (ckpt / "case.json").string() +
                       " is not a regular file; run again without --resume to start from the beginning");
    std::ifstream f(ckpt / "case.json");
    std::stringstream ss;
    ss << f.rdbuf();
    // the same case written differently (3000.0 for 3000, other spacing) is the same case:
    // compared as JSON values, not as text (commit review); not JSON at all: damaged, not
    // another case's (helper qa)
    const auto saved = nlohmann::json::parse(ss.str(), nullptr, false);
    const bool damaged = saved.is_discarded();
    if (f && (damaged || saved != loaded.input)) {
      std::string where;
      if (!damaged) {
        // name the first place the two cases differ (modeller review: it said only "a
        // different case")
        const auto patch = nlohmann::json::diff(saved, loaded.input);
        if (!patch.empty() && patch.front().contains("path"))
          where = " (they differ at " + patch.front()["path"].get<std::string>() + ")";
      }
      throw InputError("--resume: " + (ckpt / "case.json").string() +
                       (damaged ? " is damaged (not the JSON this command wrote)"
                                : " was written for a different case than " + o.case_file + where) +
                       "; run again without --resume to start from the beginning");
    }
    if (!f && have_driver_state)
      throw InputError("--resume: " + (ckpt / "case.json").string() +
                       " is missing or unreadable, so the checkpoint cannot be checked against " +
                       o.case_file + "; run again without --resume to start from the beginning");
    if (!f || !have_driver_state)
      std::cerr << "smear sdem run: note: no checkpoint in " << ckpt.string()
                << (f ? " (case.json but no driver.txt)" : "") << ", starting from the beginning\n";
    // result.json is written last, and removed when a run starts from the beginning: with the
    // same case and a checkpoint it marks this run as finished (resuming it used to simulate
    // its last checkpoint interval again; found by helper qa).
    if (f && have_driver_state && fs::is_regular_file(dir / "result.json", ec)) {
      std::cerr << "smear sdem run: " << (dir / "result.json").string()
                << " exists: this run is finished, nothing to resume (run without --resume to "
                   "start again)\n";
      return;
    }
    if (f && have_driver_state && !o.quiet)  // the log said nothing of it (modeller review)
      std::cerr << "smear sdem run: resuming from the checkpoint in " << ckpt.string()
                << " (the progress lines give the phase and throw it reached)\n";
  }
  // the case's notes once nothing refuses the run (they came before --out refusals; modeller
  // review)
  for (const auto& n : loaded.notes) std::cerr << "smear sdem run: note: " << n << "\n";
  // leftovers of a killed run: the writers' temporaries (never a finished file)
  remove_files_matching(dir, is_writer_temporary);
  remove_files_matching(ckpt, is_writer_temporary);
  if (!o.resume && fs::exists(ckpt / "driver.txt", ec)) {
    // a finished run has nothing to continue (the note said --resume would; review)
    const bool finished = fs::exists(dir / "result.json", ec);
    std::cerr << "smear sdem run: note: " << dir.string() << " holds an earlier "
              << (finished ? "finished" : "unfinished") << " run; this run starts from the beginning "
              << "and removes its checkpoint and results"
              << (finished ? "" : " (--resume would have continued it)") << "\n";
  }
  if (!o.resume) fs::remove_all(ckpt, ec);
  // a run from the beginning: nothing of an earlier run may look like its result
  if (!(o.resume && have_driver_state)) remove_files_matching(dir, is_previous_result);
  fs::create_directories(ckpt, ec);
  if (ec || !fs::is_directory(ckpt))
    throw InputError("--out " + o.out + ": cannot create " + ckpt.string() + (ec ? ": " + ec.message() : ""));
  write_file_atomic((ckpt / "case.json").string(), case_text);

  sdem::SandboxRunOptions run;
  run.checkpoint_dir = ckpt.string();
  run.resume = o.resume;
  // 0: one thread for a small run, all cores for a large one (sdem::default_threads)
  run.threads = o.threads > 0 ? o.threads : sdem::default_threads(config.target_count);
  const bool tty = isatty(2) != 0;
  static std::atomic<bool> stop_requested{false};  // set by the first stop signal (below)
  sdem::SandboxCallbacks cb;
  if (!o.quiet) {
    cb.progress = [&](const sdem::SandboxProgress& p) {
      // a stop pending (a settling chunk of a large case lasts minutes) is shown (review)
      const std::string line = "smear sdem run: " + progress_text(p) +
                               (stop_requested.load() && p.phase != "done" ? " [stopping at the next control step]" : "");
      std::cerr << (tty ? "\r" : "") << line << (tty ? "\033[K" : "\n") << std::flush;
      if (tty && p.phase == "done") std::cerr << "\n";
    };
  }
  cb.snapshot = [&](const sdem::SandboxSnapshot& s) {
    char stem[64];
    std::snprintf(stem, sizeof stem, "snapshot-%zu-throw-%04.1fcm", s.index, 100 * s.stats.throw_m);
    const fs::path base = dir / stem;
    sdem::write_vtp(*s.state, base.string() + ".vtp");
    if (o.no_pictures) return;
    // A picture that cannot be drawn or written (disk full, a font problem) costs that
    // picture, not the run: the state is in the .vtp and the checkpoint (helper review).
    try {
      using namespace figures;
      SnapshotStyle style;
      style.width_pt = o.picture_width_pt;
      style.layer_count = s.config->layers.size();
      if (const int src = s.config->source_layer(); src >= 0)
        style.source_label = s.config->layers[static_cast<std::size_t>(src)].name + " (source bed)";
      // std::string, not a fixed buffer: a buffer cut a long non-ASCII name mid-character,
      // which Cairo refuses (helper review)
      char throw_cm[48];
      std::snprintf(throw_cm, sizeof throw_cm, ", throw %.1f cm", 100 * s.stats.throw_m);
      const std::string title = s.config->name + throw_cm;
      // one picture of the current style, written beside the snapshot's .vtp
      auto draw = [&](const char* suffix) {
        figure_library().particle_snapshot(*s.state, *s.walls, *s.source_mask, style, base.string() + suffix);
      };
      style.title = std::string(title) + ": material";
      draw("-material.png");
      style.field = SnapshotField::speed;
      style.title = std::string(title) + ": particle speed";
      draw("-speed.png");
      style.field = SnapshotField::mean_stress;
      style.title = std::string(title) + ": mean stress p";
      draw("-stress.png");
      // fault-zone close-up (the paper's Fig. 2C/3 window) around the basement fault's trace
      const auto& c = *s.config;
      const double dip = c.fault_dip_deg * 3.14159265358979323846 / 180.0;
      const double h = c.box_height_m;
      const double xc = c.fault_x_m - 0.5 * h / std::tan(dip) + 0.5 * s.stats.throw_m / std::tan(dip);
      style.window = {xc - 0.45 * h, xc + 0.45 * h, std::max(-s.stats.throw_m, 0.1 * h - s.stats.throw_m), h};
      style.width_pt = 0.78 * o.picture_width_pt;
      // over the close-ups: a trace, and Eq. 3's dip through the middle of each layer it
      // crosses; the label (that layer's measured dip and Eq. 3's) goes under the picture
      auto overlay = [&](const std::vector<sdem::TracePoint>& trace, const std::vector<sdem::LayerFaultDip>& dips) {
        style.trace.clear();
        style.guides.clear();
        for (const auto& p : trace) style.trace.emplace_back(p.x_m, p.y_m);
        for (const auto& fd : dips) {
          if (fd.layer < 0 || static_cast<std::size_t>(fd.layer) >= c.layers.size()) continue;
          if (fd.rows < 3) {  // say so rather than draw nothing (new-user review); no trace: no dips
            if (trace.empty()) continue;
            style.guides.push_back({0, 0, 0, 0,
                                    c.layers[static_cast<std::size_t>(fd.layer)].name +
                                        ": dip not measured (the trace crosses it at " +
                                        std::to_string(fd.rows) + " of the 3 points a dip needs)",
                                    false});
            continue;
          }
          const double eq3 = analytic::failure_plane_angle_deg(c.layers[static_cast<std::size_t>(fd.layer)].friction_angle_deg);
          const double theta = eq3 * 3.14159265358979323846 / 180.0;
          const double ym = 0.5 * (fd.y_top_m + fd.y_base_m);
          const double xm = sdem::trace_x_at(trace, ym);
          char dips[96];
          std::snprintf(dips, sizeof dips, ": dip %.0f\u00b0, Eq. 3: %.1f\u00b0 (dashed)", fd.dip_deg, eq3);
          const std::string label = c.layers[static_cast<std::size_t>(fd.layer)].name + dips;
          style.guides.push_back({xm + (ym - fd.y_base_m) / std::tan(theta), fd.y_base_m,
                                  xm - (fd.y_top_m - ym) / std::tan(theta), fd.y_top_m, label});
        }
      };
      style.field = SnapshotField::speed;
      style.title = std::string(title) + ": fault zone, particle speed";
      overlay(s.stats.active_trace, s.stats.active_fault_dips);  // the plane slipping now
      draw("-zone-speed.png");
      style.field = SnapshotField::material;
      style.title = std::string(title) + ": fault zone";
      overlay(s.stats.smear.trace, s.stats.fault_dips);  // where the offset is
      draw("-zone-material.png");
      style.trace.clear();
      style.guides.clear();
      style.field = SnapshotField::mean_stress;
      style.title = std::string(title) + ": fault zone, mean stress p";
      draw("-zone-stress.png");
    } catch (const std::exception& e) {
      std::cerr << "smear sdem run: warning: snapshot " << s.index << " pictures: " << e.what()
                << " (the run goes on; the snapshot's .vtp is written)\n";
    }
  };

  // A stop signal ends the run at its next control step, after a checkpoint, with the
  // command that goes on; a second signal ends it at once (checkpoints are periodic too).
  // (on a terminal the message first ends the progress line the signal interrupted)
  static const char kStopMessage[] =
      "\nsmear sdem run: stopping at the next control step, after writing a checkpoint (signal "
      "again to stop at once)\n";
  install_graceful_stop(&stop_requested, tty ? kStopMessage : kStopMessage + 1);
  run.stop = &stop_requested;
  if (const std::string ignored = ignored_stop_signals(); !ignored.empty() && !o.quiet) {
    // the advice names a signal that is not ignored (SIGTERM itself may be; review)
    std::string stop_with;
    for (const auto& [name, command] : {std::pair{"SIGTERM", "kill "}, {"SIGINT", "kill -INT "},
                                        {"SIGHUP", "kill -HUP "}})
      if (ignored.find(name) == std::string::npos) {
        stop_with = std::string("stop the run with `") + command + std::to_string(::getpid()) + "` (" + name +
                    ") and go on later with --resume";
        break;
      }
    std::cerr << "smear sdem run: note: " << ignored
              << (ignored.find(',') == std::string::npos ? " is" : " are") << " ignored in this process (as in a "
              << "script's background job or under nohup); "
              << (stop_with.empty() ? "it can be stopped only at once (kill -KILL), losing the time since "
                                      "its last periodic checkpoint"
                                    : stop_with)
              << "\n";
  }
  sdem::SandboxResult result;
  try {
    result = sdem::run_sandbox(config, run, cb);
  } catch (const sdem::SandboxStopped& e) {
    char reached[96] = "";
    if (e.phase == "faulting")
      std::snprintf(reached, sizeof reached, " at a throw of %.2f cm of %.2f cm", 100 * e.throw_m,
                    100 * config.target_throw_m);
    std::cerr << (tty && !o.quiet ? "\n" : "") << "smear sdem run: stopped while " << e.phase
              << reached << "; the checkpoint is in " << ckpt.string()
              << "; go on with: smear sdem run " << shell_word(o.case_file) << " --out " << shell_word(o.out)
              << " --resume" << (o.threads > 0 ? " --threads " + std::to_string(o.threads) : "")
              << (o.no_pictures ? " --no-pictures" : "") << (o.quiet ? " --quiet" : "")
              << (o.picture_width_pt != kDefaultPictureWidthPt && !o.no_pictures
                      ? " --picture-width " + shortest_text(o.picture_width_pt)
                      : "")
              << "\n";
    die_of_signal(graceful_stop_signal());
  } catch (const sdem::SandboxCheckpointError& e) {
    throw InputError(std::string("--resume: ") + e.what() +
                     "; the checkpoint cannot be resumed from: run again without --resume to start "
                     "from the beginning");
  } catch (const std::invalid_argument& e) {
    throw InputError(o.case_file + ": " + e.what());
  }

  // What the run has to say goes to stderr and into result.json's "notes" (a batch read
  // later showed none of it; new-user review): the case's notes, then the run's.
  std::vector<std::string> notes = loaded.notes;
  auto say = [&](const std::string& kind, const std::string& text) {
    std::cerr << "smear sdem run: " << kind << ": " << text << "\n";
    notes.push_back(kind == "note" ? text : kind + ": " + text);
  };
  // The layers are rescaled to the settled height; far from box.height_m the user asked for
  // other thicknesses than the run used, so say it (×1.58 passed silently; helper qa).
  if (std::abs(result.layer_scale - 1.0) > 0.1) {
    double layers_sum = 0;
    for (const auto& l : config.layers) layers_sum += l.thickness_m;
    // the scale is settled height over the layers' sum, which need not be box.height_m
    // (the note named only the box; helper qa)
    std::ostringstream text;
    text << "the packing settled to " << result.settled_height_m << " m (box.height_m "
         << config.box_height_m << " m) and the layers sum to " << layers_sum
         << " m, so every layer was scaled x" << result.layer_scale
         << " (result.json: layer_scale); set particles.target_count, box.height_m or the "
         << "layer thicknesses to match";
    say("note", text.str());
  }
  // Far from quasi-static the fault zone flows like a fluid and the snapshots miss their
  // throws (helper qa: fault.speed_m_s 10 gave I = 9 and snapshots at 2.2 for 2 cm).
  // (The tiny test preset runs at I = 0.045, dense flow, documented; above 0.1 the grains
  // flow collisionally.)
  if (result.inertial_number > 0.1) {
    say("warning", "the fault zone's inertial number is " + format_value(result.inertial_number, 3) +
                       ", far above the quasi-static range (below about 1e-3, where paper and small "
                       "run; docs/sdem-cases.md): the grains flow collisionally and the smear is not "
                       "the quasi-static one; lower fault.speed_m_s");
  }
  // a partial trace is said here too (a note, so also with --quiet), not only in result.json
  const std::string partial_trace = partial_trace_note(result.smear);
  if (!partial_trace.empty()) notes.push_back(partial_trace);
  auto doc = sdem_result_json(result, config, loaded.input);
  doc["notes"] = notes;
  write_file_atomic((dir / "result.json").string(), json_text(doc));
  // the result first: a figure that cannot be drawn costs the figure, not the run (review)
  if (!o.no_pictures && !result.smear.profile.empty()) {
    try {
      figures::figure_library().sandbox_profile_plot(result, (dir / "profile.png").string());
    } catch (const std::exception& e) {
      std::cerr << "smear sdem run: warning: profile.png: " << e.what() << " (result.json is written)\n";
    }
  }
  if (!o.quiet) {
    std::cerr << "smear sdem run: done: throw " << result.throw_m << " m, Lf "
              << result.smear.fault_trace_length_m << " m, mean smear thickness "
              << result.smear.thickness_mean_m << " m, "
              << (result.smear.continuous ? "continuous" : "not continuous") << " ("
              << sdem::to_string(result.smear.status) << "), wall time " << hms(result.wall_time_s)
              << "\n";
  }
  // after the done line, as before
  if (!partial_trace.empty()) std::cerr << "smear sdem run: note: " << partial_trace << "\n";
  // A signal after the last control step: the run finished and its result is written; it
  // says so and then ends by the signal, so that a shell loop over cases stops too (it had
  // promised a checkpoint and exited 0; review).
  if (const int sig = graceful_stop_signal(); sig != 0) {
    std::cerr << "smear sdem run: the stop signal came after the last control step: the run is "
                 "finished and its result written\n";
    std::cerr.flush();
    die_of_signal(sig);
  }
}

void add_sdem_run(CLI::App& root) {
  CLI::App* group = sdem_group(root);
  auto* cmd = group->add_subcommand("run", "Run the paper's sandbox fault experiment (CASE.json)");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("case", o->case_file, "Case file (data/cases/*.json)")->required();
  cmd->add_option("--out", o->out, "Output directory (result.json, PNG, VTP, checkpoint/)")->required();
  cmd->add_option("--threads", o->threads,
                  "OpenMP threads (default 0: 1 thread below 20,000 discs, where a second thread "
                  "gains nothing, else all); results do not depend on it")
      ->check(whole_number_in(0, 256));
  cmd->add_flag("--resume", o->resume,
                "Continue from DIR/checkpoint after an interruption (without it a run starts "
                "from the beginning and removes an earlier run's checkpoint and results in DIR)");
  cmd->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  cmd->add_flag("--no-pictures", o->no_pictures, "Write result.json and .vtp only (no PNG)");
  cmd->add_option("--picture-width", o->picture_width_pt, "Width of the snapshot pictures [pt] (default 900)")
      ->check(number_in(200.0, 4000.0));  // finite too (NaN once meant no pictures, exit 0)
  cmd->footer(
      "Example:\n"
      "  smear sdem run data/cases/tiny.json --out runs/tiny       # seconds (presets: docs/sdem-cases.md)\n"
      "  smear sdem run data/cases/small.json --out runs/small     # minutes; Ctrl-C writes a checkpoint\n"
      "  smear sdem run data/cases/small.json --out runs/small --resume   # goes on from it\n"
      "Exit codes: 0 done, 2 bad input (message names file, JSON path and allowed range),\n"
      "1 internal failure; stopped by a signal: that signal (130 for Ctrl-C in a shell).\n"
      "CASE.json and the outputs: docs/sdem-cases.md.");
  cmd->callback([o] { run_command(*o); });
}

CommandRegistration registration{"sdem run", 41, &add_sdem_run};

}  // namespace
}  // namespace smear::cli
