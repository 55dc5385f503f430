// The paper's sandbox fault experiment on the SDEM engine (sandbox.hpp; docs/design/SDEM.md §2).
#include "smear/sdem/sandbox.hpp"
#include "fnv1a.hpp"
#include "splitmix.hpp"

#include "smear/sdem/deposition.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <future>
#include <limits>
#include <map>
#include <set>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace smear::sdem {

FaultHint basement_fault_hint(const SandboxCase& c, double ux, double uy, double tc, double slip) {
  FaultHint h{ux, uy, tc};
  h.face_top_x_m = c.fault_x_m;
  h.face_top_y_m = 0.0;
  h.face_dip_deg = c.fault_dip_deg;
  h.face_length_m = std::max(0.0, slip);
  return h;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;

// Material table layout.
constexpr std::uint16_t kSettlingMaterial = 0;
constexpr std::uint16_t kSideWallMaterial = 1;
constexpr std::uint16_t kBaseWallMaterial = 2;
constexpr std::uint16_t kFirstLayerMaterial = 3;
// Wall layout.
constexpr std::size_t kLeftWall = 0, kFootwallBase = 1, kFootwallFace = 2, kHangingBase = 3,
                      kRightWall = 4;

using Clock = std::chrono::steady_clock;


/// Radius drawn from the case's size distribution (inverse CDF).
double draw_radius(const SandboxCase& c, SplitMix64& rng) {
  const double a = c.radius_min_m, b = c.radius_max_m, u = rng.uniform();
  if (c.size_distribution == SizeDistribution::uniform || a == b) return a + u * (b - a);
  return 1.0 / (1.0 / a - u * (1.0 / a - 1.0 / b));  // number density ∝ r⁻²
}

/// What the driver adds to the engine's checkpoint (a text file of exact hex floats).
/// Version 2 also records which engine checkpoint it was written with (engine_steps,
/// engine_time_s, engine_checksum); version 1 files (without them) are still read.
struct DriverState {
  int version = 3;  // of the file read; files are always written as version 3
  std::uint64_t case_seed = 0;  ///< version 3: the seed of the case the run was started with
  int phase = 0;  // 0 settling, 1 faulting, 2 done
  double settle_time_s = 0;
  std::uint64_t settling_steps = 0;
  double settled_height_m = 0;
  double settled_porosity = 0;
  double layer_scale = 1;
  std::uint64_t particles_initial = 0;
  double fault_start_time_s = 0;
  std::uint64_t fault_steps = 0;
  std::uint64_t next_snapshot = 0;
  std::uint64_t rng = 0;
  double wall_time_s = 0;
  std::uint64_t resumes = 0;
  std::uint64_t control_count = 0;
  std::uint64_t saves = 0;
  std::string engine_file;
  std::uint64_t engine_steps = 0;     ///< the engine checkpoint's step count, ...
  double engine_time_s = 0;           ///< ... simulated time ...
  std::uint64_t engine_checksum = 0;  ///< ... and trailing FNV-1a checksum (its last 8 bytes)
  std::vector<SandboxSnapshotStats> snapshots;
};

// Version 3 adds case_seed and a closing "checksum" line (FNV-1a of the text before it): a
// one-bit flip in a hex float still parsed and was resumed with changed results, and the
// driver and engine files of a run with another seed were taken for this run's (helper qa).
// Version 4 adds each snapshot's fault_trace_coverage at the end of its line (a resumed run
// reported 0 for a snapshot taken before the stop, the uninterrupted one 1; review).
constexpr int kDriverVersion = 4;
/// The driver's sediment stream starts from the case's seed.
constexpr std::uint64_t kSedimentSeedMix = 0x5EDD1A7E5EDD1A7EULL;
/// Settling steps in chunks of this much simulated time (checkpoints come between them).
constexpr double kSettlingChunkS = 0.1;
/// ... and tests the kinetic energy every this much simulated time within a chunk.
constexpr double kSettlingCheckS = 0.01;

std::string hexd(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

/// `v` as messages show numbers (%g).
std::string shown(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// Whole-token parses: false unless all of `t` is the number.
bool parse_u64(const std::string& t, std::uint64_t& v, int base = 10) {
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, base);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}
bool parse_int(const std::string& t, int& v) {
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}
/// A finite number written by hexd (or in decimal).
bool parse_finite(const std::string& t, double& v) {
  if (t.empty() || std::isspace(static_cast<unsigned char>(t[0]))) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

/// The engine checkpoint's own trailing checksum (checkpoint.hpp: the last 8 bytes are an
/// FNV-1a checksum of everything before): identifies the file the driver state belongs to.
bool engine_checksum_of(const std::string& path, std::uint64_t& sum) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return false;
  const std::streamoff size = f.tellg();
  if (size < 8) return false;
  f.seekg(size - 8);
  unsigned char b[8];
  if (!f.read(reinterpret_cast<char*>(b), 8)) return false;
  sum = 0;
  for (int k = 7; k >= 0; --k) sum = (sum << 8) | b[k];  // little endian
  return true;
}

/// "engine-N.ckpt" with N the save count (no directory part).
std::string engine_file_name(std::uint64_t saves) { return "engine-" + std::to_string(saves) + ".ckpt"; }

/// True for the names the driver writes: engine-N.ckpt with N a decimal number.
bool is_engine_file_name(const std::string& name) {
  const std::string head = "engine-", tail = ".ckpt";
  if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
      name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
    return false;
  for (std::size_t k = head.size(); k < name.size() - tail.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(name[k]))) return false;
  return true;
}

void write_driver_state(const DriverState& d, const std::string& path) {
  std::ostringstream o;
  char checksum[32];
  std::snprintf(checksum, sizeof checksum, "%016llx", static_cast<unsigned long long>(d.engine_checksum));
  o << "sandbox-driver " << kDriverVersion << "\n";
  o << "phase " << d.phase << "\nsettle_time_s " << hexd(d.settle_time_s) << "\nsettling_steps "
    << d.settling_steps << "\nsettled_height_m " << hexd(d.settled_height_m)
    << "\nsettled_porosity " << hexd(d.settled_porosity) << "\nlayer_scale " << hexd(d.layer_scale)
    << "\nparticles_initial " << d.particles_initial << "\nfault_start_time_s "
    << hexd(d.fault_start_time_s) << "\nfault_steps " << d.fault_steps << "\nnext_snapshot "
    << d.next_snapshot << "\nrng " << d.rng << "\nwall_time_s " << hexd(d.wall_time_s)
    << "\nresumes " << d.resumes << "\ncontrol_count " << d.control_count << "\nsaves " << d.saves << "\nengine_file "
    << d.engine_file << "\nengine_steps " << d.engine_steps << "\nengine_time_s "
    << hexd(d.engine_time_s) << "\nengine_checksum " << checksum << "\n";
  for (const auto& s : d.snapshots) {
    o << "snapshot " << hexd(s.throw_m) << ' ' << s.particles << ' ' << hexd(s.clay_fault_zone_p_pa)
      << ' ' << hexd(s.clay_far_p_pa) << ' ' << hexd(s.sand_fault_zone_p_pa) << ' '
      << hexd(s.sand_far_p_pa) << ' ' << hexd(s.sand_fault_zone_porosity) << ' '
      << hexd(s.sand_far_porosity) << ' ' << hexd(s.footwall_bed_near_thickness_m) << ' '
      << hexd(s.footwall_bed_far_thickness_m) << ' ' << int(s.smear.status) << ' '
      << hexd(s.smear.fault_trace_length_m) << ' ' << hexd(s.smear.thickness_mean_m) << ' '
      << hexd(s.smear.thickness_min_m) << ' ' << int(s.smear.continuous) << ' '
      << hexd(s.clay_fault_zone_p_norm) << ' ' << hexd(s.clay_far_p_norm) << ' '
      << hexd(s.sand_fault_zone_p_norm) << ' ' << hexd(s.sand_far_p_norm);
    const std::size_t dip_layers = std::min(s.fault_dips.size(), s.active_fault_dips.size());
    o << ' ' << dip_layers;
    for (std::size_t l = 0; l < dip_layers; ++l)
      for (const auto* fd : {&s.fault_dips[l], &s.active_fault_dips[l]})
        o << ' ' << hexd(fd->dip_deg) << ' ' << fd->rows << ' ' << hexd(fd->y_top_m) << ' ' << hexd(fd->y_base_m);
    o << ' ' << hexd(s.smear.trace_coverage) << "\n";
  }
  o << "case_seed " << d.case_seed << "\nend\n";
  const std::string body = o.str();
  char sum[40];
  std::snprintf(sum, sizeof sum, "checksum %016llx\n", static_cast<unsigned long long>(fnv1a(body)));
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << body << sum;
    f.flush();
    if (!f) throw std::runtime_error(tmp + ": cannot write the driver checkpoint");
  }
  std::filesystem::rename(tmp, path);
}

