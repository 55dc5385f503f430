// The paper's sandbox fault experiment on the SDEM engine (sandbox.hpp; SDEM.md §2).
#include "smear/sdem/sandbox.hpp"
#include "splitmix.hpp"

#include "smear/sdem/deposition.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace smear::sdem {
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
struct DriverState {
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
  std::vector<SandboxSnapshotStats> snapshots;
};

std::string hexd(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}
double parse_hexd(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

void write_driver_state(const DriverState& d, const std::string& path) {
  std::ostringstream o;
  o << "sandbox-driver 1\n";
  o << "phase " << d.phase << "\nsettle_time_s " << hexd(d.settle_time_s) << "\nsettling_steps "
    << d.settling_steps << "\nsettled_height_m " << hexd(d.settled_height_m)
    << "\nsettled_porosity " << hexd(d.settled_porosity) << "\nlayer_scale " << hexd(d.layer_scale)
    << "\nparticles_initial " << d.particles_initial << "\nfault_start_time_s "
    << hexd(d.fault_start_time_s) << "\nfault_steps " << d.fault_steps << "\nnext_snapshot "
    << d.next_snapshot << "\nrng " << d.rng << "\nwall_time_s " << hexd(d.wall_time_s)
    << "\nresumes " << d.resumes << "\ncontrol_count " << d.control_count << "\nsaves " << d.saves << "\nengine_file "
    << d.engine_file << "\n";
  for (const auto& s : d.snapshots) {
    o << "snapshot " << hexd(s.throw_m) << ' ' << s.particles << ' ' << hexd(s.clay_fault_zone_p_pa)
      << ' ' << hexd(s.clay_far_p_pa) << ' ' << hexd(s.sand_fault_zone_p_pa) << ' '
      << hexd(s.sand_far_p_pa) << ' ' << hexd(s.sand_fault_zone_porosity) << ' '
      << hexd(s.sand_far_porosity) << ' ' << hexd(s.footwall_bed_near_thickness_m) << ' '
      << hexd(s.footwall_bed_far_thickness_m) << ' ' << int(s.smear.status) << ' '
      << hexd(s.smear.fault_trace_length_m) << ' ' << hexd(s.smear.thickness_mean_m) << ' '
      << hexd(s.smear.thickness_min_m) << ' ' << int(s.smear.continuous) << ' '
      << hexd(s.clay_fault_zone_p_norm) << ' ' << hexd(s.clay_far_p_norm) << ' '
      << hexd(s.sand_fault_zone_p_norm) << ' ' << hexd(s.sand_far_p_norm) << "\n";
  }
  o << "end\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << o.str();
    f.flush();
    if (!f) throw std::runtime_error(tmp + ": cannot write the driver checkpoint");
  }
  std::filesystem::rename(tmp, path);
}

