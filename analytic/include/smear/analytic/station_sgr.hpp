// Shale gouge ratio (Yielding, Freeman & Needham 1997) at the along-fault stations of
// predict(), computed fast for the Monte-Carlo driver (uncertainty.hpp).
//
// predict() evaluates SGR at each station by binary searches in each wall's column
// (column.hpp). Sampling 10^5 models of 200 stations needs it cheaper: here the station
// depths are swept once down both columns with four monotone cursors (the two ends of the
// footwall window [z − throw, z] and of the hanging-wall window [z, z + throw]), O(layers +
// stations) per model and no allocation once the workspace has grown to the model's size.
//
// The arithmetic is the same as predict()'s, step for step (Column::sgr_pct: prefix sums of
// Vsh·Δz at layer bases, end layers extended, SGR = 100·(I(b) − I(a))/(b − a), 100·Vsh for a
// zero window; station depths z_top + s·(z_bot − z_top)/(n − 1), the last at z_bot; the
// station value the mean of the two walls), so the numbers are identical bit for bit —
// tests/uncertainty_test.cpp (StationSgr.*) checks this against predict() on random models.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "smear/analytic/prediction.hpp"

namespace smear::analytic {

class StationSgr {
 public:
  /// Writes the SGR [%] of station i of predict(strat, fault, ·) into sgr_pct[i];
  /// sgr_pct.size() must be fault.stations (>= 2). Throws std::invalid_argument otherwise
  /// or when a wall has no layers (as predict() does).
  void compute(const Stratigraphy& strat, const Fault& fault, std::span<double> sgr_pct);

 private:
  struct Wall {
    double top_m = 0.0;
    std::vector<double> base_m;  // base depth of each layer
    std::vector<double> shale;   // ∫ Vsh dz from the top to each layer base
    std::vector<double> vshale;
    void build(const std::vector<Layer>& layers, double top_depth_m);
    double bottom_m() const { return base_m.back(); }
  };
  /// A cursor for increasing depths: layer index = min(first base > z, n − 1).
  struct Cursor {
    std::size_t i = 0;
    /// ∫ Vsh dz from the wall top to depth z (Column::shale_integral).
    double integral(const Wall& w, double z);
    std::size_t layer(const Wall& w, double z);
  };
  Wall footwall_, hanging_wall_;
};

}  // namespace smear::analytic
