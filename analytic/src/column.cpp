#include "smear/analytic/column.hpp"

#include <algorithm>

#include "smear/analytic/prediction.hpp"

namespace smear::analytic {

double shale_gouge_ratio_pct(std::span<const WindowBed> window, double throw_m) {
  double shale = 0.0, total = 0.0;
  for (const auto& b : window) {
    shale += b.vshale * b.thickness_m;
    total += b.thickness_m;
  }
  const double denominator = throw_m > 0.0 ? throw_m : total;
  return denominator > 0.0 ? 100.0 * shale / denominator : 0.0;
}

Column::Column(std::span<const Layer> layers, double top_depth_m) : top_(top_depth_m) {
  base_.reserve(layers.size());
  cum_.reserve(layers.size());
  vshale_.reserve(layers.size());
  phi_.reserve(layers.size());
  lithology_.reserve(layers.size());
  above_.reserve(layers.size());
  double z = top_depth_m, thickness = 0.0;
  Cumulative c;
  for (const auto& l : layers) {
    z += l.thickness_m;
    thickness += l.thickness_m;
    above_.push_back(thickness);
    c.shale += l.vshale * l.thickness_m;
    if (l.lithology != Lithology::clay) {
      c.sand += l.thickness_m;
      c.sand_phi += l.friction_angle_deg * l.thickness_m;
    }
    base_.push_back(z);
    cum_.push_back(c);
    vshale_.push_back(l.vshale);
    phi_.push_back(l.friction_angle_deg);
    lithology_.push_back(l.lithology);
  }
}

std::size_t Column::layer_at(double depth_m) const {
  auto it = std::upper_bound(base_.begin(), base_.end(), depth_m);
  const auto i = static_cast<std::size_t>(it - base_.begin());
  return std::min(i, base_.size() - 1);
}

Column::Cumulative Column::cumulative_at(double depth_m) const {
  Cumulative out;
  if (base_.empty()) return out;
  std::size_t i;
  double from;
  if (depth_m <= top_) {  // the top layer extended upwards: integrals run negative
    i = 0;
    from = top_;
  } else {
    i = layer_at(depth_m);
    from = layer_top_m(i);
    if (i > 0) out = cum_[i - 1];
  }
  const double dz = depth_m - from;
  out.shale += vshale_[i] * dz;
  if (lithology_[i] != Lithology::clay) {
    out.sand += dz;
    out.sand_phi += phi_[i] * dz;
  }
  return out;
}

double Column::shale_integral(double depth_m) const { return cumulative_at(depth_m).shale; }

double Column::sgr_pct(double a_m, double b_m) const {
  if (base_.empty()) return 0.0;
  if (!(b_m > a_m)) return 100.0 * vshale_[layer_at(a_m)];
  return 100.0 * (shale_integral(b_m) - shale_integral(a_m)) / (b_m - a_m);
}

Column::NonClay Column::non_clay_between(double a_m, double b_m) const {
  const Cumulative hi = cumulative_at(b_m), lo = cumulative_at(a_m);
  return {hi.sand - lo.sand, hi.sand_phi - lo.sand_phi};
}

}  // namespace smear::analytic
