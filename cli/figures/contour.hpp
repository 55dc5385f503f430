// Contour lines of a field on a regular grid (marching squares, saddles resolved by the cell
// mean), for the triangle diagram.
#pragma once

#include <cstddef>
#include <vector>

namespace smear::cli::figures {

struct ContourSegment {
  double x0, y0, x1, y1;
};

/// Segments of the level set value == level of `values` sampled at (xs[i], ys[j]), value
/// (i, j) at values[j·xs.size() + i]. Non-finite corners skip the cell.
std::vector<ContourSegment> contour_segments(const std::vector<double>& xs,
                                             const std::vector<double>& ys,
                                             const std::vector<double>& values, double level);

}  // namespace smear::cli::figures
