// Polydisperse disc packings: generation in a box and settling under gravity
// (docs/design/SDEM.md §2, §4.2).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "smear/sdem/simulation.hpp"
#include "smear/sdem/state.hpp"

namespace smear::sdem {

enum class SizeDistribution {
  uniform,         ///< radii uniform in [r_min, r_max]
  inverse_square,  ///< number density ∝ r⁻² on [r_min, r_max] (many small discs; docs/design/SDEM.md §2)
};
const char* to_string(SizeDistribution d);
SizeDistribution size_distribution_from_string(const std::string& name);

/// Mean radius [m] of the size distribution on [r_min, r_max] (0 < r_min <= r_max):
/// (r_min + r_max)/2 for uniform; ln(r_max/r_min) / (1/r_min − 1/r_max) for number
/// density ∝ r⁻². The mean particle diameter d̄ of a run is twice this (the grain floor of
/// the calibration, calibrate/fit.hpp).
double mean_radius_m(SizeDistribution d, double r_min, double r_max);

/// Expected disc area π⟨r²⟩ [m²] of the size distribution on [r_min, r_max]: uniform
/// π(a² + ab + b²)/3, number density ∝ r⁻² π·a·b (a, b = r_min, r_max; the uniform form
/// when a = b).
double mean_disc_area_m2(SizeDistribution d, double r_min, double r_max);

/// Solid fraction a settled dense disc packing is taken to fill (the particle count that a
/// fill height implies, and back): an estimate for sizing only. The settled sandbox packings
/// measure porosity 0.167–0.175, i.e. 0.825–0.833 solid (docs/sdem-cases.md); the biaxial
/// specimen's segment count uses 0.83 and the sandbox statistics fall back to 0.8 only when
/// no settled porosity is known (biaxial.cpp, sandbox.cpp).
inline constexpr double kSettledSolidFraction = 0.82;

/// Height [m] of the column that `count` discs of mean area `mean_disc_area_m2` [m²] settle to
/// across a box `width_m` [m] wide, at kSettledSolidFraction (sizing estimate, as above).
inline double settled_column_height_m(double count, double mean_disc_area_m2, double width_m) {
  return count * mean_disc_area_m2 / (kSettledSolidFraction * width_m);
}
/// The inverse: how many such discs settle to a column `height_m` [m] high (not rounded).
inline double settled_disc_count(double height_m, double mean_disc_area_m2, double width_m) {
  return kSettledSolidFraction * width_m * height_m / mean_disc_area_m2;
}

struct PackingOptions {
  double box_width_m = 0.1;
  /// Height the settled packing should roughly fill [m]; the particle count is derived
  /// from it unless target_count > 0.
  double fill_height_m = 0.05;
  std::size_t target_count = 0;   ///< 0 = as many as fill_height_m needs at ~0.82 solid fraction
  double radius_min_m = 0.0002;
  double radius_max_m = 0.002;
  SizeDistribution distribution = SizeDistribution::inverse_square;
  std::uint16_t material = 0;
  std::uint64_t seed = 1;
  void validate() const;
};

/// Random radii (seeded) placed without overlap in a loose column above y = 0 inside
/// [0, box_width_m] (random sequential addition, largest first). Particles at rest.
ParticleState generate_packing(const PackingOptions& options);

/// Places discs of the given radii (largest first) at random without overlap inside
/// [0, width] × [0, height]. Throws std::runtime_error when they do not fit.
ParticleState place_random(std::vector<double> radii, double width, double height,
                           std::uint64_t seed, std::uint16_t material);

/// The four walls of a box [0, width] × [0, height] (base, right, top, left), all of one
/// material. With `open_top` the top is left out.
std::vector<Wall> box_walls(double width_m, double height_m, std::uint16_t material,
                            bool open_top = true);

struct SettleOptions {
  double max_time_s = 4.0;       ///< simulated time cap [s]
  /// Static when kinetic energy < kinetic_ratio · Σ m_i g y_i (gravitational masses, y_i the
  /// centre height, at least r_i): the packing's potential energy above the base. > 0.
  double kinetic_ratio = 1e-7;
  double check_interval_s = 0.01;  ///< how often the criterion is tested (simulated time)
  /// Checks in a row the criterion must hold for: one low reading can be a turning point of
  /// a column still ringing (8 discs read "static" at 0.16 s while the base carried 0.68 of
  /// their weight; helper qa). 1 keeps the sandbox's and the benchmark's settling as it was;
  /// `smear sdem settle` uses 3.
  int consecutive_checks = 1;
  void validate() const;
};

struct SettleSummary {
  bool settled = false;
  double time_s = 0.0;
  std::uint64_t steps = 0;
  double kinetic_energy_j = 0.0;
  /// Porosity of the interior, between 2 r_max above the base and 4 r_max below the surface
  /// (walls and surface excluded); for a packing too shallow for that window the bulk value
  /// 1 − Σ π r² / (width · surface height).
  double porosity = 0.0;
  double surface_height_m = 0.0;  ///< mean top of the packing
  double wall_time_s = 0.0;
  std::string one_line() const;
};

/// Steps `sim` under its gravity until static (or max_time_s). Walls stay where they are.
/// `advance(n)` takes each check interval's n steps (default sim.step(n)); a caller may take
/// them in pieces, e.g. to report progress in between, without changing the run.
SettleSummary settle(Simulation& sim, const SettleOptions& options,
                     const std::function<void(std::uint64_t)>& advance = {});

/// Solid area of the discs in each cell of a grid of square cells of side h, with cell
/// (cx, cy) = [x0 + cx h, x0 + (cx + 1) h) × [y0 + cy h, ...), row-major (index cy·nx + cx).
/// Each disc's area is split over the cells it overlaps (sampled on a 16 × 16 sub-grid of its
/// bounding square, then scaled so the disc's total is exactly π r²); parts outside the
/// grid are dropped. A disc is not credited whole to the cell of its centre: with cells of
/// a few grain diameters that would make a cell's porosity swing by ±(π r_max² / h²).
std::vector<double> solid_area_on_grid(const ParticleState& s, double x0, double y0, double h,
                                       int nx, int ny);

/// Porosity of the packing between y_lo and y_hi (disc area intersected exactly by strips).
double porosity_between(const ParticleState& s, double x_lo, double x_hi, double y_lo,
                        double y_hi);

}  // namespace smear::sdem
