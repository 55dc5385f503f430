// Particle snapshots of an SDEM run as pictures (Egholm et al. Fig. 2A/B: material colours
// with streaks; Fig. 2C/3A: particle speed; Fig. 3B: particle mean stress p). Each disc is
// drawn at its true size; axes in cm give the scale; field pictures carry a colour bar.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "smear/sdem/state.hpp"
#include "smear/sdem/walls.hpp"

namespace smear::cli::figures {

enum class SnapshotField {
  material,     ///< other layers yellow, source bed (clay / marker layer) red, streaks darker; with a key
  speed,        ///< |v| [cm/s], viridis
  mean_stress,  ///< p = −(σxx + σyy)/2 [kPa], compression positive, viridis
};

/// Region drawn [m]; an empty window (x_hi <= x_lo) means all particles.
struct SnapshotWindow {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
};

struct SnapshotStyle {
  SnapshotField field = SnapshotField::material;
  std::string title;
  SnapshotWindow window;
  double width_pt = 900;           ///< canvas width; the height follows the aspect ratio
  std::size_t layer_count = 3;     ///< tags at or above 2·layer_count are sediment
  /// Colour range of speed/stress pictures; hi <= lo = from the data (0 .. 99th percentile of the
  /// speed, 0 .. 95th of p).
  double lo = 0, hi = 0;
  /// Overlays [m], drawn over the discs: the measured fault trace (a solid line, black on
  /// material pictures, white on field pictures) and dashed guide segments (blue / orange),
  /// e.g. Eq. 3's dip 45° + φ/2 through each layer the trace crosses; the guides' labels
  /// are written under the picture, one line each.
  std::vector<std::pair<double, double>> trace;
  struct Guide {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    std::string label;
    bool segment = true;  ///< false: the label alone (e.g. a layer whose dip was not measured)
  };
  std::vector<Guide> guides;
  /// Material pictures carry a key under the axis: the source bed (this label; empty =
  /// "source bed"), the other layers, and, where the state has them, the sediment laid
  /// down during faulting and the darker marker streaks.
  std::string source_label;
};

/// Draws one snapshot to `path` (.png/.svg/.pdf). `source_mask` marks source-bed particles
/// (clay colour). Written atomically.
void draw_particle_snapshot(const sdem::ParticleState& state, const std::vector<sdem::Wall>& walls,
                            const std::vector<std::uint8_t>& source_mask, const SnapshotStyle& style,
                            const std::string& path);

}  // namespace smear::cli::figures
