// The triangle (juxtaposition) diagram of `smear triangle` (Knipe 1997 style; issue 6).
//
// Left: the stratigraphic column at zero throw (lithology colours, names). Then two panels
// sharing the axes x = throw [m], y = depth [m] (down):
//  (a) juxtaposition polygons (sand–sand, sand–clay, clay–clay) with labelled SGR contours
//      (every 10 %) and the hanging-wall column's top and base (dashed);
//  (b) the predicted mean smear thickness [m] (viridis, white = none) with labelled
//      contours, red shading where a smear is breached (SSF > SSFc), juxtaposition outlines.
// A vertical marker shows the given fault's throw. Format by extension (.png/.svg/.pdf).
#pragma once

#include <optional>
#include <string>

#include "smear/analytic/prediction.hpp"
#include "smear/analytic/triangle.hpp"

namespace smear::cli::figures {

inline constexpr double kTriangleWidthPt = 1000;
inline constexpr double kTriangleHeightPt = 560;

struct TrianglePlotInput {
  const analytic::Stratigraphy* strat = nullptr;
  const analytic::Fault* fault = nullptr;       ///< top depth, dip, SSFc; throw = marker
  bool mark_fault_throw = false;                ///< draw the marker (a fault file was given)
  const analytic::Calibration* calibration = nullptr;
  double max_throw_m = 0;
  std::size_t throws = 241;                     ///< grid columns
  std::size_t depths = 481;                     ///< grid rows
  std::string title;                            ///< e.g. the stratigraphy file's name
};

void draw_triangle_plot(const std::string& path, const TrianglePlotInput& in);

}  // namespace smear::cli::figures