[[noreturn]] void bad_checkpoint(const std::string& path, const std::string& what) {
  throw SandboxCheckpointError(path + ": " + what);
}

/// Reads one "snapshot ..." line (its words after the key): 15 numbers, 19 with the
/// normalised pressures, or those 19, a layer count L and 8 numbers per layer (the fault
/// dips along the displacement trace, then along the velocity trace: dip, rows, top,
/// base), and from driver version 4 on the smear's trace coverage last. Files from before
/// the pressures have 15, from before the dips 19.
SandboxSnapshotStats parse_snapshot_line(const std::vector<std::string>& w, int version,
                                         const std::function<void(const std::string&)>& bad) {
  std::uint64_t dip_layers = 0;
  const bool with_coverage = version >= 4;
  const bool with_dips = w.size() > 20;
  if (with_coverage ? (w.size() < 22 || !parse_u64(w[20], dip_layers) || dip_layers > 1000 ||
                       w.size() != 22 + 8 * dip_layers)
                    : ((w.size() != 16 && w.size() != 20 && !with_dips) ||
                       (with_dips && (!parse_u64(w[20], dip_layers) || dip_layers > 1000 ||
                                      w.size() != 21 + 8 * dip_layers))))
    bad("snapshot: " + std::to_string(w.size() - 1) +
        (with_coverage ? " values, expected 19, a layer count L, 8 L fault-dip values and the trace coverage"
                       : " values, expected 15, 19, or 19 and a layer count L followed by 8 L fault-dip values"));
  SandboxSnapshotStats s;
  auto real = [&](std::size_t k, double& out) {
    if (!parse_finite(w[k], out))
      bad("snapshot: value " + std::to_string(k) + " \"" + w[k] + "\" is not a finite number");
  };
  std::uint64_t particles = 0;
  if (!parse_u64(w[2], particles)) bad("snapshot: particle count \"" + w[2] + "\" is not an integer");
  s.particles = std::size_t(particles);
  int status = 0, cont = 0;
  if (!parse_int(w[11], status) || status < 0 || status > int(SmearStatus::beds_in_contact))
    bad("snapshot: smear status \"" + w[11] + "\" is not one of 0.." +
        std::to_string(int(SmearStatus::beds_in_contact)));
  if (!parse_int(w[15], cont) || (cont != 0 && cont != 1))
    bad("snapshot: continuous \"" + w[15] + "\" is not 0 or 1");
  real(1, s.throw_m);
  real(3, s.clay_fault_zone_p_pa);
  real(4, s.clay_far_p_pa);
  real(5, s.sand_fault_zone_p_pa);
  real(6, s.sand_far_p_pa);
  real(7, s.sand_fault_zone_porosity);
  real(8, s.sand_far_porosity);
  real(9, s.footwall_bed_near_thickness_m);
  real(10, s.footwall_bed_far_thickness_m);
  s.smear.status = SmearStatus(status);
  real(12, s.smear.fault_trace_length_m);
  real(13, s.smear.thickness_mean_m);
  real(14, s.smear.thickness_min_m);
  s.smear.continuous = cont != 0;
  if (w.size() >= 20) {
    real(16, s.clay_fault_zone_p_norm);
    real(17, s.clay_far_p_norm);
    real(18, s.sand_fault_zone_p_norm);
    real(19, s.sand_far_p_norm);
  }
  for (std::size_t l = 0; l < dip_layers; ++l)
    for (auto* list : {&s.fault_dips, &s.active_fault_dips}) {
      LayerFaultDip fd;
      fd.layer = static_cast<int>(l);
      const std::size_t k = 21 + 8 * l + (list == &s.fault_dips ? 0 : 4);
      std::uint64_t rows = 0;
      real(k, fd.dip_deg);
      if (!parse_u64(w[k + 1], rows)) bad("snapshot: fault-dip rows \"" + w[k + 1] + "\" is not an integer");
      fd.rows = static_cast<std::size_t>(rows);
      real(k + 2, fd.y_top_m);
      real(k + 3, fd.y_base_m);
      if (fd.dip_deg < 0 || fd.dip_deg >= 180) bad("snapshot: fault dip " + w[k] + " is outside [0, 180)");
      list->push_back(fd);
    }
  if (with_coverage) {
    const std::size_t k = 21 + 8 * dip_layers;
    real(k, s.smear.trace_coverage);
    if (s.smear.trace_coverage < 0 || s.smear.trace_coverage > 1)
      bad("snapshot: trace coverage " + w[k] + " is outside [0, 1]");
  }
  return s;
}