bool read_driver_state(const std::string& path, DriverState& d) {
  std::ifstream f(path);
  if (!f) return false;
  std::string key;
  int version = 0;
  if (!(f >> key >> version) || key != "sandbox-driver" || version != 1)
    throw std::runtime_error(path + ": not a sandbox driver checkpoint");
  bool ended = false;
  while (f >> key) {
    std::string v;
    if (key == "end") {
      ended = true;
      break;
    }
    if (key == "snapshot") {
      SandboxSnapshotStats s;
      std::string t[14];
      int status = 0, cont = 0;
      std::string line;
      std::getline(f, line);
      std::istringstream ls(line);
      ls >> t[0] >> s.particles >> t[1] >> t[2] >> t[3] >> t[4] >> t[5] >> t[6] >> t[7] >> t[8] >>
          status >> t[9] >> t[10] >> t[11] >> cont;
      std::string nrm[4];
      if (ls >> nrm[0] >> nrm[1] >> nrm[2] >> nrm[3]) {  // absent in files from before they existed
        s.clay_fault_zone_p_norm = parse_hexd(nrm[0]);
        s.clay_far_p_norm = parse_hexd(nrm[1]);
        s.sand_fault_zone_p_norm = parse_hexd(nrm[2]);
        s.sand_far_p_norm = parse_hexd(nrm[3]);
      }
      s.throw_m = parse_hexd(t[0]);
      s.clay_fault_zone_p_pa = parse_hexd(t[1]);
      s.clay_far_p_pa = parse_hexd(t[2]);
      s.sand_fault_zone_p_pa = parse_hexd(t[3]);
      s.sand_far_p_pa = parse_hexd(t[4]);
      s.sand_fault_zone_porosity = parse_hexd(t[5]);
      s.sand_far_porosity = parse_hexd(t[6]);
      s.footwall_bed_near_thickness_m = parse_hexd(t[7]);
      s.footwall_bed_far_thickness_m = parse_hexd(t[8]);
      s.smear.status = SmearStatus(status);
      s.smear.fault_trace_length_m = parse_hexd(t[9]);
      s.smear.thickness_mean_m = parse_hexd(t[10]);
      s.smear.thickness_min_m = parse_hexd(t[11]);
      s.smear.continuous = cont != 0;
      d.snapshots.push_back(s);
      continue;
    }
    f >> v;
    if (key == "phase") d.phase = std::stoi(v);
    else if (key == "settle_time_s") d.settle_time_s = parse_hexd(v);
    else if (key == "settling_steps") d.settling_steps = std::stoull(v);
    else if (key == "settled_height_m") d.settled_height_m = parse_hexd(v);
    else if (key == "settled_porosity") d.settled_porosity = parse_hexd(v);
    else if (key == "layer_scale") d.layer_scale = parse_hexd(v);
    else if (key == "particles_initial") d.particles_initial = std::stoull(v);
    else if (key == "fault_start_time_s") d.fault_start_time_s = parse_hexd(v);
    else if (key == "fault_steps") d.fault_steps = std::stoull(v);
    else if (key == "next_snapshot") d.next_snapshot = std::stoull(v);
    else if (key == "rng") d.rng = std::stoull(v);
    else if (key == "wall_time_s") d.wall_time_s = parse_hexd(v);
    else if (key == "resumes") d.resumes = std::stoull(v);
    else if (key == "control_count") d.control_count = std::stoull(v);
    else if (key == "saves") d.saves = std::stoull(v);
    else if (key == "engine_file") d.engine_file = v;
  }
  if (!ended) throw std::runtime_error(path + ": truncated sandbox driver checkpoint");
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
  const double a = radius_min_m, b = radius_max_m;
  if (size_distribution == SizeDistribution::uniform || a == b)
    return kPi * (a * a + a * b + b * b) / 3.0;
  return kPi * a * b;  // <r²> = (b − a)/(1/a − 1/b) = a·b for n(r) ∝ r⁻²
}

std::vector<std::uint8_t> source_mask_of(const ParticleState& s, int source_layer) {
  std::vector<std::uint8_t> m(s.size(), 0);
  if (source_layer < 0) return m;
  for (std::size_t i = 0; i < s.size(); ++i) m[i] = layer_of_tag(s.tag[i]) == source_layer;
  return m;
}

