// `smear sdem settle | biaxial | plot-biaxial`: the SDEM engine from the command line.
// The group itself (sdem_group) is shared with other files that add `sdem` sub-commands.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "figures/figure_library.hpp"
#include "commands/sdem_group.hpp"
#include "smear/sdem/biaxial.hpp"
#include "smear/sdem/checkpoint.hpp"
#include "smear/sdem/packing.hpp"
#include "smear/sdem/vtk_writer.hpp"
#include "support/cli_checks.hpp"
#include "support/json_input.hpp"
#include "support/sdem_config.hpp"

namespace smear::cli {

CLI::App* sdem_group(CLI::App& root) {
  for (CLI::App* sub : root.get_subcommands([](CLI::App* a) { return a->get_name() == "sdem"; }))
    return sub;
  auto* g = root.add_subcommand("sdem", "Stress-based discrete element engine (2D discs)");
  g->require_subcommand(1);
  return g;
}

namespace {

struct SettleArgs {
  std::string config, out;
  std::string from;  ///< a saved state (an earlier settle's state.ckpt) to settle further
  int threads = -1;  ///< --threads; -1 = not given
  double checkpoint_every_s = 30;  ///< --checkpoint-every: wall seconds between saved states
};

void run_settle(const SettleArgs& a) {
  // With --from only the settling block is read: CONFIG.json may hold nothing else.
  SettleConfig c;
  if (a.from.empty()) {
    c = load_settle_config(a.config);
  } else {
    c.settling = load_settling_block(a.config);
  }
  if (a.out.empty()) throw InputError("--out: the output directory is empty");
  // A saved state goes on as it was: its particles, contacts, walls, materials and engine; of
  // CONFIG.json only the settling block applies. It is read before anything is made or
  // written, so a bad file leaves nothing behind, and --from DIR/state.ckpt --out DIR
  // continues in place.
  std::optional<sdem::Simulation> state;  // the --from state now, else the new packing below
  if (!a.from.empty()) {
    try {
      state.emplace(sdem::Simulation::load_checkpoint(a.from));
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError("--from " + a.from + ": " + e.what());
    }
    std::cerr << "sdem settle: " << state->state().size() << " particles from " << a.from
              << " (t = " << state->time() << " s); CONFIG.json's settling block applies, "
                 "its packing, material and engine are the state's\n";
  }
  std::error_code ec;
  // A directory this run makes is removed again if the run is refused before it starts (a
  // settle refused up front used to leave an empty --out behind; helper qa). The path is made
  // one component at a time and only the directories this run created are recorded (guessing
  // them from what existed removed a file or link named through "new/../X"; review); each is
  // removed only while it is still an empty directory.
  struct MadeDirectories {
    std::vector<std::filesystem::path> paths;  // the ones created, outermost first
    bool keep = false;
    ~MadeDirectories() {
      std::error_code e;
      if (keep) return;
      for (auto p = paths.rbegin(); p != paths.rend(); ++p)
        if (std::filesystem::is_directory(std::filesystem::symlink_status(*p, e)))
          std::filesystem::remove(*p, e);  // an empty directory only
    }
  } made;
  {
    std::filesystem::path at;
    for (const auto& part : std::filesystem::path(a.out)) {
      at /= part;
      if (part.empty() || part == "." || part == ".." || part == at.root_path()) continue;
      if (std::filesystem::create_directory(at, ec)) made.paths.push_back(at);
      if (ec) break;
    }
  }
  if (ec || !std::filesystem::is_directory(a.out))
    throw InputError("--out " + a.out + ": cannot create the output directory" +
                     (ec ? ": " + ec.message() : std::string(" (a file is in the way)")));
  // every output checked before the settling run (found by helper qa: OUT/state.vtp being a
  // directory failed after the run, with state.ckpt left behind)
  for (const char* name : {"state.ckpt", "state.vtp", "walls.vtp", "settle.json"}) {
    const std::string path = (std::filesystem::path(a.out) / name).string();
    require_writable_output("--out", path);
    std::error_code eq;
    if (std::filesystem::equivalent(a.config, path, eq))
      throw InputError(a.config + ": the config is also an output of this run (" + path +
                       "); copy it elsewhere or choose another --out");
  }
  if (!state) {
    sdem::ParticleState s = sdem::generate_packing(c.packing);
    std::cerr << "sdem settle: " << s.size() << " particles in a " << c.packing.box_width_m
              << " m wide box\n";
    double top = 0;
    for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.y[i] + s.radius[i]);
    sdem::Material wall = c.material;
    wall.name = "box walls";
    wall.tangential_stiffness_ratio = 0;
    state.emplace(std::move(s), sdem::MaterialTable{c.material, wall},
                  sdem::box_walls(c.packing.box_width_m, 1.5 * top, 1, true), c.engine);
  }
  sdem::Simulation& sim = *state;
  // A packing whose time step makes the settling run absurdly long (radii of 1e-12 m in a
  // 1e-9 m box: 4e18 steps, "4.4e+12 s left", all in range; helper qa) is refused up front.
  constexpr double kMaxSettleSteps = 1e10;
  if (const double steps = c.settling.max_time_s / sim.dt(); !(steps <= kMaxSettleSteps))
    throw InputError(a.config + ": settling.max_time_s " + format_value(c.settling.max_time_s) +
                     " s at the time step " + format_value(sim.dt()) + " s (from the smallest disc's mass "
                     "and the stiffness) is " + format_value(steps, 3) +
                     " steps, more than 1e10: use larger particles.radius_min_m, a smaller "
                     "max_time_s or a larger engine.time_step_s");
  made.keep = true;  // the run starts: its directory stays, whatever follows
  // --threads, else the config's engine.threads when it names a count, else one thread for a
  // small packing and all cores for a large one (a --from state too: the thread count it
  // was made with does not change its results).
  if (a.threads > 0)
    sim.set_threads(a.threads);
  else if (a.threads == 0 || !a.from.empty() || c.engine.threads == 0)
    sim.set_threads(sdem::default_threads(sim.state().size()));
  const auto t0 = std::chrono::steady_clock::now();
  // One settling run; its check intervals are stepped here so that a progress line can be
  // printed at most every 2 s of wall time (it was printed every 0.1 s of simulated time:
  // every 11 s at 4,000 discs; found by helper qa). The run is the same either way.
  const double t_sim0 = sim.time();
  double last_report_s = 0;
  auto report = [&](bool force) {
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!force && wall_s - last_report_s < 2.0) return;
    last_report_s = wall_s;
    const double done = sim.time() - t_sim0;
    // this run's settling time (the cap counts from its start; --from starts at the state's t)
    // the cap is checked every check interval, so the last one may run past it (helper qa:
    // "t = 0.06 s of at most 0.05 s")
    if (done < c.settling.max_time_s)
      std::cerr << "  t = " << done << " s of at most " << c.settling.max_time_s
                << " s, KE = " << sim.kinetic_energy() << " J/m, " << wall_s << " s wall, at most "
                << (done > 0 ? std::max(0.0, wall_s / done * (c.settling.max_time_s - done)) : 0.0)
                << " s left\n";
    else
      std::cerr << "  t = " << done << " s (max_time_s " << c.settling.max_time_s
                << " s, reached within the last check interval), KE = " << sim.kinetic_energy()
                << " J/m, " << wall_s << " s wall\n";
  };
  // A long settle saves its state every --checkpoint-every seconds of wall time, so that a
  // stopped one can go on with --from (helper qa: a stopped settle left an empty directory).
  // The first save removes an earlier settle.json, which would no longer describe state.ckpt.
  const std::string state_file = (std::filesystem::path(a.out) / "state.ckpt").string();
  double last_save_s = 0;
  bool saved = false;
  auto save_now_and_then = [&] {
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall_s - last_save_s < a.checkpoint_every_s) return;
    last_save_s = wall_s;
    if (!saved) {
      std::error_code ec;
      std::filesystem::remove(std::filesystem::path(a.out) / "settle.json", ec);
      std::cerr << "sdem settle: saving the state to " << state_file << " every "
                << a.checkpoint_every_s << " s; if stopped, go on with: smear sdem settle "
                << a.config << " --from " << state_file << " --out " << a.out << "\n";
      saved = true;
    }
    sim.save_checkpoint(state_file);
  };
  sdem::SettleSummary sum = sdem::settle(sim, c.settling, [&](std::uint64_t n) {
    // In slices, so that a check interval of millions of steps (kn = 1e13: dt 3e-9 s) still
    // shows progress every 2 s (it showed nothing for minutes; helper qa). The same steps.
    while (n > 0) {
      const std::uint64_t slice = std::min<std::uint64_t>(n, 2000);
      sim.step(slice);
      n -= slice;
      report(false);
      save_now_and_then();
    }
  });
  report(true);
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "sdem settle: " << sum.one_line() << "\n";
  const std::string dir = a.out;
  // settle.json is written last and says which state it describes: remove an earlier one
  // first, so a settle stopped while writing never leaves a new state.ckpt beside an old
  // settle.json that seems to describe it (helper qa)
  {
    std::error_code ec;
    std::filesystem::remove(dir + "/settle.json", ec);
  }
  sim.save_checkpoint(dir + "/state.ckpt");
  sdem::write_vtp(sim.state(), dir + "/state.vtp");
  sdem::write_walls_vtp(sim.walls(), dir + "/walls.vtp");
  nlohmann::json j;
  j["schema"] = "smear-sdem-settle/1";
  j["settled"] = sum.settled;
  j["particles"] = sim.state().size();
  j["porosity"] = sum.porosity;
  j["surface_height_m"] = sum.surface_height_m;
  j["kinetic_energy_j_per_m"] = sum.kinetic_energy_j;
  j["time_s"] = sim.time();          // the state's simulated time (with --from: all runs)
  j["steps"] = sim.step_count();
  j["settle_time_s"] = sum.time_s;   // this run's settling
  j["settle_steps"] = sum.steps;
  j["dt_s"] = sim.dt();
  j["density_scaling"] = sim.options().density_scaling;
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["state"] = "state.ckpt";
  if (!a.from.empty()) j["from"] = a.from;
  j["input"] = nlohmann::json::parse(JsonNode::load_file(a.config).raw().dump());
  if (!a.from.empty()) j["input_used"] = "settling only: packing, material and engine are the state's (--from)";
  write_file_atomic(dir + "/settle.json", json_text(j));
  if (!sum.settled) std::cerr << "sdem settle: warning: not static within max_time_s\n";
}

