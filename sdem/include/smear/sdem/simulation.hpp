// The SDEM engine: one Simulation owns the particle state, the contacts and the walls and
// advances them in time (docs/design/SDEM.md §1; Egholm 2007, JGR 112 B05203).
//
// One step:
//   1. neighbour list (cell grid + Verlet skin; rebuilt when a particle has moved more
//      than half the skin, particles re-sorted along a Morton curve on rebuild),
//   2. contact forces (contact/normal_spring.hpp, tangential_spring.hpp, cohesion.hpp),
//      once per pair, then summed per particle in a fixed order (thread-count independent),
//   3. Love–Weber particle stress, σp = (1/Ap) Σc sym(lpc ⊗ fc), Ap = π rp²/(1 − n0),
//   4. Mohr–Coulomb regulation of the contact forces (regulation.hpp) when enabled,
//   5. damping and time integration (integrator.hpp).
//
// Conventions: 2D, x right, y up; SI units per unit thickness (see material.hpp); stress
// tension positive inside the engine (ParticleState::sxx...), compression-positive p shown
// to users. Particles may be re-ordered at any step (spatial sort): use ParticleState::id
// to follow a particle, and indices only between two calls of step().
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "smear/sdem/material.hpp"
#include "smear/sdem/state.hpp"
#include "smear/sdem/walls.hpp"