/// Reads `path` into `d`; false when there is no such file (nothing to resume). Every field
/// is checked: its syntax (whole-token integers, finite numbers), that it is given once, and
/// its range for `c` and the phase (what only the engine checkpoint can tell, e.g. the step
/// count, is checked by check_resumed_engine). Throws SandboxCheckpointError naming the
/// file, the line or field and the allowed values.
bool read_driver_state(const std::string& path, const SandboxCase& c, DriverState& d) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) return false;
  if (!fs::is_regular_file(status)) bad_checkpoint(path, "not a regular file");
  std::ifstream whole(path, std::ios::binary);
  if (!whole) bad_checkpoint(path, "cannot be read");
  std::string text((std::istreambuf_iterator<char>(whole)), std::istreambuf_iterator<char>());
  // Version 3 ends with "checksum <16 hex digits>" over the text before it; the header says
  // which version this is (checked again below).
  const bool checksummed = text.rfind("sandbox-driver ", 0) == 0 && text.size() > 16 &&
                           std::atoi(text.c_str() + 15) >= 3;
  if (checksummed) {
    const std::size_t at = text.rfind("checksum ");
    std::uint64_t stored = 0;
    const std::string digits = at == std::string::npos ? "" : text.substr(at + 9, 16);
    if (at == std::string::npos || (at > 0 && text[at - 1] != '\n') || text.size() < at + 9 + 16 + 1 ||
        text.compare(at + 9 + 16, std::string::npos, "\n") != 0 || !parse_u64(digits, stored, 16))
      bad_checkpoint(path, "no closing \"checksum\" line (truncated or edited)");
    if (fnv1a(std::string_view(text).substr(0, at)) != stored)
      bad_checkpoint(path, "checksum mismatch: the driver state was edited or damaged");
    text.resize(at);
  }
  std::istringstream f(text);
  d = DriverState{};
  int line_no = 0;
  auto bad_line = [&](const std::string& what) {
    bad_checkpoint(path, "line " + std::to_string(line_no) + ": " + what);
  };
  auto words_of = [](const std::string& line) {
    std::vector<std::string> w;
    std::istringstream ls(line);
    for (std::string t; ls >> t;) w.push_back(t);
    return w;
  };
  std::string line;
  if (!std::getline(f, line)) bad_checkpoint(path, "empty, not a sandbox driver checkpoint");
  ++line_no;
  {
    const auto w = words_of(line);
    if (w.size() != 2 || w[0] != "sandbox-driver")
      bad_checkpoint(path, "not a sandbox driver checkpoint (no \"sandbox-driver\" header)");
    if (!parse_int(w[1], d.version) || d.version < 1 || d.version > kDriverVersion)
      bad_checkpoint(path, "sandbox driver checkpoint version \"" + w[1] + "\" (this build reads 1.." +
                               std::to_string(kDriverVersion) + ")");
  }
  // key → where its value goes
  std::map<std::string, std::uint64_t*> integers{
      {"settling_steps", &d.settling_steps}, {"particles_initial", &d.particles_initial},
      {"fault_steps", &d.fault_steps},       {"next_snapshot", &d.next_snapshot},
      {"rng", &d.rng},                       {"resumes", &d.resumes},
      {"control_count", &d.control_count},   {"saves", &d.saves}};
  std::map<std::string, double*> reals{{"settle_time_s", &d.settle_time_s},
                                       {"settled_height_m", &d.settled_height_m},
                                       {"settled_porosity", &d.settled_porosity},
                                       {"layer_scale", &d.layer_scale},
                                       {"fault_start_time_s", &d.fault_start_time_s},
                                       {"wall_time_s", &d.wall_time_s}};
  std::vector<std::string> required{"phase", "engine_file"};
  if (d.version >= 2) {
    integers["engine_steps"] = &d.engine_steps;
    reals["engine_time_s"] = &d.engine_time_s;
    required.push_back("engine_checksum");
  }
  if (d.version >= 3) integers["case_seed"] = &d.case_seed;
  for (const auto& [key, where] : integers) required.push_back(key);
  for (const auto& [key, where] : reals) required.push_back(key);
  std::set<std::string> seen;
  bool ended = false;
  while (std::getline(f, line)) {
    ++line_no;
    const auto w = words_of(line);
    if (w.empty()) continue;
    if (ended) bad_line("text after \"end\"");
    const std::string& key = w[0];
    if (key == "end") {
      if (w.size() != 1) bad_line("\"end\" takes no value");
      ended = true;
      continue;
    }
    if (key == "snapshot") {
      d.snapshots.push_back(parse_snapshot_line(w, d.version, bad_line));
      continue;
    }
    if (w.size() != 2) bad_line(key + ": expected one value, found " + std::to_string(w.size() - 1));
    if (!seen.insert(key).second) bad_line(key + ": given twice");
    const std::string& v = w[1];
    if (key == "phase") {
      if (!parse_int(v, d.phase)) bad_line("phase: \"" + v + "\" is not an integer");
    } else if (key == "engine_file") {
      d.engine_file = v;
    } else if (key == "engine_checksum" && d.version >= 2) {
      if (v.size() != 16 || !parse_u64(v, d.engine_checksum, 16))
        bad_line("engine_checksum: \"" + v + "\" is not 16 hexadecimal digits");
    } else if (auto i = integers.find(key); i != integers.end()) {
      if (!parse_u64(v, *i->second)) bad_line(key + ": \"" + v + "\" is not a non-negative integer");
    } else if (auto r = reals.find(key); r != reals.end()) {
      if (!parse_finite(v, *r->second)) bad_line(key + ": \"" + v + "\" is not a finite number");
    } else {
      bad_line("unknown key \"" + key + "\"");
    }
  }
  if (!ended) bad_checkpoint(path, "truncated (no \"end\" line)");
  for (const auto& key : required)
    if (!seen.count(key)) bad_checkpoint(path, key + ": required field is missing");

  // ranges, for this case and the phase
  auto bad = [&](const std::string& what) { bad_checkpoint(path, what); };
  auto range = [&](const std::string& key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      bad(key + ": " + shown(v) + " is outside [" + shown(lo) + ", " + shown(hi) + "]");
  };
  auto equal = [&](const std::string& key, double v, double expected, const std::string& why) {
    if (!(v == expected)) bad(key + ": " + shown(v) + " is not " + shown(expected) + " (" + why + ")");
  };
  if (d.phase != 0 && d.phase != 1)
    bad("phase: " + std::to_string(d.phase) +
        " is not 0 (settling) or 1 (faulting), the phases a checkpoint is written in");
  if (d.version >= 3 && d.case_seed != c.seed)
    bad("case_seed: " + std::to_string(d.case_seed) + " is not the case's seed " +
        std::to_string(c.seed) + " (the checkpoint belongs to another run)");
  const bool faulting = d.phase == 1;
  range("settle_time_s", d.settle_time_s, 0, 1e12);  // the bound with dt: check_resumed_engine
  range("wall_time_s", d.wall_time_s, 0, 1e12);
  range("particles_initial", double(d.particles_initial), 1, double(c.target_count));
  range("next_snapshot", double(d.next_snapshot), 0, double(c.snapshot_throws_m.size()));
  if (d.snapshots.size() != d.next_snapshot)
    bad("next_snapshot: " + std::to_string(d.next_snapshot) + " but " +
        std::to_string(d.snapshots.size()) + " snapshot lines");
  if (d.saves < 1) bad("saves: 0, but a driver checkpoint is written by a save");
  if (!is_engine_file_name(d.engine_file) || d.engine_file != engine_file_name(d.saves))
    bad("engine_file: \"" + d.engine_file + "\" is not " + engine_file_name(d.saves) +
        " (a file name of the form engine-N.ckpt in the checkpoint folder, N = saves)");
  if (d.version >= 2 && d.engine_steps != d.settling_steps + d.fault_steps)
    bad("engine_steps: " + std::to_string(d.engine_steps) + " is not settling_steps + fault_steps = " +
        std::to_string(d.settling_steps + d.fault_steps));
  if (d.version >= 2) range("engine_time_s", d.engine_time_s, 0, 1e12);
  if (!faulting) {
    // nothing of the faulting phase exists yet: the values are those of a new run
    equal("settled_height_m", d.settled_height_m, 0, "not settled yet in phase 0");
    equal("settled_porosity", d.settled_porosity, 0, "not settled yet in phase 0");
    equal("layer_scale", d.layer_scale, 1, "not settled yet in phase 0");
    equal("fault_start_time_s", d.fault_start_time_s, 0, "not faulting yet in phase 0");
    equal("fault_steps", double(d.fault_steps), 0, "not faulting yet in phase 0");
    equal("next_snapshot", double(d.next_snapshot), 0, "no snapshot before faulting");
    if (d.rng != (c.seed ^ kSedimentSeedMix))
      bad("rng: " + std::to_string(d.rng) + " is not the sediment stream's start for seed " +
          std::to_string(c.seed) + " (no sediment before faulting)");
  } else {
    if (!(d.settled_height_m > 0)) bad("settled_height_m: " + shown(d.settled_height_m) + " must be > 0");
    // the layers are rescaled to the settled height: the same division as in run_sandbox
    equal("layer_scale", d.layer_scale, d.settled_height_m / c.layers_thickness_m(),
          "settled_height_m / the case's total layer thickness");
    range("fault_start_time_s", d.fault_start_time_s, 0, 1e12);
  }
  for (std::size_t k = 0; k < d.snapshots.size(); ++k)
    range("snapshot " + std::to_string(k) + " throw", d.snapshots[k].throw_m, 0,
          c.target_throw_m + 1e-9);
  return true;
}

MaterialTable make_materials(const SandboxCase& c) {
  MaterialTable t;
  Material base;
  base.density_kg_m3 = c.density_kg_m3;
  base.normal_stiffness_pa = c.normal_stiffness_pa;
  base.tangential_stiffness_ratio = c.tangential_stiffness_ratio;
  Material settling = base;
  settling.name = "settling";
  settling.friction_angle_deg = c.settling_friction_deg;
  settling.cohesion_pa = c.settling_cohesion_pa;
  t.push_back(settling);
  Material side = base;
  side.name = "frictionless wall";
  side.friction_angle_deg = 0.0;
  side.tangential_stiffness_ratio = 0.0;
  t.push_back(side);
  Material floor = base;
  floor.name = "base wall";
  floor.friction_angle_deg = c.base_friction_deg;
  t.push_back(floor);
  for (const auto& l : c.layers) {
    Material m = base;
    m.name = l.name;
    m.friction_angle_deg = l.friction_angle_deg;
    m.cohesion_pa = l.cohesion_pa;
    t.push_back(m);
  }
  return t;
}

struct Geometry {
  double wall_top_m;
  double face_length_m;
};

std::vector<Wall> make_walls(const SandboxCase& c, const Geometry& g) {
  const double dip = c.fault_dip_deg * kPi / 180.0;
  std::vector<Wall> w(5);
  w[kLeftWall] = {0.0, 0.0, 0.0, g.wall_top_m, kSideWallMaterial, 0, 0};
  w[kFootwallBase] = {0.0, 0.0, c.fault_x_m, 0.0, kBaseWallMaterial, 0, 0};
  w[kFootwallFace] = {c.fault_x_m, 0.0, c.fault_x_m + g.face_length_m * std::cos(dip),
                      -g.face_length_m * std::sin(dip), kSideWallMaterial, 0, 0};
  w[kHangingBase] = {c.fault_x_m, 0.0, c.box_width_m, 0.0, kBaseWallMaterial, 0, 0};
  w[kRightWall] = {c.box_width_m, 0.0, c.box_width_m, g.wall_top_m, kSideWallMaterial, 0, 0};
  return w;
}

void validate_case(const SandboxCase& c) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("sandbox case: " + m); };
  if (c.layers.empty()) bad("needs at least one layer");
  if (!(c.box_width_m > 0 && c.box_height_m > 0)) bad("box size must be > 0");
  if (!(c.radius_min_m > 0 && c.radius_max_m >= c.radius_min_m)) bad("radii must be 0 < r_min <= r_max");
  if (!(c.fault_x_m > 0 && c.fault_x_m < c.box_width_m)) bad("fault_x_m must lie inside the box");
  if (!(c.fault_dip_deg > 0 && c.fault_dip_deg <= 90)) bad("fault_dip_deg must be in (0, 90]");
  if (!(c.fault_speed_m_s > 0 && c.target_throw_m > 0)) bad("fault speed and throw must be > 0");
  if (!(c.control_throw_m > 0)) bad("control_throw_m must be > 0");
  for (double t : c.snapshot_throws_m)
    if (t < 0 || t > c.target_throw_m + 1e-12) bad("snapshot throws must lie in [0, throw]");
}

