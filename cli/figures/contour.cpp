#include "figures/contour.hpp"

#include <cmath>

namespace smear::cli::figures {

std::vector<ContourSegment> contour_segments(const std::vector<double>& xs,
                                             const std::vector<double>& ys,
                                             const std::vector<double>& values, double level) {
  std::vector<ContourSegment> out;
  const std::size_t nx = xs.size(), ny = ys.size();
  if (nx < 2 || ny < 2 || values.size() != nx * ny) return out;
  auto v = [&](std::size_t i, std::size_t j) { return values[j * nx + i]; };
  for (std::size_t j = 0; j + 1 < ny; ++j) {
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      // Corners counter-clockwise: 0 (i, j), 1 (i+1, j), 2 (i+1, j+1), 3 (i, j+1).
      const double c[4] = {v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)};
      const double px[4] = {xs[i], xs[i + 1], xs[i + 1], xs[i]};
      const double py[4] = {ys[j], ys[j], ys[j + 1], ys[j + 1]};
      bool finite = true;
      for (double q : c) finite = finite && std::isfinite(q);
      if (!finite) continue;
      int code = 0;
      for (int k = 0; k < 4; ++k) code |= (c[k] >= level ? 1 : 0) << k;
      if (code == 0 || code == 15) continue;
      // Crossing point on edge k (corner k to corner k+1).
      auto edge = [&](int k, double& x, double& y) {
        const int l = (k + 1) % 4;
        const double u = (level - c[k]) / (c[l] - c[k]);
        x = px[k] + u * (px[l] - px[k]);
        y = py[k] + u * (py[l] - py[k]);
      };
      // Edges crossed: those whose two corners differ.
      int crossed[4], n = 0;
      for (int k = 0; k < 4; ++k) {
        if (((code >> k) & 1) != ((code >> ((k + 1) % 4)) & 1)) crossed[n++] = k;
      }
      double x[4], y[4];
      for (int m = 0; m < n; ++m) edge(crossed[m], x[m], y[m]);
      if (n == 2) {
        out.push_back({x[0], y[0], x[1], y[1]});
      } else if (n == 4) {
        // Saddle: the cell mean decides which diagonal corners connect.
        const double mean = 0.25 * (c[0] + c[1] + c[2] + c[3]);
        const bool corner0_high = (code & 1) != 0;
        if ((mean >= level) == corner0_high) {
          // Corner 0's region connects across the centre: separate corners 1 and 3.
          out.push_back({x[0], y[0], x[1], y[1]});  // edges 0 and 1 cut off corner 1
          out.push_back({x[2], y[2], x[3], y[3]});  // edges 2 and 3 cut off corner 3
        } else {
          out.push_back({x[3], y[3], x[0], y[0]});  // edges 3 and 0 cut off corner 0
          out.push_back({x[1], y[1], x[2], y[2]});  // edges 1 and 2 cut off corner 2
        }
      }
    }
  }
  return out;
}

}  // namespace smear::cli::figures