namespace smear::sdem {

/// How the velocity that local damping acts on is measured.
enum class DampingMode {
  none,            ///< no numerical damping (contact dashpot only, if any)
  local_absolute,  ///< Cundall local non-viscous damping of the absolute velocity
  local_affine,    ///< ... of the velocity relative to the affine field (biaxial tests)
  local_mean,      ///< ... of the velocity relative to the mean velocity of the particle
                   ///< and its contact neighbours
};
const char* to_string(DampingMode mode);
/// Throws std::invalid_argument for an unknown name.
DampingMode damping_mode_from_string(const std::string& name);

struct SimulationOptions {
  /// Upper bounds that validate() enforces; the JSON loaders and the command-line flags
  /// check against these same constants, so a bad value is refused by its path up front.
  static constexpr int kMaxSmoothingPasses = 16;
  static constexpr int kMaxCorrectionPasses = 16;
  static constexpr int kMaxRegulationInterval = 100;
  static constexpr double kMaxPlasticOverlapCap = 0.5;
  static constexpr double kMaxContactFriction = 10.0;
  static constexpr double kMaxRollingResistance = 10.0;
  /// Gravitational acceleration [m/s²].
  double gravity_x = 0.0;
  double gravity_y = -9.81;
  /// dt = time_step_safety · √(m_min / kn_max) [s], m_min the smallest inertial mass [kg/m],
  /// kn_max the largest kn of the material-pair table [Pa] (docs/design/SDEM.md §1): every
  /// pair of materials, also one that never meets (a wall material with itself), so with a
  /// wall stiffer than the discs dt is smaller than the discs' contacts need (safe). In (0, 1].
  double time_step_safety = 0.2;
  /// Fixed time step [s], >= 0; 0 = derived from time_step_safety. The engine does not check
  /// it against stability; the sandbox case loader (cli) allows [1e-4, 1]·√(m_min/kn).
  double time_step_s = 0.0;
  DampingMode damping = DampingMode::local_mean;
  /// Cundall local damping coefficient α in [0, 1): F += −α |F| sign(v − v_ref).
  double damping_coefficient = 0.7;
  /// Viscous normal contact damping as a fraction ζ of critical, [0, 1]:
  /// cn = 2ζ√(kn·m_ij) (contact/normal_spring.hpp).
  double contact_damping_ratio = 0.0;
  /// Inertial mass = density_scaling · gravitational mass (quasi-static runs only; the
  /// factor goes into run metadata). ≥ 1.
  double density_scaling = 1.0;
  /// Mohr–Coulomb particle-stress regulation on/off.
  bool regulation = true;
  /// Smoothing passes of the particle stress over contact neighbours before the criterion
  /// is tested (docs/design/SDEM.md recipe step 2).
  int regulation_smoothing_passes = 4;
  /// Jacobi correction passes per regulated step (recipe step 5).
  int regulation_correction_passes = 1;
  /// Regulate every k-th step (the correction is stored in the contact state). 2 keeps φ
  /// within 1.1° at 5–35° but reads c 24.5% low (bar 25%), so 1 stays the default
  /// (docs/validation-sdem.md).
  int regulation_interval = 1;
  /// Cap on the plastic overlap as a fraction of the pair's mean radius (recipe step 4).
  double plastic_overlap_cap = 0.05;
  /// Porosity n0 [-] in the Love–Weber particle area Ap = π r²/(1 − n0), in [0, 0.9).
  double porosity_n0 = 0.2;
  /// Integrate rotations (false = locked, the default: docs/design/SDEM.md "What a prototype measured").
  bool rotations = false;
  /// Classic DEM contact laws, off by default (SDEM's regulation replaces them); for control
  /// runs that compare the engine with a plain DEM (docs/validation-sdem.md "A control").
  /// Coulomb friction coefficient μ of particle–particle contacts: the tangential spring is
  /// held to |ft| ≤ μ·fn, fn the elastic normal force (Cundall & Strack 1979, Géotechnique
  /// 29, 47–65). 0 = no Coulomb limit. In [0, 10].
  double contact_friction = 0.0;
  /// Rolling resistance η of particle–particle contacts (needs rotations): an
  /// elastic–plastic rolling spring, moment on the first disc M ← M − kr (ωi − ωj) dt with
  /// kr = kt r*², r* = ri rj/(ri + rj), held to |M| ≤ η r* fn (Iwashita & Oda 1998, J. Eng.
  /// Mech. 124, 285–292; Ai et al. 2011, Powder Technol. 206, 269–282, type C without its
  /// dashpot) [N·m/m]. 0 = none. In [0, 10].
  double rolling_resistance = 0.0;
  /// Verlet skin [m]; 0 = 0.5 · smallest radius at construction.
  double verlet_skin_m = 0.0;
  /// OpenMP threads; 0 = omp_get_max_threads(). Results do not depend on it. For runs
  /// under 20,000 discs one thread is faster (default_threads below says which to use).
  int threads = 0;
  /// Seed of random_uniform().
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the field, its value and the rule it broke.
  void validate() const;
};

/// Thread count for a run of `particles` discs when the user gives none: 1 below 20,000
/// discs, else 0 (all cores). Below that size a step lasts tens of microseconds, less than
/// the OpenMP barriers of its sweeps cost, and on a shared machine a thread that waits for a
/// busy core stalls every step (a 948-disc settle took 272 s on 2 threads against 6 s on 1,
/// helper qa 13 Dec). Results do not depend on the thread count.
int default_threads(std::size_t particles);

/// What the engine has done so far (ceres-style summary).
struct SimulationSummary {
  std::uint64_t steps = 0;
  double time_s = 0.0;
  double dt_s = 0.0;
  std::size_t particles = 0;
  std::size_t contacts = 0;           ///< touching pairs at the last step
  std::uint64_t neighbour_rebuilds = 0;
  double max_overlap_ratio = 0.0;     ///< max δ / r_mean over contacts at the last step
  double regulated_fraction = 0.0;    ///< particles corrected at the last regulated step
  double wall_time_s = 0.0;           ///< spent inside step()
  std::size_t memory_bytes = 0;       ///< heap held by particle, pair and wall arrays
  std::string one_line() const;
};

/// The engine. Thread safety: one Simulation is used by one thread at a time (every
/// member, const or not, may touch its caches); separate Simulations share nothing and may
/// be stepped at once from different threads. step() itself uses `threads` OpenMP threads.
/// Errors: std::invalid_argument for a value outside its documented range (the message
/// names it), std::out_of_range for a particle index, material or wall that does not
/// exist, std::runtime_error for a checkpoint that cannot be written or read.
class Simulation {
 public:
  /// Takes ownership of the particles. Throws std::invalid_argument for bad options, an
  /// empty material table or a particle/wall whose material index is out of range.
  Simulation(ParticleState particles, MaterialTable materials, std::vector<Wall> walls,
             SimulationOptions options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances n time steps.
  void step(std::uint64_t n = 1);

  double time() const;
  std::uint64_t step_count() const;
  double dt() const;
  const SimulationOptions& options() const;
  SimulationSummary summary() const;

  // --- particles ------------------------------------------------------------------
  /// Read access; the stress arrays are those of the last step.
  const ParticleState& state() const;
  /// Index of the particle with a given id (ParticleState::id), or SIZE_MAX if removed.
  std::size_t index_of(std::uint32_t id) const;
  /// Set one particle's material, tag or velocity; std::out_of_range for an index or
  /// material that does not exist, std::invalid_argument for a non-finite velocity.
  void set_material(std::size_t index, std::uint16_t material);
  void set_tag(std::size_t index, std::uint16_t tag);
  void set_velocity(std::size_t index, double vx, double vy);
  /// Adds a particle at rest (or with a velocity); returns its id. Contacts are found at
  /// the next step. std::out_of_range for a material that does not exist,
  /// std::invalid_argument for a non-finite position or velocity or a radius ≤ 0.
  std::uint32_t add_particle(double x, double y, double radius, std::uint16_t material,
                             std::uint16_t tag, double vx = 0.0, double vy = 0.0);
  /// Removes every particle whose centre lies outside [x_lo, x_hi] × [y_lo, y_hi];
  /// returns how many were removed.
  std::size_t remove_outside(double x_lo, double x_hi, double y_lo, double y_hi);
  /// Multiplies every radius by `factor` (packing preparation by radius expansion);
  /// masses, Love–Weber areas and dt follow. std::invalid_argument unless factor > 0 (finite).
  void scale_radii(double factor);
  /// Zeroes the cumulative displacement ux, uy of every particle.
  void reset_displacement();
  /// Σ ½ m_inertial v² [J per m thickness], plus ½ I ω² (I = ½ m_inertial r²) when
  /// rotations are on.
  double kinetic_energy() const;
  /// Largest particle speed [m/s].
  double max_speed() const;

  // --- materials and walls ---------------------------------------------------------
  const MaterialTable& materials() const;
  /// Replaces material m's parameters (e.g. after settling). Stiffness/density changes
  /// recompute dt. std::out_of_range for a material that does not exist,
  /// std::invalid_argument for parameters outside Material's ranges.
  void set_material_parameters(std::uint16_t m, const Material& material);
  const std::vector<Wall>& walls() const;
  /// The wall functions throw std::out_of_range for a wall that does not exist.
  void set_wall_velocity(std::size_t wall, double vx, double vy);
  /// Moves a wall to a new segment (e.g. servo control by position).
  void set_wall_geometry(std::size_t wall, double x0, double y0, double x1, double y1);
  /// Force the particles exerted on the wall during the last step.
  WallForce wall_force(std::size_t wall) const;

  /// Velocity field v = L·(x − x0) + v0 used by DampingMode::local_affine (biaxial tests).
  void set_affine_field(double lxx, double lxy, double lyx, double lyy, double x0, double y0,
                        double v0x = 0.0, double v0y = 0.0);
  /// OpenMP threads from the next step on (0 = omp_get_max_threads()); results do not
  /// depend on it (e.g. a run resumed from a checkpoint on another machine).
  /// std::invalid_argument outside [0, 256].
  void set_threads(int threads);
  /// Turns the Mohr–Coulomb regulation on or off from the next step on.
  void set_regulation(bool on);
  /// Porosity n0 used in the Love–Weber area Ap = π r²/(1 − n0) from now on.
  /// std::invalid_argument unless 0 ≤ n0 < 0.9.
  void set_love_weber_porosity(double n0);

  /// A seeded random stream that lives in the checkpoint (for callers such as
  /// sedimentation that must resume bit-identically): uniform in [0, 1).
  double random_uniform();

  // --- checkpoints (checkpoint.hpp) -----------------------------------------------
  /// Writes everything (particles, contact history, walls, options, time, step, rng) to a
  /// binary file, atomically (temporary file + rename). std::runtime_error naming the file
  /// when it cannot be written.
  void save_checkpoint(const std::string& path) const;
  /// Restores a Simulation so that continuing it is bit-identical to never stopping.
  /// Throws std::runtime_error naming the file for an unreadable or corrupt checkpoint.
  static Simulation load_checkpoint(const std::string& path);

  struct Impl;

 private:
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace smear::sdem