/// Fault steps of the whole run for time step dt (the run's end).
std::uint64_t total_fault_steps_of(const SandboxCase& c, double dt) {
  const double dip = c.fault_dip_deg * kPi / 180.0;
  const double target_slip = c.target_throw_m / std::sin(dip);
  return std::uint64_t(std::ceil(target_slip / c.fault_speed_m_s / dt - 1e-9));
}

/// Throw after `fault_steps` faulting steps of dt.
double throw_after(const SandboxCase& c, std::uint64_t fault_steps, double dt) {
  const double dip = c.fault_dip_deg * kPi / 180.0;
  return double(fault_steps) * dt * c.fault_speed_m_s * std::sin(dip);
}

/// How many of the snapshots (taken in order as each comes due) are due at `throw_m`.
std::size_t snapshots_due_at(const SandboxCase& c, double throw_m) {
  std::size_t k = 0;
  while (k < c.snapshot_throws_m.size() && throw_m >= c.snapshot_throws_m[k] - 1e-9) ++k;
  return k;
}

/// The settling of a run without checkpoints before its minimum time: 12 H / c, c =
/// √(kn / (ρ·density_scaling)) the compressional wave speed (six round trips, 2H/c each, of a wave
/// through the column), or settling_min_time_s; never beyond settling_max_time_s.
double settling_min_time_of(const SandboxCase& c) {
  return std::min(c.settling_max_time_s, settling_time_needed_s(c));
}

/// Loads the engine checkpoint `engine_path` that the driver state `d` (read from
/// `driver_path`) names, after checking that it is the file the driver state was written
/// with (its trailing checksum, driver version 2). Every failure of the engine's loader
/// (unreadable, not a checkpoint, checksum mismatch, corrupt) is a SandboxCheckpointError.
Simulation load_engine_checkpoint(const std::string& driver_path, const std::string& engine_path,
                                  const DriverState& d) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(engine_path, ec);
  if (!fs::exists(status))
    bad_checkpoint(driver_path, "names the engine checkpoint " + engine_path + ", which does not exist");
  if (!fs::is_regular_file(status)) bad_checkpoint(engine_path, "not a regular file");
  // The file's own integrity first (helper qa: a truncated file was reported as "not the
  // engine checkpoint driver.txt was written with"), then that it is the one the driver
  // state names.
  std::optional<Simulation> sim;
  try {
    sim.emplace(Simulation::load_checkpoint(engine_path));
  } catch (const std::exception& e) {
    const std::string what = e.what();
    if (what.find(engine_path) != std::string::npos) throw SandboxCheckpointError(what);
    bad_checkpoint(engine_path, "cannot be loaded: " + what);
  }
  if (d.version >= 2) {
    std::uint64_t sum = 0;
    if (!engine_checksum_of(engine_path, sum))
      bad_checkpoint(engine_path, "not an SDEM checkpoint (shorter than its checksum)");
    if (sum != d.engine_checksum) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " (checksum %016llx, %s records %016llx)",
                    static_cast<unsigned long long>(sum), fs::path(driver_path).filename().c_str(),
                    static_cast<unsigned long long>(d.engine_checksum));
      bad_checkpoint(engine_path, "not the engine checkpoint " + driver_path + " was written with" + buf);
    }
  }
  return std::move(*sim);
}

/// What only the loaded engine can tell about the driver state: that the two files belong
/// together (step count, simulated time) and to the case (material table, walls, particle
/// count before faulting, the faulting step and snapshot index, the settled height below
/// the side walls' top). Throws SandboxCheckpointError.
void check_resumed_engine(const std::string& driver_path, const std::string& engine_path,
                          const DriverState& d, const SandboxCase& c, const Simulation& sim) {
  auto bad = [&](const std::string& what) { bad_checkpoint(driver_path, what); };
  const std::string engine_name = std::filesystem::path(engine_path).filename().string();
  if (sim.step_count() != d.settling_steps + d.fault_steps)
    bad("settling_steps + fault_steps = " + std::to_string(d.settling_steps + d.fault_steps) + " but " +
        engine_name + " is at step " + std::to_string(sim.step_count()) +
        ": the driver state and the engine checkpoint do not belong together");
  if (d.version >= 2 && !(sim.time() == d.engine_time_s))
    bad("engine_time_s " + shown(d.engine_time_s) + " but " + engine_name + " is at time " +
        shown(sim.time()) + " s: the driver state and the engine checkpoint do not belong together");
  const MaterialTable expected = make_materials(c);
  const MaterialTable& got = sim.materials();
  if (got.size() != expected.size())
    bad_checkpoint(engine_path, std::to_string(got.size()) + " materials, the case has " +
                                    std::to_string(expected.size()) + ": it belongs to another case");
  for (std::size_t k = 0; k < got.size(); ++k) {
    const Material &a = got[k], &b = expected[k];
    if (a.name != b.name || a.friction_angle_deg != b.friction_angle_deg ||
        a.cohesion_pa != b.cohesion_pa || a.density_kg_m3 != b.density_kg_m3 ||
        a.normal_stiffness_pa != b.normal_stiffness_pa ||
        a.tangential_stiffness_ratio != b.tangential_stiffness_ratio)
      bad_checkpoint(engine_path, "material " + std::to_string(k) + " (\"" + a.name +
                                      "\") is not the case's: it belongs to another case");
  }
  if (sim.walls().size() != 5)
    bad_checkpoint(engine_path, std::to_string(sim.walls().size()) + " walls, not the sandbox's 5");
  const double dt = sim.dt();
  const double settle_max = c.settling_max_time_s + kSettlingCheckS + dt;
  if (!(d.settle_time_s <= settle_max))
    bad("settle_time_s: " + shown(d.settle_time_s) + " is outside [0, " + shown(settle_max) +
        "] (settling.max_time_s + one kinetic-energy check + one step)");
  if (d.phase == 0) {
    if (sim.state().size() != d.particles_initial)
      bad("particles_initial " + std::to_string(d.particles_initial) + " but " + engine_name + " has " +
          std::to_string(sim.state().size()) + " particles while settling");
    return;
  }
  const std::uint64_t total = total_fault_steps_of(c, dt);
  if (d.fault_steps >= total)
    bad("fault_steps: " + std::to_string(d.fault_steps) + " is outside [0, " + std::to_string(total - 1) +
        "] (the run ends at step " + std::to_string(total) + ")");
  const double throw_now = throw_after(c, d.fault_steps, dt);
  if (d.next_snapshot != snapshots_due_at(c, throw_now))
    bad("next_snapshot: " + std::to_string(d.next_snapshot) + " but " +
        std::to_string(snapshots_due_at(c, throw_now)) + " snapshots are due at the throw of " +
        std::to_string(d.fault_steps) + " fault steps (" + shown(throw_now) + " m)");
  for (std::size_t k = 0; k < d.snapshots.size(); ++k)
    if (d.snapshots[k].throw_m > throw_now + 1e-9)
      bad("snapshot " + std::to_string(k) + " throw " + shown(d.snapshots[k].throw_m) +
          " m is beyond the throw reached (" + shown(throw_now) + " m)");
  const double wall_top = std::max(sim.walls()[kLeftWall].y0, sim.walls()[kLeftWall].y1);
  if (!(d.settled_height_m <= wall_top))
    bad("settled_height_m: " + shown(d.settled_height_m) + " is outside (0, " + shown(wall_top) +
        "] (below the top of the side walls)");
  if (!(d.fault_start_time_s <= sim.time()))
    bad("fault_start_time_s: " + shown(d.fault_start_time_s) + " is beyond the engine's time " +
        shown(sim.time()) + " s");
}

/// After a successful resume: removes what the checkpoint writers leave when killed
/// (engine-N.ckpt.tmp, driver.txt.tmp) and engine files other than `current` (a kill
/// between writing the driver state and removing the previous engine file).
void remove_stale_checkpoint_files(const std::string& dir, const std::string& current) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool engine_tmp = name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0 &&
                            is_engine_file_name(name.substr(0, name.size() - 4));
    const bool old_engine = is_engine_file_name(name) && name != current;
    if ((engine_tmp || old_engine || name == "driver.txt.tmp") && !it->is_directory(ec))
      stale.push_back(it->path());
  }
  for (const auto& p : stale) fs::remove(p, ec);
}

/// Porosity-like statistics of regions selected per grid cell (see fault_zone_stats).
struct CellGrid {
  double x0, y0, h;
  int nx, ny;
  std::vector<double> solid, fsum, n, sand;
};

