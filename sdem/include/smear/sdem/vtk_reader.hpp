// Reads back the particle snapshots that write_vtp (vtk_writer.hpp) writes: VTK PolyData
// XML, ASCII, one vertex per disc. Used to re-measure a finished run's snapshot
// (`smear sdem measure`, measure_sandbox_state in sandbox.hpp) without running it again.
#pragma once

#include <cstdint>
#include <string>

#include "smear/sdem/state.hpp"

namespace smear::sdem {

/// The largest snapshot read [bytes]: 4 GiB, about 20 million discs at the ~210 bytes a disc
/// takes (a case allows up to 10^7).
inline constexpr std::uintmax_t kMaxVtpBytes = std::uintmax_t{4} << 30;

/// The state in a .vtp file written by write_vtp: positions and radii [m], displacement
/// (ux, uy) [m], tags, and where present velocity [m/s], stress (σxx, σyy, σxy) [Pa,
/// tension positive], material and id (absent: 0, id = index). Angular velocities are 0.
/// Snapshots written since 14 Dec 2026 carry positions, radii and displacements to 17
/// significant digits (the doubles exactly); older ones to 9.
/// Throws std::runtime_error naming the file and what is wrong: unreadable, not a regular
/// file (a FIFO, a device), larger than kMaxVtpBytes, not VTK
/// PolyData, binary or appended data, a missing array (Points, radius, displacement, tag),
/// two arrays of one name, an array whose value count is not NumberOfPoints × NumberOfComponents, a value that is
/// not a finite number, a radius that is not positive, or a tag, material or id out of
/// its integer range.
ParticleState read_vtp(const std::string& path);

}  // namespace smear::sdem