/// The finished tests of a biaxial run over several sigma3, kept beside R.json in OUT.partial/
/// so that a stopped run goes on with --resume. Only a directory smear made (it holds the
/// marker file) is ever cleared; one it did not make is left alone and nothing is kept.
/// Each test's file is named by a hash of its key (what decided the result: the build, φ, c,
/// σ3 and the settings), so reordered or added σ3 still find theirs. Keeping is best effort:
/// a file that cannot be written is a note, not a failed run.
class KeptTests {
 public:
  KeptTests(const std::string& out, std::size_t tests, bool resume)
      : dir_(out + ".partial"), resume_(resume) {
    namespace fs = std::filesystem;
    if (tests < 2) return;  // one test: nothing to resume
    std::error_code ec;
    // nothing beside a device, FIFO or descriptor (/dev/stdout); a link to a file is a file
    const fs::file_status st = fs::status(out, ec);
    const bool special = names_a_descriptor(out) || (fs::exists(st) && !fs::is_regular_file(st));
    build_ = build_identity();
    if (special || build_.empty()) {
      std::cerr << "sdem biaxial: note: finished tests are not kept ("
                << (special ? "--out is not a file" : "this binary cannot be identified")
                << "), so --resume would have nothing to take\n";
      return;
    }
    if (fs::exists(fs::symlink_status(dir_, ec)) && !ours()) {
      std::cerr << "sdem biaxial: note: " << dir_.string() << " exists and was not made by smear: "
                << "finished tests are not kept (move it to keep them)\n";
      return;
    }
    on_ = true;
    if (resume_) {  // what a stopped run left, to say afterwards which of it went unused
      for (const auto& e : fs::directory_iterator(dir_, ec))
        if (is_test_file(e.path())) found_.push_back(e.path().filename().string());
    } else {
      clear();
      std::cerr << "sdem biaxial: each finished test is kept in " << dir_.string()
                << "; if stopped, run the same command with --resume\n";
    }
  }
  /// What identifies the build in a key ("" if unknown: then nothing is kept).
  const std::string& build() const { return build_; }
  std::optional<sdem::BiaxialResult> find(const nlohmann::json& key) {
    if (!on_ || !resume_) return std::nullopt;
    const std::filesystem::path file = file_of(key);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
    try {
      std::ifstream in(file);
      const auto j = nlohmann::json::parse(in);
      if (j.at("key") == key) {
        used_.push_back(file.filename().string());
        return biaxial_run_from_state(j.at("result"));
      }
    } catch (const std::exception& e) {
      std::cerr << "sdem biaxial: note: " << file.string() << " cannot be read (" << e.what()
                << "): this test runs again\n";
    }
    return std::nullopt;
  }
  /// After a resumed run: says how many kept tests matched none of its tests.
  void note_unused() const {
    if (!on_ || !resume_) return;
    std::size_t unused = 0;
    for (const auto& name : found_)
      if (std::find(used_.begin(), used_.end(), name) == used_.end()) ++unused;
    if (unused > 0)
      std::cerr << "sdem biaxial: note: " << unused << " kept test(s) in " << dir_.string()
                << " were made by another build or with other settings, and their tests ran again\n";
  }
  void keep(const nlohmann::json& key, const sdem::BiaxialResult& r) {
    if (!on_) return;
    namespace fs = std::filesystem;
    try {
      std::error_code ec;
      fs::create_directories(dir_, ec);
      if (!fs::is_regular_file(dir_ / kMarker, ec))
        write_file_atomic((dir_ / kMarker).string(), "made by smear sdem biaxial: finished tests of a run, for --resume\n");
      write_file_atomic(file_of(key).string(),
                        json_text(nlohmann::json({{"key", key}, {"result", biaxial_run_state(r)}}), -1));
    } catch (const std::exception& e) {
      std::cerr << "sdem biaxial: note: cannot keep the finished test in " << dir_.string() << " ("
                << e.what() << "): the run goes on, but --resume will not find it\n";
      on_ = false;
    }
  }
  /// Removes what smear wrote there (kept tests, their temporaries, then the marker) and the
  /// directory once it is empty; anything else in it stays, and so does the marker.
  void clear() const {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!ours()) return;
    bool others = false;  // files smear did not write there
    for (const auto& e : fs::directory_iterator(dir_, ec)) {
      const std::string name = e.path().filename().string();
      if (is_test_file(e.path()) || AtomicOutput::is_temporary_name(name))
        fs::remove(e.path(), ec);
      else if (name != kMarker)
        others = true;
    }
    if (others) return;
    fs::remove(dir_ / kMarker, ec);
    fs::remove(dir_, ec);
  }

 private:
  static constexpr const char* kMarker = ".smear-biaxial-tests";
  /// The running binary's size and modification time (through /proc/self/exe, which still
  /// resolves when the file was replaced meanwhile): a kept test from another build runs
  /// again, since the version number does not change with the engine (review).
  static std::string build_identity() {
    namespace fs = std::filesystem;
    std::error_code ec1, ec2;
    const auto size = fs::file_size("/proc/self/exe", ec1);
    const auto when = fs::last_write_time("/proc/self/exe", ec2);
    if (ec1 || ec2) return {};
    return std::string(version_string()) + "/" + std::to_string(size) + "/" +
           std::to_string(when.time_since_epoch().count());
  }
  static bool is_test_file(const std::filesystem::path& p) {
    return p.filename().string().rfind("test-", 0) == 0 && p.extension() == ".json";
  }
  /// smear's directory: it holds the marker, or nothing at all (a run stopped between
  /// making it and writing the marker)
  bool ours() const {
    std::error_code ec;
    if (!std::filesystem::is_directory(std::filesystem::symlink_status(dir_, ec))) return false;
    return std::filesystem::is_regular_file(dir_ / kMarker, ec) || std::filesystem::is_empty(dir_, ec);
  }
  std::filesystem::path file_of(const nlohmann::json& key) const {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(std::hash<std::string>{}(key.dump())));
    return dir_ / (std::string("test-") + hex + ".json");
  }
  std::filesystem::path dir_;
  bool resume_ = false;
  bool on_ = false;
  std::string build_;
  std::vector<std::string> found_;  // kept files there when a resumed run started
  std::vector<std::string> used_;   // those of them it took
};