/// Fig. 3B-style statistics of a state: mean p of clay and sand inside / away from the
/// fault zone, porosity of the sand inside / away from it, footwall bed thickness next to
/// the fault and far from it.
void fault_zone_stats(const SandboxCase& c, const ParticleState& s,
                      const std::vector<std::uint8_t>& src, double slip, double settled_height,
                      double solid_fraction, SandboxSnapshotStats& out) {
  const double dip = c.fault_dip_deg * kPi / 180.0;
  const double uhx = slip * std::cos(dip), uhy = -slip * std::sin(dip);
  const double u2 = uhx * uhx + uhy * uhy;
  const int source_layer = c.source_layer();
  const double tc = source_layer >= 0 ? c.layers[source_layer].thickness_m : 0.1;
  {
    // the fault's dip through each layer (sediment, tagged past the last layer, has none);
    // one entry per layer even without a trace (then rows = 0)
    const int layers = static_cast<int>(c.layers.size());
    std::vector<int> layer_of(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int l = layer_of_tag(s.tag[i]);
      layer_of[i] = l < layers ? l : -1;
    }
    out.fault_dips = fault_dip_by_layer(s, out.smear.trace, layer_of, layers);
    // the active fault: the same row split with velocity over the basement's velocity
    ParticleState v = s;
    v.ux = s.vx;
    v.uy = s.vy;
    const FaultHint basement =
        basement_fault_hint(c, c.fault_speed_m_s * std::cos(dip), -c.fault_speed_m_s * std::sin(dip), tc, slip);
    out.active_trace = measure_smear(v, src, basement, c.measurement).trace;
    out.active_fault_dips = fault_dip_by_layer(s, out.active_trace, layer_of, layers);
  }
  if (u2 <= 0 || out.smear.trace.empty()) return;
  const auto& trace = out.smear.trace;

  double clay_z = 0, clay_zn = 0, clay_f = 0, clay_fn = 0, sand_z = 0, sand_zn = 0, sand_f = 0,
         sand_fn = 0;
  double near_area = 0, far_area = 0;
  double nclay_z = 0, nclay_zn = 0, nclay_f = 0, nclay_fn = 0, nsand_z = 0, nsand_zn = 0,
         nsand_f = 0, nsand_fn = 0;
  const double p_lith_per_m = c.density_kg_m3 * kGravity * (solid_fraction > 0 ? solid_fraction : 0.8);
  // grid for porosity: cells of 2 r_max (at least 4 mean diameters)
  double rmean = 0;
  for (std::size_t i = 0; i < s.size(); ++i) rmean += s.radius[i];
  rmean /= double(std::max<std::size_t>(1, s.size()));
  CellGrid g;
  g.h = std::max(2.0 * c.radius_max_m, 8.0 * rmean);
  g.x0 = 0;
  g.y0 = -slip * std::sin(dip) - g.h;
  g.nx = int(std::ceil((c.box_width_m + slip * std::cos(dip) + g.h) / g.h));
  g.ny = int(std::ceil((settled_height - g.y0) / g.h));
  const std::size_t ncell = std::size_t(g.nx) * std::size_t(g.ny);
  g.fsum.assign(ncell, 0);
  g.n.assign(ncell, 0);
  g.sand.assign(ncell, 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double f = (s.ux[i] * uhx + s.uy[i] * uhy) / u2;
    const double p = s.mean_stress_pa(i);
    const double dx = s.x[i] - trace_x_at(trace, s.y[i]);
    const bool zone = f > 0.1 && f < 0.9;
    const bool far = std::abs(dx) > tc && (f < 0.02 || f > 0.98);
    const bool is_sediment = layer_of_tag(s.tag[i]) >= c.layers.size();
    const double a = kPi * s.radius[i] * s.radius[i];
    const double depth = settled_height - s.y[i];
    const bool deep = depth > 2 * c.radius_max_m;
    const double pn = deep ? p / (p_lith_per_m * depth) : 0.0;
    if (src[i] && deep) {
      if (zone) nclay_z += pn, ++nclay_zn;
      if (far) nclay_f += pn, ++nclay_fn;
    } else if (!src[i] && deep && !is_sediment) {
      if (zone) nsand_z += pn, ++nsand_zn;
      if (far) nsand_f += pn, ++nsand_fn;
    }
    if (src[i]) {
      if (zone) clay_z += p, ++clay_zn;
      if (far) clay_f += p, ++clay_fn;
      if (f < 0.5 && dx <= -0.25 * tc && dx >= -0.75 * tc) near_area += a;
      if (f < 0.5 && dx <= -1.5 * tc && dx >= -2.0 * tc) far_area += a;
    } else if (!is_sediment) {
      if (zone) sand_z += p, ++sand_zn;
      if (far) sand_f += p, ++sand_fn;
    }
    int cx = int((s.x[i] - g.x0) / g.h), cy = int((s.y[i] - g.y0) / g.h);
    if (cx < 0 || cy < 0 || cx >= g.nx || cy >= g.ny) continue;
    std::size_t k = std::size_t(cy) * g.nx + cx;
    g.fsum[k] += f;
    g.n[k] += 1;
    if (!src[i] && !is_sediment) g.sand[k] += 1;
  }
  g.solid = solid_area_on_grid(s, g.x0, g.y0, g.h, g.nx, g.ny);  // disc area split over cells
  out.clay_fault_zone_p_pa = clay_zn > 0 ? clay_z / clay_zn : 0;
  out.clay_far_p_pa = clay_fn > 0 ? clay_f / clay_fn : 0;
  out.sand_fault_zone_p_pa = sand_zn > 0 ? sand_z / sand_zn : 0;
  out.sand_far_p_pa = sand_fn > 0 ? sand_f / sand_fn : 0;
  out.clay_fault_zone_p_norm = nclay_zn > 0 ? nclay_z / nclay_zn : 0;
  out.clay_far_p_norm = nclay_fn > 0 ? nclay_f / nclay_fn : 0;
  out.sand_fault_zone_p_norm = nsand_zn > 0 ? nsand_z / nsand_zn : 0;
  out.sand_far_p_norm = nsand_fn > 0 ? nsand_f / nsand_fn : 0;
  const double sf = solid_fraction > 0 ? solid_fraction : 0.8;
  out.footwall_bed_near_thickness_m = near_area / (0.5 * tc * sf);
  out.footwall_bed_far_thickness_m = far_area / (0.5 * tc * sf);
  // porosity of interior sand cells (all particles sand, at least 2 cells below the surface)
  double pz = 0, pzn = 0, pf = 0, pfn = 0;
  for (int cy = 1; cy < g.ny; ++cy) {
    for (int cx = 1; cx + 1 < g.nx; ++cx) {
      std::size_t k = std::size_t(cy) * g.nx + cx;
      if (g.n[k] < 3 || g.sand[k] < g.n[k]) continue;
      const double yc = g.y0 + (cy + 0.5) * g.h;
      if (yc > settled_height - 2 * g.h) continue;
      // only cells whose neighbours are also occupied (no walls, no surface)
      bool interior = true;
      for (int dy = -1; dy <= 1 && interior; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          std::size_t kk = std::size_t(cy + dy) * g.nx + (cx + dx);
          if (cy + dy < 0 || cy + dy >= g.ny || g.n[kk] < 1) interior = false;
        }
      if (!interior) continue;
      const double fm = g.fsum[k] / g.n[k];
      const double phi = 1.0 - g.solid[k] / (g.h * g.h);
      const double xc = g.x0 + (cx + 0.5) * g.h;
      const double dxt = xc - trace_x_at(trace, yc);
      if (fm > 0.1 && fm < 0.9) pz += phi, ++pzn;
      else if (std::abs(dxt) > tc) pf += phi, ++pfn;
    }
  }
  out.sand_fault_zone_porosity = pzn > 0 ? pz / pzn : 0;
  out.sand_far_porosity = pfn > 0 ? pf / pfn : 0;
}

}  // namespace

double settling_time_needed_s(const SandboxCase& c) {
  if (c.settling_min_time_s > 0) return c.settling_min_time_s;
  const double wave_speed = std::sqrt(c.normal_stiffness_pa / (c.density_kg_m3 * c.engine.density_scaling));
  return 12.0 * c.box_height_m / wave_speed;
}

double stability_time_step_limit_s(const SandboxCase& c) {
  const double m_min = c.density_kg_m3 * c.engine.density_scaling * kPi * c.radius_min_m * c.radius_min_m;
  return std::sqrt(m_min / c.normal_stiffness_pa);
}

int SandboxCase::source_layer() const {
  for (std::size_t i = 0; i < layers.size(); ++i)
    if (layers[i].marker) return int(i);
  for (std::size_t i = 0; i < layers.size(); ++i)
    if (layers[i].lithology == Lithology::clay) return int(i);
  return -1;
}

double SandboxCase::layers_thickness_m() const {
  double s = 0;
  for (const auto& l : layers) s += l.thickness_m;
  return s;
}

double SandboxCase::mean_disc_area_m2() const {
  return sdem::mean_disc_area_m2(size_distribution, radius_min_m, radius_max_m);
}

