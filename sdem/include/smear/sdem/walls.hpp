// Walls of an SDEM run: line segments with the contact law of a named material. A wall
// moves rigidly with a prescribed velocity that may be changed between steps; the force
// the particles exert on it is measured every step.
#pragma once

#include <cstddef>
#include <cstdint>

namespace smear::sdem {

struct Wall {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 0;  ///< segment end points [m] (both sides are active)
  std::uint16_t material = 0;             ///< index into the run's MaterialTable
  double vx = 0, vy = 0;                  ///< prescribed velocity [m/s]
};

/// Force exerted BY the particles ON a wall during the last step [N per m thickness],
/// and the number of particles touching it.
struct WallForce {
  double fx = 0, fy = 0;
  std::size_t contacts = 0;
};

}  // namespace smear::sdem
