// Drop-and-roll deposition (deposition.hpp).
#include "smear/sdem/deposition.hpp"
#include "splitmix.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace smear::sdem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = 0.5 * kPi;


class Deposit {
 public:
  Deposit(double width, double rmax) : w_(width), cell_(2.0 * rmax), rmax_(rmax) {
    nx_ = std::max(1, int(std::ceil(width / cell_)));
  }

  /// Highest resting height of a disc (x, r) dropped from y_start; support = index or −1.
  double drop(double x, double r, double y_start, int& support) const {
    double best = r;
    support = -1;
    const int c0 = col_of(x - r - rmax_), c1 = col_of(x + r + rmax_);
    for (int c = c0; c <= c1; ++c) {
      for (int row = 0; row < rows_; ++row) {
        for (int k : cells_[std::size_t(row) * nx_ + c]) {
          const double dx = x - px_[k], R = r + pr_[k];
          if (std::abs(dx) >= R) continue;
          const double yc = py_[k] + std::sqrt(R * R - dx * dx);
          if (yc <= y_start + 1e-12 && yc > best) {
            best = yc;
            support = k;
          }
        }
      }
    }
    return best;
  }

  /// Places a disc of radius r dropped at x. Returns its centre.
  void place(double x, double r, SplitMix64& rng) {
    int support = -1;
    double y = drop(x, r, std::numeric_limits<double>::max(), support);
    for (int iter = 0; iter < 200 && support >= 0; ++iter) {
      const int j = support;
      const double xj = px_[j], yj = py_[j], R = r + pr_[j];
      double side = x > xj ? 1.0 : (x < xj ? -1.0 : (rng.uniform() < 0.5 ? -1.0 : 1.0));
      const double th0 = std::atan2(side * (x - xj), y - yj);
      if (th0 >= kHalfPi - 1e-12) {  // already at the equator: fall off
        y = drop(x, r, y - 1e-9, support);
        continue;
      }
      // first event along the arc θ ∈ (θ0, π/2]
      double th_event = kHalfPi;
      int k_event = -2;  // −2 none (fall off), −1 floor / wall, k disc
      // floor: yj + R cos θ = r
      if (yj - r < R) {
        const double c = (r - yj) / R;
        if (c > -1 && c < 1) {
          const double th = std::acos(c);
          if (th > th0 + 1e-12 && th < th_event) th_event = th, k_event = -1;
        }
      }
      // walls: xj + side R sin θ = wall ∓ r
      const double wall_x = side > 0 ? w_ - r : r;
      const double s = side * (wall_x - xj) / R;
      if (s >= 0 && s < 1) {
        const double th = std::asin(s);
        if (th > th0 + 1e-12 && th < th_event) th_event = th, k_event = -1;
      }
      // other discs: intersections of circle (pj, R) with circle (pk, r + rk)
      const int c0 = col_of(xj - R - rmax_ - r), c1 = col_of(xj + R + rmax_ + r);
      const int r0 = std::max(0, row_of(yj - R - rmax_ - r)), r1 = std::min(rows_ - 1, row_of(yj + R + rmax_ + r));
      for (int c = c0; c <= c1; ++c) {
        for (int row = r0; row <= r1; ++row) {
          for (int k : cells_[std::size_t(row) * nx_ + c]) {
            if (k == j) continue;
            const double dx = px_[k] - xj, dy = py_[k] - yj, d = std::hypot(dx, dy);
            const double R2 = r + pr_[k];
            if (d >= R + R2 || d <= std::abs(R - R2) || d <= 0) continue;
            const double a = (R * R - R2 * R2 + d * d) / (2 * d);
            const double h = std::sqrt(std::max(0.0, R * R - a * a));
            const double mx = xj + a * dx / d, my = yj + a * dy / d;
            for (double sg : {-1.0, 1.0}) {
              const double ix = mx + sg * h * (-dy) / d, iy = my + sg * h * dx / d;
              const double th = std::atan2(side * (ix - xj), iy - yj);
              if (th > th0 + 1e-12 && th < th_event) th_event = th, k_event = k;
            }
          }
        }
      }
      x = xj + side * R * std::sin(th_event);
      y = yj + R * std::cos(th_event);
      if (k_event == -1) break;  // resting on j and the floor or a wall
      if (k_event >= 0) {
        // stable if the two supports straddle the centre
        if ((px_[k_event] - x) * side > 0) break;
        support = k_event;  // keep rolling, now over k
        continue;
      }
      // rolled to the equator of j: drop from there
      y = drop(x, r, y - 1e-9, support);
    }
    add(x, y, r);
  }

  ParticleState take(std::uint16_t material) const {
    ParticleState s;
    for (std::size_t i = 0; i < px_.size(); ++i) s.push_back(px_[i], py_[i], pr_[i], material, 0);
    return s;
  }

 private:
  int col_of(double x) const { return std::clamp(int(std::floor(x / cell_)), 0, nx_ - 1); }
  int row_of(double y) const { return int(std::floor(std::max(0.0, y) / cell_)); }
  void add(double x, double y, double r) {
    const int row = row_of(y);
    if (row >= rows_) {
      rows_ = row + 1;
      cells_.resize(std::size_t(rows_) * nx_);
    }
    cells_[std::size_t(row) * nx_ + col_of(x)].push_back(int(px_.size()));
    px_.push_back(x);
    py_.push_back(y);
    pr_.push_back(r);
  }

  double w_, cell_, rmax_;
  int nx_ = 1, rows_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<double> px_, py_, pr_;
};

}  // namespace

ParticleState deposit_packing(const PackingOptions& o, std::atomic<std::size_t>* placed) {
  const double a = o.radius_min_m, b = o.radius_max_m;
  if (!(a > 0 && b >= a && o.box_width_m > 2 * b))
    throw std::invalid_argument("deposit_packing: need 0 < radius_min <= radius_max < width/2");
  std::size_t n = o.target_count;
  if (n == 0) {
    const double mean_area = o.distribution == SizeDistribution::uniform ? kPi * (a * a + a * b + b * b) / 3
                                                                         : kPi * a * b;
    n = std::size_t(o.box_width_m * o.fill_height_m * kSettledSolidFraction / mean_area);
  }
  if (n == 0) throw std::invalid_argument("deposit_packing: zero particles");
  SplitMix64 rng{o.seed * 0x2545F4914F6CDD1DULL + 0x1234567ULL};
  Deposit dep(o.box_width_m, b);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = rng.uniform();
    const double r = (o.distribution == SizeDistribution::uniform || a == b)
                         ? a + u * (b - a)
                         : 1.0 / (1.0 / a - u * (1.0 / a - 1.0 / b));
    const double x = r + rng.uniform() * (o.box_width_m - 2 * r);
    dep.place(x, r, rng);
    if (placed) placed->store(i + 1, std::memory_order_relaxed);
  }
  return dep.take(o.material);
}

}  // namespace smear::sdem