std::vector<std::uint8_t> source_mask_of(const ParticleState& s, int source_layer) {
  std::vector<std::uint8_t> m(s.size(), 0);
  if (source_layer < 0) return m;
  for (std::size_t i = 0; i < s.size(); ++i) m[i] = layer_of_tag(s.tag[i]) == source_layer;
  return m;
}

SandboxSnapshotStats measure_sandbox_state(const SandboxCase& c, const ParticleState& st, double slip_m,
                                           double clay_thickness_m, double settled_height_m,
                                           double settled_porosity) {
  const double dip = c.fault_dip_deg * kPi / 180.0;
  const auto mask = source_mask_of(st, c.source_layer());
  SandboxSnapshotStats stats;
  stats.throw_m = slip_m * std::sin(dip);
  stats.particles = st.size();
  const FaultHint hint =
      basement_fault_hint(c, slip_m * std::cos(dip), -slip_m * std::sin(dip), clay_thickness_m, slip_m);
  stats.smear = measure_smear(st, mask, hint, c.measurement);
  fault_zone_stats(c, st, mask, slip_m, settled_height_m, 1.0 - settled_porosity, stats);
  return stats;
}

namespace {

PackingOptions packing_options_of(const SandboxCase& c) {
  PackingOptions po;
  po.box_width_m = c.box_width_m;
  po.fill_height_m = c.box_height_m;
  po.target_count = c.target_count;
  po.radius_min_m = c.radius_min_m;
  po.radius_max_m = c.radius_max_m;
  po.distribution = c.size_distribution;
  po.material = kSettlingMaterial;
  po.seed = c.seed;
  return po;
}

/// sandbox_initial_simulation from an already deposited packing.
Simulation simulation_from_packing(const SandboxCase& c, ParticleState packing, int threads) {
  const double dip = c.fault_dip_deg * kPi / 180.0;
  double top = 0;
  for (std::size_t i = 0; i < packing.size(); ++i)
    top = std::max(top, packing.y[i] + packing.radius[i]);
  Geometry g;
  g.wall_top_m = std::max(top, c.box_height_m + c.target_throw_m) + 4 * c.radius_max_m;
  g.face_length_m = c.target_throw_m / std::sin(dip) + 0.1 * c.box_height_m + 4 * c.radius_max_m;
  SimulationOptions so = c.engine;
  so.gravity_x = 0;
  so.gravity_y = -kGravity;
  so.threads = threads;
  return Simulation(std::move(packing), make_materials(c), make_walls(c, g), so);
}

}  // namespace

Simulation sandbox_initial_simulation(const SandboxCase& c, int threads) {
  validate_case(c);
  return simulation_from_packing(c, deposit_packing(packing_options_of(c)), threads);
}

