// Internal state of a Simulation (shared by simulation.cpp and checkpoint.cpp only).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "smear/sdem/neighbour_list.hpp"
#include "smear/sdem/simulation.hpp"
#include "splitmix.hpp"

namespace smear::sdem {

/// Mixed parameters of a material pair, precomputed.
struct PairParams {
  double kn = 0, kt = 0, cohesion = 0;
};

inline constexpr int kWallSlots = 3;
/// "No particle / no list row" (list_slot of a particle added since the last rebuild).
inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

/// One pair's contact in this step (recomputed every step, not history): normal force
/// including the viscous part [N/m], unit normal from the first to the second particle,
/// overlap [m]. One struct so that a gather touches one cache line per contact.
struct PairStep {
  double fn = 0, nx = 0, ny = 0, delta = 0;
};

struct Simulation::Impl {
  SimulationOptions opt;
  ParticleState s;
  MaterialTable materials;
  std::vector<Wall> walls;
  std::vector<PairParams> pair_params;  // [ma * nmat + mb]
  std::vector<PairParams> wall_params;  // [wall material * nmat + particle material]
  std::vector<double> sin_phi, cos_phi;  // per material

  // per particle
  std::vector<double> inv_mass;      // 1 / inertial mass
  std::vector<double> grav_mass;     // gravitational mass
  std::vector<double> x_ref, y_ref;  // positions at the last neighbour-list build
  std::vector<double> area;          // Love–Weber area Ap
  /// One particle's smoothing iterate Ap σp (xx, yy, xy; padded to 32 bytes so that a
  /// neighbour's iterate is one cache-line read).
  struct alignas(32) SmoothIterate {
    double xx = 0, yy = 0, xy = 0, pad = 0;
  };
  std::vector<SmoothIterate> smooth[2];  // ping-pong smoothing iterates
  /// One particle's Λ of the regulation (xx, yy, xy) and its radius, in one 32-byte record
  /// so that the correction sweep reads a neighbour's with one cache-line fetch.
  struct alignas(32) LambdaRecord {
    double xx = 0, yy = 0, xy = 0, radius = 0;
  };
  std::vector<LambdaRecord> lam;     // Λ per particle (regulation)
  std::vector<double> fabric[3];     // G = Σ a² n⊗n per particle (regulation), xx yy xy
  std::vector<double> weight_sum;    // Ap + Σ Aq over contact neighbours (smoothing)
  std::vector<double> vref_x, vref_y;  // reference velocity of local damping this step
  std::vector<std::uint8_t> corrected;
  std::vector<std::uint32_t> list_slot;  // index at the last list build (UINT32_MAX = new)
  // wall contact slots, kWallSlots per particle
  std::vector<std::int16_t> wall_id;  // −1 = empty
  std::vector<double> wall_ft, wall_dp, wall_fn, wall_nx, wall_ny, wall_a, wall_delta;
  std::vector<std::uint32_t> wall_particles;  // particles with a wall slot, increasing (derived)
  /// 1 for the particles of wall_particles (derived with it): the particle sweeps test this
  /// byte instead of reading three wall slots of every particle (only these have wall_fn ≠ 0).
  std::vector<std::uint8_t> has_wall_slot;

  // per pair (aligned with nl.partner)
  NeighbourList nl;
  std::vector<double> ft, dp;          // history: tangential force, plastic overlap
  std::vector<double> mr;              // history: rolling moment on the pair's first disc
                                       // [N·m/m]; empty unless rolling_resistance > 0
  std::vector<std::uint8_t> bonded;    // history: cohesive bond intact
  std::vector<std::uint8_t> touching;  // this step: in contact
  std::vector<PairStep> pc;            // this step: the contact (fn, normal, overlap)
  std::vector<double> fn_damp;         // this step: viscous part of fn
  // Full adjacency derived from nl (rebuilt with it, not checkpointed): the entries of
  // particle i are [adj_start[i], adj_start[i+1]); first its row pairs (i is the first
  // particle, in nl order), then its column pairs (nl.col_pair order); adj_pair is the pair
  // index, adj_other the other particle. Same order as the row + column loops it replaces.
  std::vector<std::uint32_t> adj_start, adj_pair, adj_other;
  // The touching entries of the adjacency this step, compacted in place order (same order,
  // so sums over them equal the sums over all entries with a touching test): particle i's
  // are [adj_start[i], adj_start[i] + touch_count[i]), the first touch_rows[i] of them
  // row pairs.
  std::vector<std::uint32_t> touch_rows, touch_count, tadj_pair, tadj_other;
  // Particles whose compacted entries are stale: one of their pairs started or stopped
  // touching this step (set by the contact sweep, from either particle of the pair, so
  // written through std::atomic_ref), or the adjacency was rebuilt. Compaction skips the
  // others, whose touching set is unchanged; its result is the same either way.
  std::vector<std::uint8_t> touch_dirty;

  // walls: displacement since last build, last force
  std::vector<double> wall_shift_x, wall_shift_y;
  std::vector<WallForce> wall_forces;

  // id bookkeeping
  std::vector<std::uint32_t> index_of_id;  // UINT32_MAX = removed
  std::uint32_t next_id = 0;

  double dt = 0, time = 0;
  std::uint64_t steps = 0;
  double skin = 0;
  bool need_rebuild = true;
  bool stress_stale = true;
  std::uint64_t rebuilds = 0;
  double affine[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // lxx lxy lyx lyy x0 y0 v0x v0y
  SplitMix64 rng;  // random_uniform(); checkpointed as its one integer
  double wall_time = 0;
  double regulated_fraction = 0;
  int threads = 1;

  void init();
  void recompute_params();
  void recompute_dt();
  void recompute_masses();
  void rebuild();
  void compute_pair_contacts();
  void compute_wall_contacts();
  void build_adjacency();
  void collect_wall_particles();
  /// Thread count from opt.threads (0 = omp_get_max_threads()).
  void resolve_threads();
  /// Pairs that keep a rolling moment: all of them with rolling resistance, none without
  /// (the size of mr after a rebuild; the checkpoint loader checks it).
  std::size_t rolling_moment_pairs() const { return opt.rolling_resistance > 0 ? nl.pairs() : 0; }
  /// Compacts particle i's touching adjacency entries (tadj_*, touch_rows, touch_count)
  /// and, for local_mean damping, takes its neighbour-mean velocity.
  void compact_touching(std::size_t i);
  void compact_contacts();
  void neighbour_mean_velocity(std::size_t i);
  /// Love–Weber stress into out; with `fabric_too` also G and the smoothing weights; with
  /// `compact` it also does compact_contacts() in the same sweep.
  void compute_stress(std::vector<double>* out[3], bool fabric_too = false, bool compact = false);
  void regulate();
  void integrate();
  void one_step();
  void resize_particle_arrays(std::size_t n);
  void permute_particles(const std::vector<std::uint32_t>& order);
};

}  // namespace smear::sdem
