// The paper's sandbox fault experiment (Egholm et al., "The mechanics of clay smearing
// along faults", section "Computational modeling", Fig. 2A; docs/design/SDEM.md §2) as a plain run
// configuration, and the driver that runs it on the SDEM engine.
//
// Geometry: a 2D box, x to the right, y up, the base at y = 0. The basement fault starts
// at (fault_x_m, 0). The footwall is the left block; the hanging wall (the right part of
// the base and the right side wall) moves down-dip, direction (cos dip, −sin dip), at
// fault_speed_m_s. Throw is the vertical offset of the basement block,
// throw = slip · sin(dip). The footwall basement block has a fixed face from
// (fault_x_m, 0) dipping `fault_dip_deg` under the hanging wall, which the moving base
// slides past.
//
// Run: (1) a seeded polydisperse packing settles under gravity with φ = 5°, c = 0
// (settling_*); (2) layers are assigned by depth below the settled surface (thicknesses
// rescaled to the settled height), each layer its own material, streak tags every
// streak_spacing_m; (3) the basement moves until target_throw_m, with sedimentation on
// the hanging wall keeping the surface at its settled height; snapshots at
// snapshot_throws_m; (4) the smear is measured (smear_measurement.hpp).
//
// Nothing here knows JSON: cli/support/sdem_case.{hpp,cpp} fills SandboxCase from CASE.json
// (docs/sdem-cases.md).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "smear/sdem/packing.hpp"
#include "smear/sdem/simulation.hpp"
#include "smear/sdem/smear_measurement.hpp"
#include "smear/sdem/state.hpp"

namespace smear::sdem {

enum class Lithology { sand, clay };

/// One layer of the sandbox, listed top to bottom. Units SI, angles in degrees.
struct SandboxLayer {
  std::string name;
  Lithology lithology = Lithology::sand;
  double thickness_m = 0.1;
  double friction_angle_deg = 35.0;
  double cohesion_pa = 100.0;
  /// Drawn in the clay colour (the paper's red layer, also in the pure-sand model) and
  /// taken as the source bed by the smear measurement. Default: lithology == clay.
  bool marker = false;
};

/// Every number of docs/design/SDEM.md §2. The defaults are the paper's geometry, particles
/// and layer strengths; they are not the `paper` preset (data/cases/paper.json sets its own,
/// e.g. kn = 10⁶ against 2·10⁶ here). A CASE.json read by the CLI's loader
/// (cli/support/sdem_case.cpp, docs/sdem-cases.md) has its own documented defaults where
/// they differ: a layer's cohesion_pa 0 (100 here) and base_friction_deg the lowest layer's
/// friction angle (35° here).
struct SandboxCase {
  std::string name = "paper";
  double box_width_m = 0.60;
  double box_height_m = 0.30;  ///< height the settled packing fills [m]
  // particles
  double radius_min_m = 0.0002;
  double radius_max_m = 0.0020;
  SizeDistribution size_distribution = SizeDistribution::inverse_square;
  std::size_t target_count = 120000;
  double density_kg_m3 = 3000.0;
  std::uint64_t seed = 1;
  // settling (paper: φ = 5°, c = 0 for all particles, "until static")
  double settling_friction_deg = 5.0;
  double settling_cohesion_pa = 0.0;
  double settling_max_time_s = 4.0;
  double settling_min_time_s = 0.0;     ///< 0 = 12·H/c (c = √(kn/ρ_inertial)); see sandbox.cpp
  double settling_kinetic_ratio = 1e-6;
  // layers, top to bottom
  std::vector<SandboxLayer> layers;
  // streaks (colour only)
  double streak_spacing_m = 0.02;
  double streak_thickness_m = 0.004;
  // basement fault
  double fault_x_m = 0.30;
  double fault_dip_deg = 65.0;
  double fault_speed_m_s = 0.01;
  double target_throw_m = 0.42;
  double base_friction_deg = 35.0;  ///< base: "the friction properties of sand"
  bool sedimentation = true;
  std::vector<double> snapshot_throws_m{0.0, 0.05, 0.20, 0.42};
  double checkpoint_interval_s = 60.0;  ///< wall-clock seconds between checkpoints
  // engine
  SimulationOptions engine;              ///< time step, damping, regulation, density scaling
  double normal_stiffness_pa = 2.0e6;    ///< contact kn [N/m per m]
  double tangential_stiffness_ratio = 0.5;
  /// Control interval of the driver (sedimentation, snapshots, progress, checkpoints):
  /// every this much throw [m]. Runs are reproducible for a fixed value.
  double control_throw_m = 0.0005;
  // measurement
  SmearMeasurementOptions measurement;