SandboxResult run_sandbox(const SandboxCase& c, const SandboxRunOptions& run,
                          const SandboxCallbacks& cb) {
  validate_case(c);
  const auto wall_start = Clock::now();
  const double dip = c.fault_dip_deg * kPi / 180.0;
  const int source_layer = c.source_layer();
  const bool checkpoints = !run.checkpoint_dir.empty();
  const std::string driver_file =
      checkpoints ? (std::filesystem::path(run.checkpoint_dir) / "driver.txt").string() : "";
  if (checkpoints) std::filesystem::create_directories(run.checkpoint_dir);
  auto elapsed_here = [&] { return std::chrono::duration<double>(Clock::now() - wall_start).count(); };
  auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  // The packing starts at rest, so "static" only counts once gravity has loaded the
  // column: after settling_min_time_s (settling_min_time_of).
  const double min_time = settling_min_time_of(c);

  DriverState d;
  std::unique_ptr<Simulation> sim;
  const bool resumed = checkpoints && run.resume && read_driver_state(driver_file, c, d);

  // ---- progress --------------------------------------------------------------------
  // Reports come from the wall clock (report() after every piece of steps, piece_steps ≈
  // 0.1 s of wall time), not from the control interval, so they come in every phase
  // however long a chunk or a control step takes. The time left is estimated from the cost
  // of a particle-step measured in this invocation (snapshot writing excluded).
  std::size_t particles_now = c.target_count;
  auto last_progress = Clock::now();
  std::uint64_t progress_step_mark = 0;
  std::uint64_t piece_steps = 1;
  auto phase_start = Clock::now();
  double phase_particle_steps = 0;        // stepped in this phase of this invocation
  double phase_snapshot_wall_s = 0;       // of which spent on snapshots
  double settling_cost_s = 0;             // wall s per particle-step while settling (0: unknown)
  std::size_t snapshots_timed = 0;
  double snapshot_wall_s = 0;             // all snapshots of this invocation
  std::function<void(SandboxProgress&)> describe_phase = [&](SandboxProgress& p) {
    p.phase = "depositing";
  };
  auto start_phase = [&](std::function<void(SandboxProgress&)> describe) {
    describe_phase = std::move(describe);
    phase_start = Clock::now();
    phase_particle_steps = 0;
    phase_snapshot_wall_s = 0;
  };
  // wall seconds per particle-step in this phase (0 = not measured yet)
  auto phase_cost_s = [&] {
    return phase_particle_steps > 0
               ? std::max(0.0, seconds_since(phase_start) - phase_snapshot_wall_s) / phase_particle_steps
               : 0.0;
  };
  auto report = [&](bool force) {
    if (!cb.progress) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_progress).count();
    if (!force && since < run.progress_interval_s) return;
    SandboxProgress p;
    p.target_throw_m = c.target_throw_m;
    p.settling_min_time_s = min_time;
    p.settling_max_time_s = c.settling_max_time_s;
    p.settling_time_s = d.settle_time_s;
    p.wall_time_s = elapsed_here();
    p.particles = particles_now;
    if (sim) {
      p.sim_time_s = sim->time();
      p.steps = sim->step_count();
      p.steps_per_s = since > 0 ? double(p.steps - progress_step_mark) / since : 0;
      progress_step_mark = p.steps;
    }
    describe_phase(p);
    if (!std::isfinite(p.time_left_s) || p.time_left_s < 0 || p.time_left_kind == TimeLeftKind::unknown) {
      p.time_left_s = 0;
      p.time_left_kind = TimeLeftKind::unknown;
    }
    last_progress = now;
    cb.progress(p);
  };
  // sim->step(n) in pieces of about 0.1 s of wall time with report() between them
  // (step(a) then step(b) is step(a + b): the run is unchanged).
  auto advance = [&](std::uint64_t n) {
    while (n > 0) {
      const std::uint64_t piece = std::min(n, piece_steps);
      const auto t = Clock::now();
      sim->step(piece);
      const double per_step = seconds_since(t) / double(piece);
      phase_particle_steps += double(piece) * double(particles_now);
      n -= piece;
      piece_steps = std::uint64_t(std::clamp(0.1 / std::max(per_step, 1e-9), 1.0, 2.0 * double(piece_steps)));
      report(false);
    }
  };

  if (resumed) {
    const auto engine_path = (std::filesystem::path(run.checkpoint_dir) / d.engine_file).string();
    sim = std::make_unique<Simulation>(load_engine_checkpoint(driver_file, engine_path, d));
    check_resumed_engine(driver_file, engine_path, d, c, *sim);
    remove_stale_checkpoint_files(run.checkpoint_dir, d.engine_file);
    sim->set_threads(run.threads);  // --threads of this invocation, not of the first one
    ++d.resumes;
  } else {
    d = DriverState{};
    d.rng = c.seed ^ kSedimentSeedMix;
    // deposition has no steps to report between: it runs beside the progress reports
    report(true);
    ParticleState packing;
    if (cb.progress) {
      // the reports count the discs placed and, from the rate so far, the deposition's
      // time left (a 10^7-disc case said only "time left not known yet" for minutes)
      std::atomic<std::size_t> placed{0};
      start_phase([&](SandboxProgress& p) {  // p.particles: the count being deposited
        p.phase = "depositing";
        p.deposited = placed.load(std::memory_order_relaxed);
        if (p.deposited == 0 || p.particles == 0) return;
        p.time_left_s = seconds_since(phase_start) *
                        double(p.particles - std::min(p.deposited, p.particles)) / double(p.deposited);
        p.time_left_kind = TimeLeftKind::at_least;  // settling and faulting still to come
      });
      auto job = std::async(std::launch::async,
                            [&c, &placed] { return deposit_packing(packing_options_of(c), &placed); });
      const auto poll = std::chrono::duration<double>(std::max(0.05, run.progress_interval_s));
      while (job.wait_for(poll) != std::future_status::ready) report(false);
      packing = job.get();
      // the description reads `placed`, which ends with this block: back to the plain one
      describe_phase = [](SandboxProgress& p) { p.phase = "depositing"; };
    } else {
      packing = deposit_packing(packing_options_of(c));
    }
    sim = std::make_unique<Simulation>(simulation_from_packing(c, std::move(packing), run.threads));
    d.particles_initial = sim->state().size();
  }
  particles_now = sim->state().size();
  progress_step_mark = sim->step_count();
  // the run's number of faulting steps for the time left while settling
  const std::uint64_t fault_steps_planned = total_fault_steps_of(c, sim->dt());

  auto last_checkpoint = Clock::now();
  auto save = [&] {
    if (!checkpoints) return;
    // engine file first (a new name each time), then the driver file that points to it
    // (renamed into place) with the engine's step, time and checksum, then the previous
    // engine file is removed.
    const std::string previous = d.engine_file;
    ++d.saves;
    d.engine_file = engine_file_name(d.saves);
    const auto dir = std::filesystem::path(run.checkpoint_dir);
    const std::string engine_path = (dir / d.engine_file).string();
    sim->save_checkpoint(engine_path);
    d.engine_steps = sim->step_count();
    d.engine_time_s = sim->time();
    if (!engine_checksum_of(engine_path, d.engine_checksum))
      throw std::runtime_error(engine_path + ": cannot read back the checkpoint just written");
    DriverState copy = d;
    copy.wall_time_s = d.wall_time_s + elapsed_here();
    copy.case_seed = c.seed;
    write_driver_state(copy, driver_file);
    if (!previous.empty() && previous != d.engine_file) {
      std::error_code ec;
      std::filesystem::remove(dir / previous, ec);
    }
    last_checkpoint = Clock::now();
  };
  // Periodic checkpoints and stop requests come at the same points of the control loop, so
  // the run resumed from a checkpoint written on a stop is the uninterrupted run; a stop
  // right after a periodic checkpoint does not write it again (review).
  auto checkpoint_or_stop = [&](const char* phase, double throw_m) {
    const bool stop = run.stop != nullptr && run.stop->load();
    if (checkpoints && (stop || std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
                                    c.checkpoint_interval_s))
      save();
    if (stop) throw SandboxStopped(phase, throw_m, checkpoints);
  };

  // ---- 1. settling -------------------------------------------------------------
  if (d.phase == 0) {
    SettleOptions so;
    so.kinetic_ratio = c.settling_kinetic_ratio;
    so.check_interval_s = kSettlingCheckS;
    bool settled = false;
    double chunk_start_time = sim->time();  // sim time at the start of the current chunk
    // Time left: at least the rest of the minimum settling time and every faulting step,
    // at the cost per particle-step measured now (settling may last up to its maximum, and
    // the sediment grows the particle count: neither is counted).
    start_phase([&](SandboxProgress& p) {
      p.phase = "settling";
      p.settling_time_s = d.settle_time_s + (sim->time() - chunk_start_time);
      const double cost = phase_cost_s();
      if (cost <= 0) return;
      const double settle_steps_left = std::max(0.0, min_time - p.settling_time_s) / sim->dt();
      p.time_left_s = cost * double(particles_now) * (settle_steps_left + double(fault_steps_planned));
      p.time_left_kind = TimeLeftKind::at_least;
    });
    report(true);
    while (d.settle_time_s < c.settling_max_time_s - 1e-12) {
      so.max_time_s = std::min(kSettlingChunkS, c.settling_max_time_s - d.settle_time_s);
      const std::uint64_t before = sim->step_count();
      chunk_start_time = sim->time();
      if (d.settle_time_s < min_time) {
        // step through the minimum time in whole chunks of simulated time
        const auto n = std::uint64_t(std::ceil(std::min(kSettlingChunkS, min_time - d.settle_time_s) / sim->dt()));
        advance(std::max<std::uint64_t>(1, n));
        d.settle_time_s += double(sim->step_count() - before) * sim->dt();
      } else {
        const SettleSummary s = settle(*sim, so, advance);
        d.settle_time_s += s.time_s;
        if (s.settled) settled = true;
      }
      chunk_start_time = sim->time();
      d.settling_steps += sim->step_count() - before;
      ++d.control_count;
      if (settled) break;
      report(false);
      checkpoint_or_stop("settling", 0.0);
    }
    settling_cost_s = phase_cost_s();
    // layers by depth below the settled surface
    const ParticleState& st = sim->state();
    const std::size_t n = st.size();
    std::vector<double> tops(n);
    for (std::size_t i = 0; i < n; ++i) tops[i] = st.y[i] + st.radius[i];
    // surface: mean of the column maxima over columns 4 r_max wide (walls excluded)
    const double col = 4 * c.radius_max_m;
    const int ncol = std::max(1, int(c.box_width_m / col));
    std::vector<double> colmax(ncol, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      int k = std::clamp(int(st.x[i] / col), 0, ncol - 1);
      colmax[k] = std::max(colmax[k], tops[i]);
    }
    double h = 0;
    for (double v : colmax) h += v;
    h /= double(ncol);
    d.settled_height_m = h;
    d.settled_porosity = porosity_between(st, 2 * c.radius_max_m, c.box_width_m - 2 * c.radius_max_m,
                                          2 * c.radius_max_m, h - 4 * c.radius_max_m);
    d.layer_scale = h / c.layers_thickness_m();
    std::vector<double> bottoms;  // depth of each layer's base
    double acc = 0;
    for (const auto& l : c.layers) bottoms.push_back(acc += l.thickness_m * d.layer_scale);
    for (std::size_t i = 0; i < n; ++i) {
      const double depth = h - st.y[i];
      std::size_t layer = 0;
      while (layer + 1 < c.layers.size() && depth > bottoms[layer]) ++layer;
      const double layer_top = layer == 0 ? 0.0 : bottoms[layer - 1];
      const double in_layer = std::max(0.0, depth - layer_top);
      const bool streak = c.streak_thickness_m > 0 &&
                          std::fmod(in_layer, c.streak_spacing_m) > c.streak_spacing_m - c.streak_thickness_m;
      sim->set_material(i, std::uint16_t(kFirstLayerMaterial + layer));
      sim->set_tag(i, std::uint16_t(2 * layer + (streak ? 1 : 0)));
      sim->set_velocity(i, 0.0, 0.0);
    }
    sim->reset_displacement();
    d.phase = 1;
    d.fault_start_time_s = sim->time();
    d.fault_steps = 0;
    ++d.control_count;
    // no checkpoint here: the throw-0 snapshot needs the stresses of the last step, which
    // a checkpoint does not carry (a kill before the first faulting checkpoint redoes the
    // settling, identically)
  }

  // ---- 2. faulting ---------------------------------------------------------------
  const double vx = c.fault_speed_m_s * std::cos(dip), vy = -c.fault_speed_m_s * std::sin(dip);
  const double dt = sim->dt();
  const double control_slip = c.control_throw_m / std::sin(dip);
  const std::uint64_t steps_per_control =
      std::max<std::uint64_t>(1, std::uint64_t(std::llround(control_slip / c.fault_speed_m_s / dt)));
  const std::uint64_t total_fault_steps = total_fault_steps_of(c, dt);
  const double solid_fraction = 1.0 - d.settled_porosity;
  const double tc = source_layer >= 0 ? c.layers[source_layer].thickness_m * d.layer_scale
                                      : c.layers[c.layers.size() / 2].thickness_m * d.layer_scale;
  auto slip_now = [&] { return double(d.fault_steps) * dt * c.fault_speed_m_s; };

  auto take_snapshot = [&](std::size_t index) {
    const double slip = slip_now();
    const ParticleState& st = sim->state();
    auto mask = source_mask_of(st, source_layer);
    SandboxSnapshotStats stats = measure_sandbox_state(c, st, slip, tc, d.settled_height_m, d.settled_porosity);
    if (cb.snapshot) {
      SandboxSnapshot snap;
      snap.state = &st;
      snap.walls = &sim->walls();
      snap.source_mask = &mask;
      snap.config = &c;
      snap.index = index;
      snap.stats = stats;
      cb.snapshot(snap);
    }
    SandboxSnapshotStats kept = stats;
    kept.active_trace.clear();
    kept.smear.trace.clear();
    kept.smear.profile.clear();
    return kept;
  };

  if (d.phase == 1) {
    sim->set_wall_velocity(kHangingBase, vx, vy);
    sim->set_wall_velocity(kRightWall, vx, vy);
    const std::uint64_t steps0 = d.fault_steps;
    const double particles0 = double(particles_now);  // at the start of this invocation
    // Time left: the cost of a step grows with the particle count (hanging-wall sediment),
    // so it is the time per particle-step so far (snapshots excluded) × the remaining steps
    // × the mean count expected over them, the count extrapolated linearly in steps from
    // its growth so far, plus the snapshots left at the mean time of those taken. Before a
    // faulting step is measured it is a lower bound from the settling's cost per
    // particle-step (unknown when this invocation did not settle either).
    start_phase([&](SandboxProgress& p) {
      p.phase = "faulting";
      const std::uint64_t fault_steps_now =
          std::min(total_fault_steps, sim->step_count() - d.settling_steps);  // mid control step too
      p.throw_m = throw_after(c, fault_steps_now, dt);
      double cost = phase_cost_s();
      p.time_left_kind = TimeLeftKind::estimate;
      if (cost <= 0) {
        cost = settling_cost_s;
        p.time_left_kind = TimeLeftKind::at_least;
      }
      if (cost <= 0) {
        p.time_left_kind = TimeLeftKind::unknown;
        return;
      }
      const std::size_t snapshots_left = c.snapshot_throws_m.size() - std::size_t(d.next_snapshot);
      if (snapshots_left > 0 && snapshots_timed == 0) p.time_left_kind = TimeLeftKind::at_least;
      const double snapshots_left_s =
          snapshots_timed > 0 ? double(snapshots_left) * snapshot_wall_s / double(snapshots_timed) : 0.0;
      const double done = double(fault_steps_now - std::min(fault_steps_now, steps0));
      const double remaining = double(total_fault_steps - fault_steps_now);
      const double n_now = double(particles_now);
      const double growth_per_step = done > 0 ? (n_now - particles0) / done : 0.0;
      const double mean_count_left = n_now + 0.5 * std::max(0.0, growth_per_step) * remaining;
      p.time_left_s = cost * remaining * mean_count_left + snapshots_left_s;
    });
    report(true);
    SplitMix64 rng{d.rng};
    while (true) {
      // snapshots due at this throw
      while (d.next_snapshot < snapshots_due_at(c, throw_after(c, d.fault_steps, dt))) {
        const auto snapshot_start = Clock::now();
        d.snapshots.push_back(take_snapshot(d.next_snapshot));
        ++d.next_snapshot;
        const double w = seconds_since(snapshot_start);
        snapshot_wall_s += w;
        phase_snapshot_wall_s += w;
        ++snapshots_timed;
      }
      if (d.fault_steps >= total_fault_steps) break;
      // Checkpoint (and stop) here, after the snapshots due at this throw: a snapshot reads
      // the stresses of the last step, which a checkpoint does not carry, so none may be due
      // on a resume. At the end of the loop body a snapshot is due whenever the step was cut
      // short to land on one, which with snapshots closer than control_throw_m is every
      // step, and a stop request then waited for the end of the run (review).
      if (d.fault_steps > steps0) checkpoint_or_stop("faulting", throw_after(c, d.fault_steps, dt));
      std::uint64_t n = std::min(steps_per_control, total_fault_steps - d.fault_steps);
      if (d.next_snapshot < c.snapshot_throws_m.size()) {  // land exactly on the next snapshot
        const auto snap_step = std::uint64_t(std::ceil(
            c.snapshot_throws_m[d.next_snapshot] / std::sin(dip) / c.fault_speed_m_s / dt - 1e-9));
        if (snap_step > d.fault_steps) n = std::min(n, snap_step - d.fault_steps);
      }
      advance(n);
      particles_now = sim->state().size();
      d.fault_steps += n;
      ++d.control_count;
      const double slip = slip_now();
      // remove strays far outside the box
      sim->remove_outside(-0.1 * c.box_width_m, c.box_width_m + slip * std::cos(dip) + 0.1 * c.box_width_m,
                          -slip * std::sin(dip) - 0.1 * c.box_height_m - 4 * c.radius_max_m,
                          c.box_height_m + c.target_throw_m + c.box_height_m);
      // sedimentation: columns sunk more than 2 r_max below the settled surface
      if (c.sedimentation) {
        const ParticleState& st = sim->state();
        const double col = 2 * c.radius_max_m;
        const double x_right = c.box_width_m + slip * std::cos(dip);
        const int ncol = int(std::floor(x_right / col));
        std::vector<double> colmax(ncol + 2, -1e9), colvx(ncol + 2, 0.0), colvy(ncol + 2, 0.0);
        for (std::size_t i = 0; i < st.size(); ++i) {
          int k = int(std::floor(st.x[i] / col)) + 1;
          if (k < 1 || k > ncol) continue;
          if (st.y[i] + st.radius[i] > colmax[k]) {
            colmax[k] = st.y[i] + st.radius[i];
            colvx[k] = st.vx[i];
            colvy[k] = st.vy[i];
          }
        }
        colmax[0] = colmax[1];
        colmax[ncol + 1] = colmax[ncol];
        const double h = d.settled_height_m;
        const double throw_now = slip * std::sin(dip);
        const bool streak = c.streak_thickness_m > 0 &&
                            std::fmod(throw_now, c.streak_spacing_m) > c.streak_spacing_m - c.streak_thickness_m;
        const auto tag = std::uint16_t(2 * c.layers.size() + (streak ? 1 : 0));
        for (int k = 1; k <= ncol; ++k) {
          if (colmax[k] < -1e8 || colmax[k] > h - 2 * c.radius_max_m) continue;
          // fill the deficit of this column with a vertical stack of discs
          const double deficit_area = (h - colmax[k]) * col * solid_fraction;
          double y = std::max({colmax[k - 1], colmax[k], colmax[k + 1]}) + 0.25 * c.radius_max_m;
          double added = 0;
          const double xc = (k - 0.5) * col;
          // a stack of small discs is thin: cap its top at 2 r_max above the target level
          // (the rest of the deficit is filled at later control steps)
          while (added < deficit_area && y < h + 2 * c.radius_max_m) {
            const double r = draw_radius(c, rng);
            y += r;
            // new grains move with the surface they land on (no free fall at g/density_scaling)
            sim->add_particle(xc, y, r, kFirstLayerMaterial, tag, colvx[k], colvy[k]);
            y += r + 0.05 * c.radius_min_m;
            added += kPi * r * r;
          }
        }
        d.rng = rng.s;
      }
      particles_now = sim->state().size();
      report(false);
    }
    d.phase = 2;
    d.rng = rng.s;
  }

  // ---- 3. measurement ------------------------------------------------------------
  SandboxResult r;
  const double slip = slip_now();
  r.throw_m = slip * std::sin(dip);
  const ParticleState& st = sim->state();
  r.final_stats = measure_sandbox_state(c, st, slip, tc, d.settled_height_m, d.settled_porosity);
  r.smear = r.final_stats.smear;
  r.final_stats.smear.trace.clear();
  r.final_stats.active_trace.clear();
  r.final_stats.smear.profile.clear();
  r.clay_thickness_m = tc;
  for (const auto& l : c.layers) {
    if (l.lithology == Lithology::clay) r.phi_clay_deg = l.friction_angle_deg;
    else r.phi_sand_deg = std::max(r.phi_sand_deg, l.friction_angle_deg);
  }
  if (source_layer >= 0 && c.layers[source_layer].lithology == Lithology::sand)
    r.phi_clay_deg = c.layers[source_layer].friction_angle_deg;  // pure-sand reference
  r.particles = st.size();
  r.particles_initial = d.particles_initial;
  r.dt_s = dt;
  r.steps = sim->step_count();
  r.settling_steps = d.settling_steps;
  r.settled_porosity = d.settled_porosity;
  r.settled_height_m = d.settled_height_m;
  r.layer_scale = d.layer_scale;
  // inertial number I = γ̇ d √(ρ_inertial / p) (GDR MiDi 2004), γ̇ = v / w in the fault zone
  double rmean = 0;
  for (std::size_t i = 0; i < st.size(); ++i) rmean += st.radius[i];
  rmean /= double(std::max<std::size_t>(1, st.size()));
  double zone = 0;
  for (const auto& s : r.smear.profile) zone += s.zone_width_m;
  zone = r.smear.profile.empty() ? 20 * rmean : std::max(4 * rmean, zone / r.smear.profile.size());
  const double p_mid = c.density_kg_m3 * kGravity * solid_fraction * 0.5 * d.settled_height_m;
  r.inertial_number = (c.fault_speed_m_s / zone) * 2 * rmean *
                      std::sqrt(c.density_kg_m3 * c.engine.density_scaling / std::max(p_mid, 1e-9));
  r.wall_time_s = d.wall_time_s + elapsed_here();
  r.resumes = d.resumes;
  r.snapshots = d.snapshots;
  particles_now = st.size();
  start_phase([&](SandboxProgress& p) {
    p.phase = "done";
    p.throw_m = r.throw_m;
    p.time_left_s = 0;
    p.time_left_kind = TimeLeftKind::estimate;
  });
  report(true);
  return r;
}

}  // namespace smear::sdem