struct BiaxialArgs {
  double phi = 25, cohesion = 0;
  std::vector<double> confining;
  std::size_t particles = 0;
  int threads = 0;
  std::uint64_t seed = 1;
  double inertial_number = 0;
  double strain = 0;
  bool no_regulation = false;
  int smoothing = -1, correction = -1, interval = -1;
  double segment_diameters = std::numeric_limits<double>::quiet_NaN();  // NaN: default
  bool rotations = false;
  double rolling = 0, contact_friction = 0;
  double damping = -1;  // < 0: default
  double band_start = -1, band_window = 0;  // < 0: default
  std::string band_figure;
  std::string out;
  bool resume = false;  ///< --resume: reuse the finished tests kept in OUT.partial/
};

void run_biaxial_cmd(const BiaxialArgs& a) {
  sdem::BiaxialOptions o;
  o.friction_angle_deg = a.phi;
  o.cohesion_pa = a.cohesion;
  if (a.particles) o.particles = a.particles;
  o.threads = a.threads;
  o.seed = a.seed;
  if (a.inertial_number > 0) o.inertial_number = a.inertial_number;
  if (a.strain > 0) o.final_axial_strain = a.strain;
  if (a.no_regulation) o.engine.regulation = false;
  if (a.smoothing >= 0) o.engine.regulation_smoothing_passes = a.smoothing;
  if (a.correction >= 0) o.engine.regulation_correction_passes = a.correction;
  if (a.interval >= 0) o.engine.regulation_interval = a.interval;
  if (!std::isnan(a.segment_diameters)) o.lateral_segment_diameters = a.segment_diameters;
  o.engine.rotations = a.rotations;
  o.engine.rolling_resistance = a.rolling;
  o.engine.contact_friction = a.contact_friction;
  if (a.damping >= 0) o.engine.damping_coefficient = a.damping;
  // The flags' own names in the messages (the library's say band_start_strain etc.).
  const auto strain_text = [&] {
    return format_value(o.final_axial_strain, 12) + (a.strain > 0 ? "" : " (the default)");
  };
  if (a.band_start >= 0 && !(a.band_start < o.final_axial_strain))
    throw InputError("--band-start " + format_value(a.band_start, 12) +
                     ": must be below the final axial strain, --strain " + strain_text());
  if (a.band_window > o.final_axial_strain)
    throw InputError("--band-window " + format_value(a.band_window, 12) +
                     ": must be at most the final axial strain, --strain " + strain_text());
  if (!std::isnan(a.segment_diameters) &&
      !(a.segment_diameters == 0 || (a.segment_diameters >= 2.5 && a.segment_diameters <= 1e6)))
    throw InputError("--lateral-segment-diameters " + format_value(a.segment_diameters, 12) +
                     ": must be 0 (one rigid wall per side) or in [2.5, 1e6] (a disc touches at "
                     "most two segments)");
  if (a.band_start >= 0) {
    o.band_start_strain = a.band_start;
  } else if (o.final_axial_strain <= o.band_start_strain) {
    // a short test (--strain at or below the default window start) keeps the default's
    // proportion: the window starts at 1/6 of the final strain (2 % of 12 %)
    o.band_start_strain = o.final_axial_strain / 6;
  }
  o.band_window_strain = a.band_window;
  std::vector<double> conf = a.confining.empty() ? std::vector<double>{10e3} : a.confining;
  // The envelope q = p sin φ + c cos φ through peaks of one σ3 is undetermined (its p are
  // all equal; the fit divided by zero).
  if (conf.size() > 1 && std::all_of(conf.begin(), conf.end(), [&](double v) { return v == conf[0]; }))
    throw InputError("--confining " + format_value(conf[0], 12) + " given " +
                     std::to_string(conf.size()) +
                     " times: the envelope fit needs at least two different confining stresses");
  try {
    for (double s3 : conf) {
      o.confining_pa = s3;
      o.validate();
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("smear sdem biaxial: ") + e.what());
  }
  // check the output locations before the long run
  require_writable_output("--out", a.out);
  if (!a.band_figure.empty()) {
    figures::check_figure_output("--band-figure", a.band_figure);
    require_writable_output("--band-figure", a.band_figure);
    if (same_file(a.band_figure, a.out))  // "./f.png" and "f.png" too (helper qa)
      throw InputError("--band-figure " + a.band_figure + " is the same file as --out " + a.out);
  }
  // Settings the validation did not cover read φ far off (helper qa: --smoothing-passes 0
  // gave 13.3° and --regulation-interval 100 gave 33.1° for 25°): say so before the run.
  if (o.engine.regulation && (o.engine.regulation_smoothing_passes != 4 ||
                              o.engine.regulation_correction_passes != 1 || o.engine.regulation_interval > 2))
    std::cerr << "smear sdem biaxial: note: the friction-angle bar (docs/validation-sdem.md) was "
                 "met with 4 smoothing passes, 1 correction pass and a regulation interval of 1 or "
                 "2; with "
              << o.engine.regulation_smoothing_passes << ", " << o.engine.regulation_correction_passes
              << " and " << o.engine.regulation_interval
              << " the assembly need not show the assigned angle\n";
  // --no-regulation still printed "phi 30.0" and the expected band angle as if φ applied
  // (helper qa): the contacts alone set the strength then.
  if (!o.engine.regulation)
    std::cerr << "smear sdem biaxial: note: --no-regulation: the assigned --phi and --cohesion "
                 "are not applied; the grain contacts alone set the strength ("
              << (o.engine.contact_friction > 0 ? "Coulomb friction --contact-friction " + format_value(o.engine.contact_friction, 3)
                                                : std::string("no friction limit: with locked rotations far above any assigned phi"))
              << "), and R.json's *_assigned_deg and shear_band_expected_deg still name the "
                 "assigned values\n";
  if (o.inertial_number < 1e-4)
    std::cerr << "smear sdem biaxial: note: --inertial-number " << o.inertial_number
              << " compresses " << format_value(1e-3 / o.inertial_number, 3)
              << " times slower than the default 1e-3 (about 7 s at 1,200 discs): expect about "
              << format_value(7.0 * 1e-3 / o.inertial_number * static_cast<double>(o.particles) / 1200.0, 2)
              << " s per confining stress; progress comes with each 0.25 % of strain\n";
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<sdem::BiaxialResult> runs;
  // Each finished test is kept in OUT.partial/ (with what decided it), so that a stopped
  // run of several sigma3 goes on with --resume (helper qa: a stopped run lost every test).
  KeptTests kept(a.out, conf.size(), a.resume);
  std::size_t taken = 0;
  // a test's summary, warnings and notes on stderr ("(kept) " for one taken from a stopped run)
  auto print_run = [](const sdem::BiaxialResult& r, const char* kept_mark) {
    std::cerr << "sdem biaxial: " << kept_mark << r.summary << "\n";
    for (const auto& w : r.warnings) std::cerr << "sdem biaxial: " << kept_mark << "warning: " << w << "\n";
    for (const auto& w : r.notes) std::cerr << "sdem biaxial: " << kept_mark << "note: " << w << "\n";
  };
  for (std::size_t k = 0; k < conf.size(); ++k) {
    o.confining_pa = conf[k];
    nlohmann::json settings = biaxial_settings_json(o);
    settings.erase("threads");  // the result does not depend on it: a resume may use others
    const nlohmann::json key = {{"format", 1}, {"smear_build", kept.build()},
                                {"friction_angle_deg", o.friction_angle_deg},
                                {"cohesion_pa", o.cohesion_pa}, {"confining_pa", o.confining_pa},
                                {"settings", settings}};
    if (auto found = kept.find(key)) {
      runs.push_back(std::move(*found));
      ++taken;
      print_run(runs.back(), "(kept) ");
      continue;
    }
    const auto tr = std::chrono::steady_clock::now();
    double last_report = 0;
    // The rate is that of the compression alone (the callback starts with it; the
    // consolidation before it made the first estimates about twice too long).
    double shear_start = -1, shear_start_eps = 0;
    auto progress = [&](const sdem::BiaxialProgressReport& r) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - tr).count();
      if (r.phase == sdem::BiaxialProgressReport::Phase::consolidation) {
        // its length is not known in advance: an upper bound from the block cap
        if (el - last_report < 5.0) return;
        last_report = el;
        const double per_block = el / r.consolidation_blocks;
        char line[240];
        std::snprintf(line, sizeof line,
                      "  sigma3 = %.0f Pa: consolidating the specimen (block %d, at most %d; wall "
                      "stresses %.2f and %.2f of sigma3), at most %.0f s more before the compression\n",
                      conf[k], r.consolidation_blocks, r.consolidation_blocks_max,
                      r.lateral_stress_ratio, r.axial_stress_ratio,
                      per_block * (r.consolidation_blocks_max - r.consolidation_blocks));
        std::cerr << line;
        return;
      }
      const double eps = r.axial_strain, final_eps = r.final_axial_strain;
      if (shear_start < 0) {
        shear_start = el;
        shear_start_eps = eps;
      }
      if (el - last_report < 5.0) return;
      last_report = el;
      const double rate = (eps - shear_start_eps) / std::max(el - shear_start, 1e-9);
      char line[200];
      if (rate > 0) {
        std::snprintf(line, sizeof line, "  sigma3 = %.0f Pa: axial strain %.1f %% of %.1f %%, about %.0f s left for this test\n",
                      conf[k], 100.0 * eps, 100.0 * final_eps, std::max(0.0, (final_eps - eps) / rate));
      } else {
        // the first record of the compression: no rate yet ("about 0 s left" was printed)
        std::snprintf(line, sizeof line, "  sigma3 = %.0f Pa: axial strain %.1f %% of %.1f %%, time left known at the next record\n",
                      conf[k], 100.0 * eps, 100.0 * final_eps);
      }
      std::cerr << line;
    };
    runs.push_back(sdem::run_biaxial(o, progress));
    kept.keep(key, runs.back());
    print_run(runs.back(), "");
  }
  std::unique_ptr<sdem::EnvelopeFit> env;
  if (runs.size() >= 2) {
    std::vector<double> p, q;
    for (const auto& r : runs) {
      p.push_back(r.peak_p_pa);
      q.push_back(r.peak_q_pa);
    }
    env = std::make_unique<sdem::EnvelopeFit>(sdem::fit_mohr_coulomb_envelope(p, q));
    // fixed decimals: "c = 1.85152e-12 Pa" meant 0 (helper qa)
    char line[160];
    if (runs.size() > 2)
      std::snprintf(line, sizeof line, "sdem biaxial: envelope phi = %.2f deg, c = %.0f Pa (r2 %.4f)\n",
                    env->friction_angle_deg, env->cohesion_pa, env->r2);
    else
      std::snprintf(line, sizeof line, "sdem biaxial: envelope phi = %.2f deg, c = %.0f Pa (two points)\n",
                    env->friction_angle_deg, env->cohesion_pa);
    std::cerr << line;
    for (const auto& w : envelope_warnings(runs)) std::cerr << "sdem biaxial: warning: " << w << "\n";
    for (const auto& w : biaxial_summary_notes(runs)) std::cerr << "sdem biaxial: note: " << w << "\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  kept.note_unused();
  write_file_atomic(a.out, biaxial_result_json(o, runs, env.get(), wall, taken));
  kept.clear();  // R.json holds them now
  if (!a.band_figure.empty()) figures::figure_library().biaxial_band_plot(a.band_figure, o, runs);
}

