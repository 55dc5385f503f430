// One wall's stratigraphic column with cumulative depth tables, and the shale gouge ratio
// (Yielding, Freeman & Needham 1997) computed from them.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "smear/analytic/lithology.hpp"

namespace smear::analytic {

struct Layer;

/// A bed of a throw window: thickness Δz [m] and clay volume Vsh [-].
struct WindowBed {
  double thickness_m = 0.0;
  double vshale = 0.0;
};

/// Shale gouge ratio over an explicit throw window, SGR = Σ(Vsh_i·Δz_i) / throw · 100 %.
///
/// Reference: Yielding, Freeman & Needham (1997), AAPG Bulletin 81, Eq. 1.
/// Inputs: window — the beds that have slid past the fault point, Σ Δz_i = throw [m];
///   throw_m [m] > 0 (when <= 0, 100 × the thickness-weighted Vsh of the window is returned,
///   in %, the limit of SGR as the window shrinks; 0 for an empty window). Nothing is checked.
/// Output: SGR [%], in [0, 100] when Σ Δz_i = throw and Vsh_i in [0, 1].
/// Example: {5 m @ 0.1, 10 m @ 0.8, 5 m @ 0.2}, throw 20 -> (0.5 + 8 + 1)/20 = 47.5 %.
double shale_gouge_ratio_pct(std::span<const WindowBed> window, double throw_m);

/// One wall's column: layers top to bottom below `top_depth_m`, with prefix sums so that
/// integrals over any depth interval cost O(log n). Outside the column the end layers are
/// taken to continue (the top layer upwards, the bottom layer downwards): a documented
/// modelling choice so that windows reaching past the listed column stay defined.
class Column {
 public:
  Column() = default;
  Column(std::span<const Layer> layers, double top_depth_m);

  std::size_t size() const { return base_.size(); }
  double top_depth_m() const { return top_; }
  double bottom_depth_m() const { return base_.empty() ? top_ : base_.back(); }
  /// Depth of the top of layer i [m].
  double layer_top_m(std::size_t i) const { return i == 0 ? top_ : base_[i - 1]; }
  double layer_base_m(std::size_t i) const { return base_[i]; }
  /// Thickness of the layers above layer i [m], summed from 0 (not a difference of depths:
  /// two walls with the same layers above a bed give the same value, bit for bit).
  double thickness_above_m(std::size_t i) const { return i == 0 ? 0.0 : above_[i - 1]; }

  /// Index of the layer at depth z (end layers extended; a boundary belongs to the layer below).
  std::size_t layer_at(double depth_m) const;
  Lithology lithology_at(double depth_m) const { return lithology_[layer_at(depth_m)]; }

  /// ∫ Vsh dz from the column top to z [m] (negative above the top).
  double shale_integral(double depth_m) const;
  /// Yielding et al. (1997) SGR [%] of the strata of this wall between depths a < b [m]
  /// (the throw window b − a); when b <= a, 100·Vsh of the layer at a; 0 for an empty column.
  double sgr_pct(double a_m, double b_m) const;

  /// Thickness [m] and thickness-weighted ∫φ dz [deg·m] of the non-clay layers between
  /// depths a <= b (end layers extended).
  struct NonClay {
    double thickness_m = 0.0;
    double phi_thickness_deg_m = 0.0;
  };
  NonClay non_clay_between(double a_m, double b_m) const;

  /// Forward-only lookup position for depths visited in increasing order (the station loop):
  /// each lookup costs amortised O(1) instead of a binary search.
  struct Cursor {
    std::size_t layer = 0;
  };
  /// layer_at(z) for a non-decreasing sequence of z through the same cursor.
  std::size_t layer_at(double depth_m, Cursor& cursor) const {
    while (cursor.layer + 1 < base_.size() && depth_m >= base_[cursor.layer]) ++cursor.layer;
    return cursor.layer;
  }
  /// shale_integral(z) for a non-decreasing sequence of z through the same cursor.
  double shale_integral(double depth_m, Cursor& cursor) const {
    if (depth_m <= top_) return vshale_[0] * (depth_m - top_);
    const std::size_t i = layer_at(depth_m, cursor);
    return (i > 0 ? cum_[i - 1].shale : 0.0) + vshale_[i] * (depth_m - layer_top_m(i));
  }
  /// sgr_pct(a, b) through two cursors (one per window end), bit-identical to it.
  double sgr_pct(double a_m, double b_m, Cursor& at_a, Cursor& at_b) const {
    if (base_.empty()) return 0.0;  // as the plain overload (it read vshale_[0]; library review)
    if (!(b_m > a_m)) return 100.0 * vshale_[layer_at(a_m, at_a)];
    return 100.0 * (shale_integral(b_m, at_b) - shale_integral(a_m, at_a)) / (b_m - a_m);
  }
  Lithology lithology_of(std::size_t layer) const { return lithology_[layer]; }
  double vshale_of(std::size_t layer) const { return vshale_[layer]; }

 private:
  struct Cumulative {
    double shale = 0.0;     // ∫ Vsh dz
    double sand = 0.0;      // ∫ [non-clay] dz
    double sand_phi = 0.0;  // ∫ [non-clay] φ dz
  };
  Cumulative cumulative_at(double depth_m) const;

  double top_ = 0.0;
  std::vector<double> base_;     // base depth of each layer, ascending
  std::vector<double> above_;    // thickness of layers 0..i, summed from 0
  std::vector<Cumulative> cum_;  // cumulative values at each layer base
  std::vector<double> vshale_;
  std::vector<double> phi_;
  std::vector<Lithology> lithology_;
};

}  // namespace smear::analytic