Simulation sandbox_initial_simulation(const SandboxCase& c, int threads) {
  validate_case(c);
  const double dip = c.fault_dip_deg * kPi / 180.0;
  PackingOptions po;
  po.box_width_m = c.box_width_m;
  po.fill_height_m = c.box_height_m;
  po.target_count = c.target_count;
  po.radius_min_m = c.radius_min_m;
  po.radius_max_m = c.radius_max_m;
  po.distribution = c.size_distribution;
  po.material = kSettlingMaterial;
  po.seed = c.seed;
  ParticleState packing = deposit_packing(po);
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

SandboxResult run_sandbox(const SandboxCase& c, const SandboxRunOptions& run,
                          const SandboxCallbacks& cb) {
  validate_case(c);
  const auto wall_start = Clock::now();
  const double dip = c.fault_dip_deg * kPi / 180.0;
  const double target_slip = c.target_throw_m / std::sin(dip);
  const int source_layer = c.source_layer();
  const bool checkpoints = !run.checkpoint_dir.empty();
  const std::string driver_file =
      checkpoints ? (std::filesystem::path(run.checkpoint_dir) / "driver.txt").string() : "";
  if (checkpoints) std::filesystem::create_directories(run.checkpoint_dir);

  DriverState d;
  std::unique_ptr<Simulation> sim;
  bool resumed = false;
  if (checkpoints && run.resume && read_driver_state(driver_file, d)) {
    const auto engine_path = std::filesystem::path(run.checkpoint_dir) / d.engine_file;
    sim = std::make_unique<Simulation>(Simulation::load_checkpoint(engine_path.string()));
    sim->set_threads(run.threads);  // --threads of this invocation, not of the first one
    ++d.resumes;
    resumed = true;
  } else {
    d = DriverState{};
    d.rng = c.seed ^ 0x5EDD1A7E5EDD1A7EULL;
    sim = std::make_unique<Simulation>(sandbox_initial_simulation(c, run.threads));
    d.particles_initial = sim->state().size();
  }

  double progress_wall_mark = 0, progress_step_mark = double(sim->step_count());
  auto last_progress = Clock::now();
  auto last_checkpoint = Clock::now();
  auto elapsed_here = [&] { return std::chrono::duration<double>(Clock::now() - wall_start).count(); };
  auto save = [&] {
    if (!checkpoints) return;
    // engine file first (a new name each time), then the driver file that points to it
    // (renamed into place), then the previous engine file is removed.
    const std::string previous = d.engine_file;
    ++d.saves;
    d.engine_file = "engine-" + std::to_string(d.saves) + ".ckpt";
    const auto dir = std::filesystem::path(run.checkpoint_dir);
    sim->save_checkpoint((dir / d.engine_file).string());
    DriverState copy = d;
    copy.wall_time_s = d.wall_time_s + elapsed_here();
    write_driver_state(copy, driver_file);
    if (!previous.empty() && previous != d.engine_file) {
      std::error_code ec;
      std::filesystem::remove(dir / previous, ec);
    }
    last_checkpoint = Clock::now();
  };
  auto maybe_checkpoint = [&] {
    if (checkpoints &&
        std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >= c.checkpoint_interval_s)
      save();
  };
  auto report = [&](const std::string& phase, double slip, double frac_done_phase_rate, bool force) {
    if (!cb.progress) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_progress).count();
    if (!force && since < run.progress_interval_s) return;
    SandboxProgress p;
    p.phase = phase;
    p.throw_m = slip * std::sin(dip);
    p.target_throw_m = c.target_throw_m;
    p.sim_time_s = sim->time();
    p.steps = sim->step_count();
    p.particles = sim->state().size();
    const double here = elapsed_here();
    p.steps_per_s = since > 0 ? (double(sim->step_count()) - progress_step_mark) / since : 0;
    p.time_left_s = frac_done_phase_rate;
    (void)progress_wall_mark;
    progress_wall_mark = here;
    progress_step_mark = double(sim->step_count());
    last_progress = now;
    cb.progress(p);
  };

  // ---- 1. settling -------------------------------------------------------------
  if (d.phase == 0) {
    const double chunk = 0.1;
    SettleOptions so;
    so.kinetic_ratio = c.settling_kinetic_ratio;
    so.check_interval_s = 0.01;
    bool settled = false;
    const auto t0 = Clock::now();
    const double sim0 = d.settle_time_s;
    // The packing starts at rest, so "static" only counts once gravity has loaded the
    // column: after settling_min_time_s (0 = 12 H / c, c = √(kn / (ρ·density_scaling)) the
    // compressional wave speed, i.e. three round trips of a wave through the column).
    const double wave_speed =
        std::sqrt(c.normal_stiffness_pa / (c.density_kg_m3 * c.engine.density_scaling));
    const double min_time = std::min(c.settling_max_time_s, c.settling_min_time_s > 0
                                                                ? c.settling_min_time_s
                                                                : 12.0 * c.box_height_m / wave_speed);
    while (d.settle_time_s < c.settling_max_time_s - 1e-12) {
      so.max_time_s = std::min(chunk, c.settling_max_time_s - d.settle_time_s);
      const std::uint64_t before = sim->step_count();
      if (d.settle_time_s < min_time) {
        // step through the minimum time in whole chunks of simulated time
        const auto n = std::uint64_t(std::ceil(std::min(chunk, min_time - d.settle_time_s) / sim->dt()));
        sim->step(std::max<std::uint64_t>(1, n));
        d.settle_time_s += double(sim->step_count() - before) * sim->dt();
      } else {
        SettleSummary s = settle(*sim, so);
        d.settle_time_s += s.time_s;
        if (s.settled) settled = true;
      }
      d.settling_steps += sim->step_count() - before;
      ++d.control_count;
      if (settled) break;
      const double rate = (d.settle_time_s - sim0) /
                          std::max(1e-9, std::chrono::duration<double>(Clock::now() - t0).count());
      report("settling", 0, (c.settling_max_time_s - d.settle_time_s) / std::max(rate, 1e-12), false);
      maybe_checkpoint();
    }
    (void)settled;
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
  const std::uint64_t total_fault_steps =
      std::uint64_t(std::ceil(target_slip / c.fault_speed_m_s / dt - 1e-9));
  const double solid_fraction = 1.0 - d.settled_porosity;
  const double tc = source_layer >= 0 ? c.layers[source_layer].thickness_m * d.layer_scale
                                      : c.layers[c.layers.size() / 2].thickness_m * d.layer_scale;
  auto slip_now = [&] { return double(d.fault_steps) * dt * c.fault_speed_m_s; };

  auto take_snapshot = [&](std::size_t index) {
    const double slip = slip_now();
    const ParticleState& st = sim->state();
    auto mask = source_mask_of(st, source_layer);
    SandboxSnapshotStats stats;
    stats.throw_m = slip * std::sin(dip);
    stats.particles = st.size();
    FaultHint hint{slip * std::cos(dip), -slip * std::sin(dip), tc};
    stats.smear = measure_smear(st, mask, hint, c.measurement);
    fault_zone_stats(c, st, mask, slip, d.settled_height_m, solid_fraction, stats);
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
    kept.smear.trace.clear();
    kept.smear.profile.clear();
    return kept;
  };

  if (d.phase == 1) {
    sim->set_wall_velocity(kHangingBase, vx, vy);
    sim->set_wall_velocity(kRightWall, vx, vy);
    const auto t0 = Clock::now();
    const std::uint64_t steps0 = d.fault_steps;
    const double particles0 = double(sim->state().size());  // at the start of this invocation
    double particle_steps_here = 0;
    SplitMix64 rng{d.rng};
    while (true) {
      // snapshots due at this throw
      while (d.next_snapshot < c.snapshot_throws_m.size() &&
             slip_now() * std::sin(dip) >= c.snapshot_throws_m[d.next_snapshot] - 1e-9) {
        d.snapshots.push_back(take_snapshot(d.next_snapshot));
        ++d.next_snapshot;
      }
      if (d.fault_steps >= total_fault_steps) break;
      std::uint64_t n = std::min(steps_per_control, total_fault_steps - d.fault_steps);
      if (d.next_snapshot < c.snapshot_throws_m.size()) {  // land exactly on the next snapshot
        const auto snap_step = std::uint64_t(std::ceil(
            c.snapshot_throws_m[d.next_snapshot] / std::sin(dip) / c.fault_speed_m_s / dt - 1e-9));
        if (snap_step > d.fault_steps) n = std::min(n, snap_step - d.fault_steps);
      }
      sim->step(n);
      particle_steps_here += double(n) * double(sim->state().size());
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
      // Time left: the cost of a step grows with the particle count (hanging-wall sediment),
      // so it is the time per particle-step so far × the remaining steps × the mean count
      // expected over them, the count extrapolated linearly in steps from its growth so far.
      const double done = double(d.fault_steps - steps0);
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      const double remaining = double(total_fault_steps - d.fault_steps);
      const double n_now = double(sim->state().size());
      const double growth_per_step = done > 0 ? (n_now - particles0) / done : 0.0;
      const double mean_count_left = n_now + 0.5 * std::max(0.0, growth_per_step) * remaining;
      const double left =
          particle_steps_here > 0 ? el / particle_steps_here * remaining * mean_count_left : 0;
      report("faulting", slip, left, false);
      // never checkpoint where a snapshot is due next: it reads the stresses of the last
      // step, which a checkpoint does not carry
      const bool snapshot_due =
          d.next_snapshot < c.snapshot_throws_m.size() &&
          slip_now() * std::sin(dip) >= c.snapshot_throws_m[d.next_snapshot] - 1e-9;
      if (!snapshot_due && d.fault_steps < total_fault_steps) maybe_checkpoint();
    }
    d.phase = 2;
    d.rng = rng.s;
  }

  // ---- 3. measurement ------------------------------------------------------------
  SandboxResult r;
  const double slip = slip_now();
  r.throw_m = slip * std::sin(dip);
  const ParticleState& st = sim->state();
  auto mask = source_mask_of(st, source_layer);
  FaultHint hint{slip * std::cos(dip), -slip * std::sin(dip), tc};
  r.smear = measure_smear(st, mask, hint, c.measurement);
  r.final_stats.throw_m = r.throw_m;
  r.final_stats.particles = st.size();
  r.final_stats.smear = r.smear;
  fault_zone_stats(c, st, mask, slip, d.settled_height_m, solid_fraction, r.final_stats);
  r.final_stats.smear.trace.clear();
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
  (void)resumed;
  report("done", slip, 0, true);
  return r;
}

}  // namespace smear::sdem