struct PlotArgs {
  std::vector<std::string> inputs;
  std::string out;
};

void run_plot(const PlotArgs& a) {
  figures::check_figure_output("--out", a.out);
  require_writable_output("--out", a.out);
  std::vector<BiaxialCurves> all;
  for (const auto& f : a.inputs) {
    if (same_file(f, a.out))
      throw InputError("--out " + a.out + " is also an input of this run");
    all.push_back(load_biaxial_curves(f));
  }
  figures::figure_library().biaxial_curves_plot(a.out, all);
}

void add_sdem_commands(CLI::App& root) {
  CLI::App* g = sdem_group(root);

  auto settle_args = std::make_shared<SettleArgs>();
  auto* settle = g->add_subcommand("settle", "Generate a polydisperse packing and settle it under gravity");
  settle->add_option("config", settle_args->config, "CONFIG.json (box, particles, material, settling, engine)")
      ->required();
  settle->add_option("--out", settle_args->out, "output directory (state.ckpt, state.vtp, walls.vtp, settle.json)")
      ->required();
  settle->add_option("--from", settle_args->from,
                     "start from this saved state (an earlier settle's state.ckpt) and settle it "
                     "further; CONFIG.json then gives only the settling block")
      ->check(CLI::ExistingFile)
      ->type_name("STATE.ckpt");
  settle->add_option("--checkpoint-every", settle_args->checkpoint_every_s,
                     "save the state to OUT/state.ckpt every this many seconds of wall time, so "
                     "that a stopped settle can go on with --from")
      ->check(number_in(0.01, 1e6))
      ->capture_default_str();
  settle->add_option("--threads", settle_args->threads,
                     "OpenMP threads (default: engine.threads of CONFIG.json, else 1 thread below "
                     "20,000 discs, where a second thread gains nothing, else all; 0 = that rule); "
                     "results do not depend on it")
      ->check(whole_number_in(0, 256));
  settle->footer(
      "Example:\n"
      "  smear sdem settle data/examples/sdem_settle.json --out packing/\n"
      "  smear sdem settle data/examples/sdem_settle.json --from packing/state.ckpt --out packing/  # settle on\n"
      "Exit codes: 0 done, 2 bad input, 1 internal failure. CONFIG.json: docs/sdem.md.");
  settle->callback([settle_args] { run_settle(*settle_args); });

  auto b = std::make_shared<BiaxialArgs>();
  auto* bx = g->add_subcommand("biaxial", "Biaxial compression test: the measured friction angle and cohesion");
  bx->add_option("--phi", b->phi, "assigned friction angle [deg] (default 25)")
      ->check(number_in(0.0, 60.0));
  bx->add_option("--cohesion", b->cohesion, "assigned cohesion [Pa] (default 0)")
      ->check(number_in(0.0, 1e9));
  bx->add_option("--confining", b->confining, "confining stress sigma3 [Pa]; repeat for an envelope fit (default 10000)")
      ->check(number_in(1.0, 1e9));
  bx->add_option("--particles", b->particles, "number of discs (default 1200)")->check(whole_number_in(100, 1000000));
  bx->add_option("--threads", b->threads, "OpenMP threads (default 0: 1 thread below 20,000 discs, where a second thread gains nothing, else all; results do not depend on it)")->check(whole_number_in(0, 256));
  bx->add_option("--seed", b->seed, "specimen seed (default 1)")->check(kSeed)->type_name("S");
  bx->add_option("--inertial-number", b->inertial_number, "sets the strain rate (default 1e-3)")
      ->check(number_in(1e-6, 0.1));
  bx->add_option("--strain", b->strain, "final axial strain (default 0.12)")
      ->check(number_in(0.01, 0.4));
  bx->add_flag("--no-regulation", b->no_regulation, "switch the Mohr-Coulomb regulation off (for comparison)");
  bx->add_option("--smoothing-passes", b->smoothing, "stress smoothing passes of the regulation (default 4)")->check(whole_number_in(0, sdem::SimulationOptions::kMaxSmoothingPasses));
  bx->add_option("--correction-passes", b->correction, "Jacobi correction passes per regulated step (default 1)")
      ->check(whole_number_in(1, sdem::SimulationOptions::kMaxCorrectionPasses));
  bx->add_option("--regulation-interval", b->interval, "regulate every k-th step (default 1: every step)")
      ->check(whole_number_in(1, sdem::SimulationOptions::kMaxRegulationInterval));
  bx->add_option("--lateral-segment-diameters", b->segment_diameters,
                 "length of the lateral boundary's servo segments in mean diameters: 0 (one rigid "
                 "wall per side) or [2.5, 1e6] (default 4)")
      ->check(kFinite);
  auto* rot = bx->add_flag("--rotations", b->rotations,
                           "integrate disc rotations (default: locked, the recipe of docs/design/SDEM.md)");
  bx->add_option("--rolling-resistance", b->rolling,
                 "rolling resistance eta of the grain contacts, moment <= eta r* fn (needs --rotations; "
                 "default 0 = none)")
      ->check(number_in(0.0, sdem::SimulationOptions::kMaxRollingResistance))
      ->needs(rot);
  bx->add_option("--contact-friction", b->contact_friction,
                 "Coulomb friction mu of the grain contacts, |ft| <= mu fn (default 0 = no limit; "
                 "with --no-regulation and --rotations a plain DEM for comparison)")
      ->check(number_in(0.0, sdem::SimulationOptions::kMaxContactFriction));
  bx->add_option("--damping", b->damping,
                 "local damping coefficient alpha of the velocity relative to the affine field "
                 "(default 0.7)")
      ->check(number_in(0.0, 0.99));
  bx->add_option("--band-start", b->band_start,
                 "axial strain where the band window starts, below --strain (default 0.02, or "
                 "--strain / 6 when --strain is 0.02 or less)")
      ->check(number_in(0.0, 0.39));
  bx->add_option("--band-window", b->band_window,
                 "axial strain the band window spans, at most --strain (default 0 = to the end)")
      ->check(number_in(0.0, 0.4));
  bx->add_option("--band-figure", b->band_figure,
                 "figure (.png/.svg/.pdf) of the incremental shear-strain field the band angle is measured on")
      ->check(kNonEmptyPath);
  bx->add_option("--out", b->out, "result file R.json")->required();
  bx->add_flag("--resume", b->resume,
               "reuse the tests a stopped run finished (kept in R.json.partial/ until R.json is "
               "written) and run the others");
  bx->footer(
      "Example:\n"
      "  smear sdem biaxial --phi 25 --out R.json        # ~10 s: friction_angle_measured_deg ~ 24.8\n"
      "  smear sdem biaxial --phi 25 --cohesion 2000 --confining 5000 --confining 10000 \\\n"
      "                     --confining 20000 --out R.json   # envelope: phi and c fitted\n"
      "Exit codes: 0 done, 2 bad input, 1 internal failure. R.json and the method: docs/sdem.md.");
  bx->callback([b] { run_biaxial_cmd(*b); });

  auto p = std::make_shared<PlotArgs>();
  auto* pl = g->add_subcommand("plot-biaxial", "Stress-strain figure of one or more biaxial R.json files");
  pl->add_option("inputs", p->inputs, "R.json files")->required()->check(CLI::ExistingFile);
  pl->add_option("--out", p->out, "figure (.png, .svg, .pdf)")->required();
  pl->callback([p] { run_plot(*p); });
}

CommandRegistration registration{"sdem", 40, &add_sdem_commands};

}  // namespace
}  // namespace smear::cli