  /// Index of the source ("clay"/marker) layer in `layers`, or -1.
  int source_layer() const;
  double layers_thickness_m() const;
  /// Expected disc area π⟨r²⟩ [m²] of the size distribution (uniform: π(a² + ab + b²)/3,
  /// number density ∝ r⁻²: π·a·b, with a, b = r_min, r_max) (for docs/checks).
  double mean_disc_area_m2() const;
};

/// How much a progress report's time left says.
enum class TimeLeftKind {
  unknown,   ///< nothing measured yet (deposition, the first moments of a resumed run)
  at_least,  ///< the work known to remain at the cost per particle-step measured so far,
             ///< without the work not known in advance: while settling, the rest of its
             ///< minimum time and every faulting step (settling may last up to its maximum,
             ///< the sediment grows the particle count, snapshots take time); at the start
             ///< of faulting, before a faulting step is measured, the same from settling
  estimate,  ///< the measured cost per particle-step × the work left, snapshots included
};

/// Where a run stands (progress callback). Reports come from the wall clock, every
/// SandboxRunOptions::progress_interval_s, in every phase, and always at a phase change.
struct SandboxProgress {
  std::string phase;       ///< "depositing" | "settling" | "faulting" | "done"
  double throw_m = 0;
  double target_throw_m = 0;
  double sim_time_s = 0;
  double settling_time_s = 0;      ///< simulated settling time so far
  double settling_min_time_s = 0;  ///< settling lasts at least this long (simulated) ...
  double settling_max_time_s = 0;  ///< ... and at most this long
  std::uint64_t steps = 0;
  double steps_per_s = 0;  ///< over the last progress interval
  /// Wall-clock seconds left for the whole run (this phase and all that follow), never
  /// negative; what it means is time_left_kind (0 and `unknown` when nothing is measured).
  double time_left_s = 0;
  TimeLeftKind time_left_kind = TimeLeftKind::unknown;
  double wall_time_s = 0;  ///< wall-clock seconds of this process so far
  std::size_t particles = 0;  ///< while depositing: the number of discs being deposited
  std::size_t deposited = 0;  ///< while depositing: how many of them are placed so far
};

/// Statistics at one snapshot (Fig. 2 stages; Fig. 3B clay pressure vs sand dilation).
struct SandboxSnapshotStats {
  double throw_m = 0;
  std::size_t particles = 0;
  double clay_fault_zone_p_pa = 0;   ///< mean p of source-bed particles within the fault zone
  double clay_far_p_pa = 0;          ///< ... of source-bed particles away from the fault
  double sand_fault_zone_p_pa = 0;   ///< mean p of sand particles within the fault zone
  double sand_far_p_pa = 0;
  /// The same means of p / p_lith, p_lith = ρ g (1 − n) (h − y) the lithostatic mean stress
  /// scale at the particle's depth below the settled surface h (particles deeper than 2 r_max):
  /// removes the depth effect of clay dragged down the fault (Fig. 3B compares pressures).
  double clay_fault_zone_p_norm = 0, clay_far_p_norm = 0;
  double sand_fault_zone_p_norm = 0, sand_far_p_norm = 0;
  double sand_fault_zone_porosity = 0;  ///< porosity of the fault zone in the sand
  double sand_far_porosity = 0;
  double footwall_bed_near_thickness_m = 0;  ///< source bed thickness in the footwall next to the fault
  double footwall_bed_far_thickness_m = 0;   ///< ... far from it
  /// The fault's dip through each layer (fault_dip_by_layer; one entry per layer of the
  /// case, top to bottom), Eq. 3 predicting 45° + φ/2 of the layer: `fault_dips` along the
  /// trace of the cumulative displacement (smear.trace: where the offset is),
  /// `active_fault_dips` along the trace of the present velocity (active_trace: the same
  /// split of each row with the particles' velocity over the basement's, i.e. the plane
  /// that is slipping now).
  std::vector<LayerFaultDip> fault_dips, active_fault_dips;
  std::vector<TracePoint> active_trace;  ///< handed to the snapshot callback, not kept
  SmearMeasurement smear;
};

/// A snapshot handed to the writers (VTK/PNG live in the CLI).
struct SandboxSnapshot {
  const ParticleState* state = nullptr;
  const std::vector<Wall>* walls = nullptr;
  const std::vector<std::uint8_t>* source_mask = nullptr;
  const SandboxCase* config = nullptr;
  std::size_t index = 0;   ///< position in snapshot_throws_m
  SandboxSnapshotStats stats;
};

struct SandboxRunOptions {
  std::string checkpoint_dir;  ///< empty = no checkpoints
  bool resume = false;         ///< continue from checkpoint_dir's latest checkpoint
  int threads = 0;             ///< 0 = OpenMP default
  double progress_interval_s = 2.0;  ///< wall-clock seconds between progress callbacks
  /// A stop request, read at each control step where a checkpoint may be taken (each
  /// settling chunk, each faulting control interval not followed by a snapshot). When it
  /// reads true the driver writes a checkpoint (if checkpoint_dir is set) and throws
  /// SandboxStopped; a run resumed from that checkpoint ends as the uninterrupted one would.
  /// May be set from a signal handler (std::atomic<bool> is lock-free here). Null: never.
  const std::atomic<bool>* stop = nullptr;
};

struct SandboxCallbacks {
  std::function<void(const SandboxProgress&)> progress;
  std::function<void(const SandboxSnapshot&)> snapshot;
};

struct SandboxResult {
  double throw_m = 0;
  SmearMeasurement smear;
  double clay_thickness_m = 0;   ///< source bed thickness after rescaling to the settled height
  double phi_clay_deg = 0, phi_sand_deg = 0;
  std::size_t particles = 0;     ///< at the end (sediment included)
  std::size_t particles_initial = 0;
  double dt_s = 0;
  std::uint64_t steps = 0;       ///< engine steps, settling included
  std::uint64_t settling_steps = 0;
  double settled_porosity = 0;
  double settled_height_m = 0;
  double layer_scale = 1;        ///< settled height / Σ layer thickness
  double inertial_number = 0;    ///< I = γ̇ d̄ √(ρ_inertial / p) in the fault zone (estimate)
  double wall_time_s = 0;        ///< this process, summed over resumes
  std::uint64_t resumes = 0;
  std::vector<SandboxSnapshotStats> snapshots;
  SandboxSnapshotStats final_stats;  ///< the statistics of the final state
};

/// A checkpoint that cannot be resumed from: the driver state (driver.txt) or the engine
/// checkpoint it names is unreadable, corrupt, out of range, inconsistent with the case or
/// with each other. The message names the file and what is wrong with it.
class SandboxCheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped on request (SandboxRunOptions::stop) at a control step: the phase it was
/// in ("settling" or "faulting"), the throw reached [m] (0 while settling), and whether a
/// checkpoint to resume from was written there.
class SandboxStopped : public std::runtime_error {
 public:
  SandboxStopped(const std::string& phase, double throw_m, bool checkpointed)
      : std::runtime_error("stopped on request while " + phase), phase(phase), throw_m(throw_m),
        checkpointed(checkpointed) {}
  std::string phase;
  double throw_m = 0;
  bool checkpointed = false;
};

/// The settling time the column needs before "static" may count [s]: settling_min_time_s,
/// or when that is 0, 12·H/c with c = √(kn/(ρ·density_scaling)) [m/s] a compressional wave
/// speed (six round trips, 2H/c each, through the column of height H = box_height_m). A
/// run settles for min(this, settling_max_time_s) at least; when the cap is the smaller,
/// gravity may not have loaded the whole column when faulting starts.
double settling_time_needed_s(const SandboxCase& config);

/// What the smear measurement (smear_measurement.hpp) is told of the basement fault after
/// `slip_m` [m] of slip down-dip: the hanging-wall block's displacement, or for the active
/// trace its velocity, (ux, uy) [m or m/s]; the source bed's thickness tc [m]; and the
/// footwall block's fixed face from (fault_x_m, 0) at fault_dip_deg, as far as the moving
/// base has uncovered it (slip_m, at least 0).
FaultHint basement_fault_hint(const SandboxCase& config, double ux, double uy, double tc,
                              double slip_m);

/// The explicit integration's stability limit √(m_min/kn) [s] for the lightest disc of the
/// case, m_min = ρ·density_scaling·π·r_min² [kg/m] (2D, per unit depth), kn =
/// normal_stiffness_pa [N/m per m]: a time step above it makes the packing explode (the
/// Simulation derives time_step_safety times the same bound when time_step_s is 0).
double stability_time_step_limit_s(const SandboxCase& config);

/// Runs the experiment. Throws std::invalid_argument for an inconsistent case,
/// SandboxCheckpointError for a checkpoint that cannot be resumed from (run.resume),
/// SandboxStopped when run.stop asked it to stop, and std::runtime_error when a
/// checkpoint cannot be written.
///
/// A resume checks every field of the driver state (allowed phase, finite numbers in their
/// ranges, an engine file named engine-N.ckpt inside checkpoint_dir), that the engine file
/// is the one the driver state was written with (its trailing checksum, step count and
/// simulated time) and that both belong to `config` (material table, step counts, snapshot
/// index) before it continues. After a successful load, leftover temporaries of the
/// checkpoint writers (engine-N.ckpt.tmp, driver.txt.tmp) and engine files the driver no
/// longer names are removed.
SandboxResult run_sandbox(const SandboxCase& config, const SandboxRunOptions& run,
                          const SandboxCallbacks& callbacks = {});

/// The run's starting point: the deposited packing (deposition.hpp) with the settling
/// material, the box walls (left, footwall base, footwall face, hanging-wall base, right)
/// and the material table (settling, frictionless wall, base wall, one per layer).
Simulation sandbox_initial_simulation(const SandboxCase& config, int threads = 0);

/// The measurement a run makes of its state at a snapshot and at the end, as a function of
/// that state alone (`smear sdem measure` re-measures a snapshot with it): the smear
/// (measure_smear, smear_measurement.hpp, with config.measurement and the basement fault's
/// hint after `slip_m` [m] of slip, throw = slip · sin(fault_dip_deg)), the fault's dip by
/// layer along the displacement and the velocity traces, and the Fig. 3B statistics.
/// `clay_thickness_m` is the source bed's thickness Tc as run (after rescaling to the
/// settled height, SandboxResult::clay_thickness_m) [m]; `settled_height_m` and
/// `settled_porosity` are the settled packing's (SandboxResult), for depths below the surface
/// and the lithostatic stress scale. The source bed is config.source_layer() of the particle
/// tags (layer_of_tag). The traces and the profile are kept in the returned stats.
SandboxSnapshotStats measure_sandbox_state(const SandboxCase& config, const ParticleState& state,
                                           double slip_m, double clay_thickness_m,
                                           double settled_height_m, double settled_porosity);

/// Source-bed mask of a state: 1 where the particle's tag belongs to `source_layer`.
std::vector<std::uint8_t> source_mask_of(const ParticleState& s, int source_layer);

/// Tag encoding: tag = 2·layer + streak (streak = 1 in a darker marker band); sediment
/// added on the hanging wall has layer = number of layers.
inline std::uint16_t layer_of_tag(std::uint16_t tag) { return tag / 2; }
inline bool streak_of_tag(std::uint16_t tag) { return tag % 2 == 1; }

}  // namespace smear::sdem
