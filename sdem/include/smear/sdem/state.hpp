// Particle state of an SDEM run: the arrays one Simulation owns and everything else reads
// (measurement, writers, checkpoints). Structure of arrays, SI units.
//
// Stress sign convention inside sdem: tension positive (continuum mechanics), so a packed
// granular assembly has negative σxx, σyy. Quantities shown to users use compression
// positive: mean stress p = −(σxx + σyy)/2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace smear::sdem {

struct ParticleState {
  std::vector<double> x, y;            ///< centre [m]; y up
  std::vector<double> vx, vy;          ///< velocity [m/s]
  std::vector<double> radius;          ///< [m]
  std::vector<double> ux, uy;          ///< cumulative displacement since the last reset [m]
  std::vector<double> sxx, syy, sxy;   ///< Love–Weber particle stress [Pa], tension positive
  std::vector<std::uint16_t> material; ///< index into the run's material table
  std::vector<std::uint16_t> tag;      ///< colour tag (layer and streak markers), not physics
  std::vector<double> omega;           ///< angular velocity [rad/s] (0 while rotations are locked)
  std::vector<std::uint32_t> id;       ///< stable identity: particles are re-sorted in space

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  /// Appends one particle at rest with zero stress and displacement; its id is its index
  /// in this state (a Simulation assigns fresh ids to particles it adds later).
  void push_back(double px, double py, double r, std::uint16_t mat, std::uint16_t colour_tag);
  /// Mean stress p = −(σxx + σyy)/2 of particle i [Pa], compression positive.
  double mean_stress_pa(std::size_t i) const { return -0.5 * (sxx[i] + syy[i]); }
};

}  // namespace smear::sdem
