// Minimal VTK PolyData XML (.vtp, ASCII) writer for particle states: points at the disc
// centres with point data radius, velocity, displacement, stress (sxx, syy, sxy), mean
// stress p (compression positive), speed, material, tag and id. ParaView: glyph by radius.
#pragma once

#include <string>
#include <vector>

#include "smear/sdem/state.hpp"
#include "smear/sdem/walls.hpp"

namespace smear::sdem {

/// Writes `state` to `path` (written to a temporary file beside it, then renamed).
/// Positions, radii and displacements go to 17 significant digits (read_vtp,
/// vtk_reader.hpp, reads them back exactly), the other fields to 9.
/// Throws std::runtime_error when the file cannot be written.
void write_vtp(const ParticleState& state, const std::string& path);

/// Walls as VTK line cells.
void write_walls_vtp(const std::vector<Wall>& walls, const std::string& path);

}  // namespace smear::sdem
