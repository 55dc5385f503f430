// The biaxial compression test (biaxial.hpp; docs/design/SDEM.md §4.3–4.4).
#include "smear/sdem/biaxial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>

#include "smear/sdem/packing.hpp"
#include "splitmix.hpp"

namespace smear::sdem {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// Slope of the least-squares line y = a + b x (centred sums); NaN with fewer than 3
/// points, no spread in x (relative to its size) or a NaN among them.
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t m = x.size();
  if (m < 3) return std::numeric_limits<double>::quiet_NaN();
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < m; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= static_cast<double>(m);
  my /= static_cast<double>(m);
  double sxx = 0, sxy = 0, sq = 0;
  for (std::size_t k = 0; k < m; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
    sq += x[k] * x[k];
  }
  if (!(sxx > 1e-12 * sq)) return std::numeric_limits<double>::quiet_NaN();
  const double slope = sxy / sxx;
  return std::isfinite(slope) ? slope : std::numeric_limits<double>::quiet_NaN();
}

/// Median of sorted values (not empty).
double sorted_median(const std::vector<double>& v) {
  const std::size_t k = v.size();
  return k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

[[noreturn]] void bad(const std::string& field, double value, const std::string& rule) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", value);
  throw std::invalid_argument(field + " = " + buf + ": " + rule);
}

// Walls: the two platens first, then the lateral boundary: `nseg` vertical segments on
// the right (bottom to top), then `nseg` on the left. nseg = 1 is the rigid-wall test.
constexpr std::size_t kBottom = 0, kTop = 1, kFirstLateral = 2;

struct Lateral {
  std::size_t nseg = 1;
  std::size_t right(std::size_t i) const { return kFirstLateral + i; }
  std::size_t left(std::size_t i) const { return kFirstLateral + nseg + i; }
};

struct Box {
  double xl, xr, yb, yt;  ///< mean lateral positions, platen positions
};

Box box_of(const Simulation& sim, const Lateral& lat) {
  const auto& w = sim.walls();
  double xl = 0, xr = 0;
  for (std::size_t i = 0; i < lat.nseg; ++i) {
    xr += w[lat.right(i)].x0;
    xl += w[lat.left(i)].x0;
  }
  return {xl / static_cast<double>(lat.nseg), xr / static_cast<double>(lat.nseg), w[kBottom].y0, w[kTop].y0};
}

/// Outward force of the particles on lateral segment i of one side (right: +x, left: −x).
double outward_force(const Simulation& sim, const Lateral& lat, std::size_t i, bool right_side) {
  return right_side ? sim.wall_force(lat.right(i)).fx : -sim.wall_force(lat.left(i)).fx;
}

/// Stresses on the walls, compression positive: {σxx = total lateral force / current height,
/// σyy = platen force / current width}.
std::pair<double, double> wall_stresses(const Simulation& sim, const Lateral& lat) {
  const Box b = box_of(sim, lat);
  double fl = 0;
  for (std::size_t i = 0; i < lat.nseg; ++i)
    fl += outward_force(sim, lat, i, true) + outward_force(sim, lat, i, false);
  const double sxx = 0.5 * fl / (b.yt - b.yb);
  const double syy = 0.5 * (sim.wall_force(kTop).fy - sim.wall_force(kBottom).fy) / (b.xr - b.xl);
  return {sxx, syy};
}

/// Lays the lateral segments of both sides end to end over the current height at the
/// given x (each reaching `overlap` past its share of the height, so the stack has no gap).
void tile_lateral(Simulation& sim, const Lateral& lat, double xl, double xr, double overlap) {
  const auto& w = sim.walls();
  const double yb = w[kBottom].y0, yt = w[kTop].y0;
  const double pitch = (yt - yb) / static_cast<double>(lat.nseg);
  for (std::size_t i = 0; i < lat.nseg; ++i) {
    const double y0 = yb + static_cast<double>(i) * pitch - overlap;
    const double y1 = yb + static_cast<double>(i + 1) * pitch + overlap;
    const double lo = i == 0 ? y0 - 4 * overlap : y0, hi = i + 1 == lat.nseg ? y1 + 4 * overlap : y1;
    sim.set_wall_geometry(lat.right(i), xr, lo, xr, hi);
    sim.set_wall_geometry(lat.left(i), xl, lo, xl, hi);
  }
}

/// Damping reference: the affine field of the platens and of the mean lateral motion.
void set_affine(Simulation& sim, const Lateral& lat) {
  const Box b = box_of(sim, lat);
  const auto& w = sim.walls();
  double vr = 0, vl = 0;
  for (std::size_t i = 0; i < lat.nseg; ++i) {
    vr += w[lat.right(i)].vx;
    vl += w[lat.left(i)].vx;
  }
  vr /= static_cast<double>(lat.nseg);
  vl /= static_cast<double>(lat.nseg);
  const double lxx = (vr - vl) / (b.xr - b.xl);
  const double lyy = (w[kTop].vy - w[kBottom].vy) / (b.yt - b.yb);
  sim.set_affine_field(lxx, 0, 0, lyy, 0.5 * (b.xl + b.xr), 0.5 * (b.yb + b.yt), 0.5 * (vr + vl),
                       0.5 * (w[kTop].vy + w[kBottom].vy));
}

/// Points binned into square cells of side h over their bounding box (neighbour queries
/// within h look at the 3 × 3 cells around a point).
struct PointGrid {
  double xmin = 0, ymin = 0, h = 1;
  long nx = 1, ny = 1;
  std::vector<std::vector<std::size_t>> cells;
  std::pair<long, long> cell_of(double px, double py) const {
    return {static_cast<long>((px - xmin) / h), static_cast<long>((py - ymin) / h)};
  }
  /// Calls f(j) for every point j in the 3 × 3 cells around (px, py).
  template <class F>
  void for_near(double px, double py, F&& f) const {
    const auto [ci, cj] = cell_of(px, py);
    for (long cy = std::max(0L, cj - 1); cy <= std::min(ny - 1, cj + 1); ++cy)
      for (long cx = std::max(0L, ci - 1); cx <= std::min(nx - 1, ci + 1); ++cx)
        for (std::size_t j : cells[static_cast<std::size_t>(cy * nx + cx)]) f(j);
  }
};

PointGrid point_grid(const std::vector<double>& x, const std::vector<double>& y, double h) {
  PointGrid g;
  g.h = h;
  if (x.empty()) {
    g.cells.resize(1);
    return g;
  }
  double xmax = x[0], ymax = y[0];
  g.xmin = x[0];
  g.ymin = y[0];
  for (std::size_t i = 0; i < x.size(); ++i) {
    g.xmin = std::min(g.xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    g.ymin = std::min(g.ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  g.nx = static_cast<long>((xmax - g.xmin) / h) + 1;
  g.ny = static_cast<long>((ymax - g.ymin) / h) + 1;
  g.cells.resize(static_cast<std::size_t>(g.nx * g.ny));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto [cx, cy] = g.cell_of(x[i], y[i]);
    g.cells[static_cast<std::size_t>(cy * g.nx + cx)].push_back(i);
  }
  return g;
}

}  // namespace

SimulationOptions BiaxialOptions::default_engine() {
  SimulationOptions o;
  o.gravity_x = 0;
  o.gravity_y = 0;
  o.damping = DampingMode::local_affine;
  o.damping_coefficient = 0.7;
  o.regulation = true;
  return o;
}

void BiaxialOptions::validate() const {
  if (!(friction_angle_deg >= 0 && friction_angle_deg <= 60))
    bad("friction_angle_deg", friction_angle_deg, "must be in [0, 60]");
  if (!(cohesion_pa >= 0 && cohesion_pa <= 1e9)) bad("cohesion_pa", cohesion_pa, "must be in [0, 1e9]");
  if (!(confining_pa > 0 && confining_pa <= 1e9)) bad("confining_pa", confining_pa, "must be in (0, 1e9]");
  if (particles < 100 || particles > 1000000)
    bad("particles", static_cast<double>(particles), "must be in [100, 1e6]");
  if (!(radius_min_m > 0 && radius_max_m >= radius_min_m))
    bad("radius_min_m", radius_min_m, "must be > 0 and <= radius_max_m");
  if (!(density_kg_m3 > 0)) bad("density_kg_m3", density_kg_m3, "must be > 0");
  if (!(stiffness_over_confining >= 50)) bad("stiffness_over_confining", stiffness_over_confining, "must be >= 50");
  if (!(inertial_number > 0 && inertial_number <= 0.1))
    bad("inertial_number", inertial_number, "must be in (0, 0.1]");
  if (!(final_axial_strain > 0 && final_axial_strain <= 0.4))
    bad("final_axial_strain", final_axial_strain, "must be in (0, 0.4]");
  if (!(record_interval_strain > 0 && record_interval_strain < final_axial_strain))
    bad("record_interval_strain", record_interval_strain, "must be in (0, final_axial_strain)");
  if (!(lateral_segment_diameters == 0 || (lateral_segment_diameters >= 2.5 && lateral_segment_diameters <= 1e6)))
    bad("lateral_segment_diameters", lateral_segment_diameters,
        "must be 0 (rigid walls) or >= 2.5 (a disc touches at most two segments)");
  if (!(std::isfinite(band_start_strain) && band_start_strain < final_axial_strain))
    bad("band_start_strain", band_start_strain, "must be < final_axial_strain (< 0: the peak)");
  if (!(band_window_strain >= 0 && band_window_strain <= final_axial_strain))
    bad("band_window_strain", band_window_strain, "must be in [0, final_axial_strain] (0: to the end)");
  if (!(band_increment_strain > 0 && band_increment_strain <= final_axial_strain))
    bad("band_increment_strain", band_increment_strain, "must be in (0, final_axial_strain]");
  engine.validate();
}

double failure_deviator_pa(double sigma3_pa, double friction_angle_deg, double cohesion_pa) {
  const double sphi = std::sin(friction_angle_deg * kDeg);
  if (!(sphi < 1.0)) return std::numeric_limits<double>::infinity();
  return (sigma3_pa * sphi + cohesion_pa * std::cos(friction_angle_deg * kDeg)) / (1.0 - sphi);
}

BiaxialSummary summarise_biaxial_runs(const std::vector<BiaxialResult>& runs,
                                      const EnvelopeFit* envelope) {
  if (runs.empty()) throw std::invalid_argument("summarise_biaxial_runs: no runs");
  BiaxialSummary s;
  double phi_peak = 0, phi_res = 0, band = 0, psi = 0, band_localised = 0;
  for (const auto& r : runs) {
    phi_peak += r.friction_angle_peak_deg;
    phi_res += r.friction_angle_residual_deg;
    band += r.shear_band_angle_deg;
    if (r.shear_band_localised) {
      band_localised += r.shear_band_angle_deg;
      ++s.localised_runs;
    }
    psi += r.dilatancy_angle_deg;
    s.steps += r.steps;
  }
  const double n = static_cast<double>(runs.size());
  s.friction_angle_peak_mean_deg = phi_peak / n;
  s.friction_angle_measured_deg = envelope ? envelope->friction_angle_deg : phi_peak / n;
  s.friction_angle_residual_deg = phi_res / n;
  s.dilatancy_angle_deg = psi / n;
  s.shear_band_angle_deg =
      s.localised_runs > 0 ? band_localised / static_cast<double>(s.localised_runs) : band / n;
  s.all_localised = s.localised_runs == runs.size();
  return s;
}

EnvelopeFit fit_mohr_coulomb_envelope(const std::vector<double>& p, const std::vector<double>& q) {
  if (p.size() != q.size() || p.size() < 2)
    throw std::invalid_argument("envelope fit needs at least two (p, q) points");
  const auto m = static_cast<Eigen::Index>(p.size());
  // The line q = a + b·p by least squares: Householder QR with column pivoting of the design
  // matrix [1 p] (not the normal equations, whose n Σp² − (Σp)² cancels when the confining
  // stresses are large and close together); rank 1 when every p is equal.
  Eigen::MatrixXd design(m, 2);
  const Eigen::VectorXd qv = Eigen::Map<const Eigen::VectorXd>(q.data(), m);
  design.col(0).setOnes();
  design.col(1) = Eigen::Map<const Eigen::VectorXd>(p.data(), m);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  EnvelopeFit f;
  if (qr.rank() < 2) {
    f.friction_angle_deg = f.cohesion_pa = f.r2 = std::numeric_limits<double>::quiet_NaN();
    return f;
  }
  const Eigen::Vector2d line = qr.solve(qv);
  const double intercept = line(0), slope = line(1);
  const double s = std::clamp(slope, -1.0, 1.0);
  f.friction_angle_deg = std::asin(s) / kDeg;
  f.cohesion_pa = intercept / std::cos(std::asin(s));
  const double ss_res = (design * line - qv).squaredNorm();
  const double ss_tot = (qv.array() - qv.mean()).square().sum();
  f.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  return f;
}

double dilatancy_angle_deg(const std::vector<BiaxialPoint>& curve, double from_strain) {
  // Rates need the current size: true (logarithmic) strains from the engineering ones the
  // curve holds, L = −ln(1 − ε) (review: the engineering slope reads ψ ≈ 2° high at 10 %).
  std::vector<double> lx, lv;
  for (const auto& c : curve)
    if (c.axial_strain >= from_strain) {
      lx.push_back(-std::log1p(-c.axial_strain));
      lv.push_back(-std::log1p(-c.volumetric_strain));
    }
  const double slope = least_squares_slope(lx, lv);  // dLv/dL1
  if (std::isnan(slope)) return slope;
  // sin ψ = −s/(2 − s) lies in (−1, 1) for every s < 1; s ≥ 1 (ε3 not extending) has no
  // plane-strain dilatancy angle: clamped to −90°.
  if (slope >= 1.0) return -90.0;
  return std::asin(std::clamp(-slope / (2.0 - slope), -1.0, 1.0)) / kDeg;
}

std::string dilatancy_exceeds_friction_note(double dilatancy_deg, double friction_deg,
                                            bool regulation) {
  if (!(dilatancy_deg > friction_deg + 1.0)) return {};
  char w[720];
  std::snprintf(w, sizeof w,
                "the specimen dilates at psi = %.1f deg, above its residual (mobilised) friction "
                "angle %.1f deg: in plane strain the platens put in net work only while psi <= phi "
                "(energy bound), so here the lateral boundary takes out more work than the platens "
                "put in and %s supplies the difference. The default engine does this below phi "
                "~ 15 deg; the friction angle reading itself is not in doubt "
                "(docs/validation-sdem.md, \"Dilatancy and energy\")",
                dilatancy_deg, friction_deg,
                regulation ? "the regulation, not the grain contacts,"
                           : "a source other than contact dissipation (stored elastic energy, the "
                             "servo)");
  return w;
}

BandStrip shear_band_strip(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& gamma, double band_width) {
  // Weights: shear strain above the median (the band stands out of the background).
  std::vector<double> sorted = gamma;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted.empty() ? 0 : sorted[sorted.size() / 2];
  std::vector<double> w(gamma.size());
  double total = 0;
  for (std::size_t i = 0; i < gamma.size(); ++i) total += (w[i] = std::max(0.0, gamma[i] - median));
  if (total <= 0) return {};
  double best_theta = 0, best_score = -1, best_offset = 0;
  std::vector<std::pair<double, double>> proj(x.size());
  for (int tenth = 5; tenth < 1800; tenth += 5) {  // θ = 0.5° ... 179.5°
    const double th = tenth * 0.1 * kDeg;
    const double mx = -std::sin(th), my = std::cos(th);
    for (std::size_t i = 0; i < x.size(); ++i) proj[i] = {x[i] * mx + y[i] * my, w[i]};
    std::sort(proj.begin(), proj.end());
    // sliding window of width band_width: the largest excess of the band's share of the
    // weight over its share of the particles (a long diagonal line holds more particles
    // than a short one; without this the scan favours the specimen's long diagonals even
    // for a field with no band)
    double inside = 0, best = 0, offset = 0;
    std::size_t lo = 0;
    const double inv_n = 1.0 / static_cast<double>(proj.size());
    for (std::size_t hi = 0; hi < proj.size(); ++hi) {
      inside += proj[hi].second;
      while (proj[hi].first - proj[lo].first > band_width) inside -= proj[lo++].second;
      const double excess = inside / total - static_cast<double>(hi + 1 - lo) * inv_n;
      if (excess > best) {
        best = excess;
        offset = 0.5 * (proj[lo].first + proj[hi].first);
      }
    }
    const double score = best;
    if (score > best_score) {
      best_score = score;
      best_theta = tenth * 0.1;
      best_offset = offset;
    }
  }
  return {best_theta, best_offset, best_score};
}

std::pair<double, double> shear_band_orientation(const std::vector<double>& x,
                                                 const std::vector<double>& y,
                                                 const std::vector<double>& gamma,
                                                 double band_width) {
  const BandStrip b = shear_band_strip(x, y, gamma, band_width);
  return {b.dip_deg(), b.score};
}

std::vector<double> shear_strain_direction_correlation(const std::vector<double>& x,
                                                      const std::vector<double>& y,
                                                      const std::vector<double>& gamma, double r_lo,
                                                      double r_hi, int bins) {
  const std::size_t n = x.size();
  std::vector<double> corr(static_cast<std::size_t>(bins), 0.0), cnt(static_cast<std::size_t>(bins), 0.0);
  if (n < 2) return corr;
  double mean = 0, var = 0;
  for (double g : gamma) mean += g;
  mean /= static_cast<double>(n);
  for (double g : gamma) var += (g - mean) * (g - mean);
  var /= static_cast<double>(n);
  if (var <= 0) return corr;
  const PointGrid grid = point_grid(x, y, r_hi);
  for (std::size_t i = 0; i < n; ++i)
    grid.for_near(x[i], y[i], [&](std::size_t j) {
      if (j <= i) return;
      const double dx = x[j] - x[i], dy = y[j] - y[i], r2 = dx * dx + dy * dy;
      if (r2 < r_lo * r_lo || r2 > r_hi * r_hi) return;
      double a = std::atan2(dy, dx) / kDeg;  // (−180, 180]
      if (a < 0) a += 180.0;
      if (a >= 180.0) a -= 180.0;
      const auto b = std::min(bins - 1, static_cast<int>(a / 180.0 * bins));
      corr[static_cast<std::size_t>(b)] += (gamma[i] - mean) * (gamma[j] - mean) / var;
      cnt[static_cast<std::size_t>(b)] += 1;
    });
  for (int b = 0; b < bins; ++b)
    if (cnt[static_cast<std::size_t>(b)] > 0) corr[static_cast<std::size_t>(b)] /= cnt[static_cast<std::size_t>(b)];
  return corr;
}

namespace {
/// Least-squares displacement gradient F of du = F·dx over point pairs: sums of dx⊗dx and
/// du⊗dx, then F = B S⁻¹ (incremental_shear_strain per neighbourhood, and the affine fit
/// of shear_band_null_score over the whole specimen). Eigen's fixed-size 2×2 types: no
/// allocation, the inverse in closed form.
struct GradientFit {
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();  // Σ dx dxᵀ [m²]
  Eigen::Matrix2d b = Eigen::Matrix2d::Zero();  // Σ du dxᵀ [m²]
  void add(double dx, double dy, double dux, double duy) {
    const Eigen::Vector2d d(dx, dy);
    s.noalias() += d * d.transpose();
    b.noalias() += Eigen::Vector2d(dux, duy) * d.transpose();
  }
  /// {Fxx, Fxy, Fyx, Fyy}; false when the points do not span the plane.
  bool solve(double f[4]) const {
    if (!(s.determinant() > 0)) return false;
    const Eigen::Matrix2d g = b * s.inverse();
    f[0] = g(0, 0);
    f[1] = g(0, 1);
    f[2] = g(1, 0);
    f[3] = g(1, 1);
    return true;
  }
};
}  // namespace

std::vector<double> incremental_shear_strain(const std::vector<double>& xa, const std::vector<double>& ya,
                                             const std::vector<double>& xb, const std::vector<double>& yb,
                                             double radius) {
  const std::size_t n = xa.size();
  std::vector<double> gamma(n, -1.0);
  // cell grid on the reference positions (cells of one radius)
  const PointGrid grid = point_grid(xa, ya, radius);
  for (std::size_t i = 0; i < n; ++i) {
    // least squares: du = F·dx over neighbours within `radius`
    GradientFit fit;
    int cnt = 0;
    grid.for_near(xa[i], ya[i], [&](std::size_t j) {
      const double dx = xa[j] - xa[i], dy = ya[j] - ya[i];
      if (j == i || dx * dx + dy * dy > radius * radius) return;
      fit.add(dx, dy, (xb[j] - xa[j]) - (xb[i] - xa[i]), (yb[j] - ya[j]) - (yb[i] - ya[i]));
      ++cnt;
    });
    double f[4];
    if (cnt < 4 || !fit.solve(f)) continue;
    gamma[i] = std::sqrt((f[0] - f[3]) * (f[0] - f[3]) + (f[1] + f[2]) * (f[1] + f[2]));
  }
  return gamma;
}

std::vector<double> shear_band_null_scores(const std::vector<double>& xa, const std::vector<double>& ya,
                                           const std::vector<double>& xb, const std::vector<double>& yb,
                                           const std::vector<std::size_t>& keep, double radius,
                                           double band_width, int draws, std::uint64_t seed) {
  const std::size_t n = xa.size();
  if (ya.size() != n || xb.size() != n || yb.size() != n)
    throw std::invalid_argument("shear_band_null_scores: xa, ya, xb, yb differ in length");
  for (const std::size_t i : keep)
    if (i >= n) throw std::invalid_argument("shear_band_null_scores: a keep index is out of range");
  if (n < 3 || keep.empty() || draws <= 0) return {};
  // affine fit u = A x + t over every particle (centred for conditioning)
  double mx = 0, my = 0, mux = 0, muy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += xa[i];
    my += ya[i];
    mux += xb[i] - xa[i];
    muy += yb[i] - ya[i];
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  mx *= inv_n;
  my *= inv_n;
  mux *= inv_n;
  muy *= inv_n;
  GradientFit fit;
  for (std::size_t i = 0; i < n; ++i)
    fit.add(xa[i] - mx, ya[i] - my, xb[i] - xa[i] - mux, yb[i] - ya[i] - muy);
  double a[4];
  if (!fit.solve(a)) return {};
  auto affine_x = [&](std::size_t i) { return xa[i] + mux + a[0] * (xa[i] - mx) + a[1] * (ya[i] - my); };
  auto affine_y = [&](std::size_t i) { return ya[i] + muy + a[2] * (xa[i] - mx) + a[3] * (ya[i] - my); };
  // the scanned particles' fluctuations, shuffled among themselves (wall-layer particles,
  // not scanned, keep their own: their larger jumps do not leak into the interior)
  const std::size_t m = keep.size();
  std::vector<double> fx(m), fy(m);
  for (std::size_t q = 0; q < m; ++q) {
    fx[q] = xb[keep[q]] - affine_x(keep[q]);
    fy[q] = yb[keep[q]] - affine_y(keep[q]);
  }
  SplitMix64 rng{seed};
  std::vector<std::size_t> perm(m);
  std::vector<double> xs = xb, ys = yb, gx(m), gy(m), gg;
  std::vector<double> scores;
  for (int d = 0; d < draws; ++d) {
    for (std::size_t q = 0; q < m; ++q) perm[q] = q;
    for (std::size_t q = m - 1; q > 0; --q)
      std::swap(perm[q], perm[static_cast<std::size_t>(rng.next() % (q + 1))]);
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t i = keep[q];
      xs[i] = affine_x(i) + fx[perm[q]];
      ys[i] = affine_y(i) + fy[perm[q]];
    }
    // γ is defined wherever it is for the real field: it depends on xa and radius only
    const std::vector<double> g = incremental_shear_strain(xa, ya, xs, ys, radius);
    gx.clear();
    gy.clear();
    gg.clear();
    for (const std::size_t i : keep) {
      if (g[i] < 0) continue;  // only for a keep set the real field did not measure
      gx.push_back(xb[i]);
      gy.push_back(yb[i]);
      gg.push_back(g[i]);
    }
    scores.push_back(shear_band_orientation(gx, gy, gg, band_width).second);
  }
  std::sort(scores.begin(), scores.end());
  return scores;
}

bool shear_band_is_localised(double score, const std::vector<double>& null_scores) {
  if (null_scores.empty() || !(score > 0)) return false;
  return score > null_scores.back() && score >= 2.0 * sorted_median(null_scores);
}

BiaxialResult run_biaxial(const BiaxialOptions& o, const BiaxialProgress& progress) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  // --- specimen --------------------------------------------------------------------
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> radii(o.particles);
  double solid = 0, dsum = 0;
  for (double& r : radii) {
    r = o.radius_min_m + uni(rng) * (o.radius_max_m - o.radius_min_m);
    solid += kPi * r * r;
    dsum += 2 * r;
  }
  const double d_mean = dsum / static_cast<double>(o.particles);
  // loose box at ~50% solid fraction, aspect 1:2
  const double w0 = std::sqrt(solid / 0.5 / 2.0), h0 = 2.0 * w0;
  ParticleState s = place_random(radii, w0, h0, o.seed + 1, 0);

  Material grain;
  grain.name = "grain";
  grain.friction_angle_deg = o.friction_angle_deg;
  grain.cohesion_pa = o.cohesion_pa;
  grain.density_kg_m3 = o.density_kg_m3;
  grain.normal_stiffness_pa = o.stiffness_over_confining * o.confining_pa;
  grain.tangential_stiffness_ratio = 0.5;
  // Dense specimen: consolidated with frictionless grains and no regulation, then the
  // assigned material is switched on.
  Material consolidation = grain;
  consolidation.name = "consolidation";
  consolidation.cohesion_pa = 0;
  consolidation.tangential_stiffness_ratio = 0;
  Material platen = grain;
  platen.name = "frictionless wall";
  platen.tangential_stiffness_ratio = 0;
  // Lateral boundary: segments of about lateral_segment_diameters·d̄ over the height the
  // specimen will have after consolidation (≈ h0·√(0.5/0.83)); at least 1 (a rigid wall).
  Lateral lat;
  // segment overlap at each joint (the stack never opens a gap)
  const double overlap = 0.25 * o.radius_min_m;
  if (o.lateral_segment_diameters > 0) {
    const double h_dense = h0 * std::sqrt(0.5 / 0.83);
    lat.nseg = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::floor(h_dense / (o.lateral_segment_diameters * d_mean))));
    // A disc may touch at most 3 walls (the engine's kWallSlots): two neighbouring
    // segments and a platen. The part of a segment its neighbours do not overlap,
    // pitch·(1 − 2ε_final) − 2·overlap, must stay longer than a disc's reach 2(r_max + skin).
    const double skin = o.engine.verlet_skin_m > 0 ? o.engine.verlet_skin_m : 0.5 * o.radius_min_m;
    const double reach = 2 * (o.radius_max_m + skin) + 2 * overlap;
    const auto nmax = static_cast<std::size_t>(
        std::floor(0.9 * h_dense * (1 - 2 * o.final_axial_strain) / reach));
    lat.nseg = std::clamp<std::size_t>(lat.nseg, 1, std::max<std::size_t>(1, nmax));
  }
  const double ext = 0.4 * w0;
  std::vector<Wall> walls(kFirstLateral + 2 * lat.nseg);
  walls[kBottom] = {-ext, 0, w0 + ext, 0, 1, 0, 0};
  walls[kTop] = {-ext, h0, w0 + ext, h0, 1, 0, 0};
  for (std::size_t i = 0; i < lat.nseg; ++i) {
    walls[lat.right(i)] = {w0, 0, w0, h0, 1, 0, 0};
    walls[lat.left(i)] = {0, 0, 0, h0, 1, 0, 0};
  }
  SimulationOptions eo = o.engine;
  eo.gravity_x = eo.gravity_y = 0;
  eo.threads = o.threads > 0 ? o.threads : default_threads(o.particles);
  eo.seed = o.seed;
  const bool regulation = eo.regulation;
  eo.regulation = false;
  Simulation sim(std::move(s), {consolidation, platen}, walls, eo);
  tile_lateral(sim, lat, 0, w0, overlap);
  const double dt = sim.dt();
  const double kn = grain.normal_stiffness_pa;
  const double sigma3 = o.confining_pa;

  // Servo: outward wall speed v = (σ_measured − σ_target)·L/(½ kn τ), τ = 1000 steps
  // (longer than a wave's transit through the specimen, so the servo does not ring).
  auto servo_speed = [&](double measured, double target, double length, double vmax) {
    const double v = (measured - target) * length / (0.5 * kn * 1000.0 * dt);
    return std::clamp(v, -vmax, vmax);
  };
  // Lateral segments: vx given per segment (outward positive), vy the affine vertical
  // motion of the platens at the segment's centre (the stack shortens with the specimen).
  auto drive_lateral = [&](const std::vector<double>& v_right, const std::vector<double>& v_left) {
    const auto& w = sim.walls();
    const double yb = w[kBottom].y0, yt = w[kTop].y0, vb = w[kBottom].vy, vt = w[kTop].vy;
    for (std::size_t i = 0; i < lat.nseg; ++i) {
      for (const bool right : {true, false}) {
        const std::size_t k = right ? lat.right(i) : lat.left(i);
        const double yc = 0.5 * (w[k].y0 + w[k].y1);
        const double vy = vb + (yc - yb) / (yt - yb) * (vt - vb);
        sim.set_wall_velocity(k, right ? v_right[i] : -v_left[i], vy);
      }
    }
  };
  std::vector<double> v_right(lat.nseg, 0.0), v_left(lat.nseg, 0.0);
  // --- isotropic consolidation (lateral segments kept in line: rigid walls) ----------
  const double v_consolidate = 5e-3 * o.radius_min_m / dt;
  double sxx = 0, syy = 0;
  std::uint64_t settled_checks = 0;
  constexpr int kConsolidationBlocks = 4000;
  std::string consolidation_warning;  // set when the cap is hit before σ3 is reached
  for (int block = 0; block < kConsolidationBlocks; ++block) {
    const Box b = box_of(sim, lat);
    // far from the target: walls close at the capped speed; near it: servo
    auto speed = [&](double measured, double length) {
      if (measured < 0.5 * sigma3) return -v_consolidate;
      return servo_speed(measured, sigma3, length, v_consolidate);
    };
    const double vx = speed(sxx, b.xr - b.xl);
    const double vy = speed(syy, b.yt - b.yb);
    sim.set_wall_velocity(kBottom, 0, -0.5 * vy);
    sim.set_wall_velocity(kTop, 0, 0.5 * vy);
    tile_lateral(sim, lat, b.xl, b.xr, overlap);
    std::fill(v_right.begin(), v_right.end(), 0.5 * vx);
    std::fill(v_left.begin(), v_left.end(), 0.5 * vx);
    drive_lateral(v_right, v_left);
    set_affine(sim, lat);
    sim.step(50);
    std::tie(sxx, syy) = wall_stresses(sim, lat);
    const bool near = std::fabs(sxx - sigma3) < 0.02 * sigma3 && std::fabs(syy - sigma3) < 0.02 * sigma3;
    settled_checks = near ? settled_checks + 1 : 0;
    if (settled_checks >= 10) break;
    if (block + 1 == kConsolidationBlocks) {
      char w[200];
      std::snprintf(w, sizeof w,
                    "consolidation did not hold sigma3 within 2 %% for 10 checks in a row in %d "
                    "blocks (wall stresses at the end %.2f and %.2f of sigma3): the test starts "
                    "from an unconsolidated specimen",
                    kConsolidationBlocks, sxx / sigma3, syy / sigma3);
      consolidation_warning = w;
    }
    if (progress) {
      BiaxialProgressReport r;
      r.consolidation_blocks = block + 1;
      r.consolidation_blocks_max = kConsolidationBlocks;
      r.lateral_stress_ratio = sxx / sigma3;
      r.axial_stress_ratio = syy / sigma3;
      progress(r);
    }
  }
  {
    const Box b = box_of(sim, lat);
    tile_lateral(sim, lat, b.xl, b.xr, overlap);
  }
  // switch to the assigned material and let the specimen find equilibrium at σ3
  sim.set_material_parameters(0, grain);
  sim.set_regulation(regulation);
  {
    const Box b = box_of(sim, lat);
    sim.set_love_weber_porosity(porosity_between(sim.state(), b.xl, b.xr, b.yb, b.yt));
  }
  // Flexible boundary: each segment servo-controlled on its own to σ3 × its share of the
  // height (proportional + integral on the block-mean force; same stress gain as a rigid
  // wall's servo). Forces are averaged over the block's steps.
  std::vector<double> f_right(lat.nseg), f_left(lat.nseg), i_right(lat.nseg, 0.0), i_left(lat.nseg, 0.0);
  double f_top = 0, f_bottom = 0;
  auto step_block = [&](std::uint64_t nsteps) {
    std::fill(f_right.begin(), f_right.end(), 0.0);
    std::fill(f_left.begin(), f_left.end(), 0.0);
    f_top = f_bottom = 0;
    for (std::uint64_t k = 0; k < nsteps; ++k) {
      sim.step(1);
      for (std::size_t i = 0; i < lat.nseg; ++i) {
        f_right[i] += outward_force(sim, lat, i, true);
        f_left[i] += outward_force(sim, lat, i, false);
      }
      f_top += sim.wall_force(kTop).fy;
      f_bottom -= sim.wall_force(kBottom).fy;
    }
    const double inv = 1.0 / static_cast<double>(nsteps);
    double fl = 0;
    for (std::size_t i = 0; i < lat.nseg; ++i) {
      f_right[i] *= inv;
      f_left[i] *= inv;
      fl += f_right[i] + f_left[i];
    }
    const Box b = box_of(sim, lat);
    sxx = 0.5 * fl / (b.yt - b.yb);
    syy = 0.5 * (f_top + f_bottom) * inv / (b.xr - b.xl);
  };
  // Gains in shear: 4× the rigid wall's proportional gain and an integral time of 500
  // steps keep σ3 within −5%/+18% (the rigid-wall servo, gain 1 and 2000 steps, let σ3 run
  // up to +85% in the first 1% of strain).
  const double servo_gain = 4.0;
  const double servo_integral_steps = 500.0;
  auto servo_lateral = [&](double vmax, double integral_per_block) {
    const Box b = box_of(sim, lat);
    const double pitch = (b.yt - b.yb) / static_cast<double>(lat.nseg);
    for (const bool right : {true, false}) {
      const auto& f = right ? f_right : f_left;
      auto& vi = right ? i_right : i_left;
      auto& v = right ? v_right : v_left;
      for (std::size_t i = 0; i < lat.nseg; ++i) {
        const double vp = 0.5 * servo_gain * servo_speed(f[i] / pitch, sigma3, b.xr - b.xl, 2 * vmax);
        vi[i] = std::clamp(vi[i] + vp * integral_per_block, -vmax, vmax);
        v[i] = std::clamp(vp + vi[i], -vmax, vmax);
      }
    }
    drive_lateral(v_right, v_left);
  };
  for (std::size_t i = 0; i < lat.nseg; ++i) {
    f_right[i] = outward_force(sim, lat, i, true);
    f_left[i] = outward_force(sim, lat, i, false);
  }
  for (int block = 0; block < 40; ++block) {
    const Box b = box_of(sim, lat);
    const double vy = servo_speed(syy, sigma3, b.yt - b.yb, v_consolidate);
    sim.set_wall_velocity(kBottom, 0, -0.5 * vy);
    sim.set_wall_velocity(kTop, 0, 0.5 * vy);
    servo_lateral(0.5 * v_consolidate, 0.0);
    set_affine(sim, lat);
    step_block(50);
  }
  BiaxialResult res;
  if (!consolidation_warning.empty()) {
    res.consolidated = false;
    res.warnings.push_back(consolidation_warning);
  }
  res.confining_pa = sigma3;
  res.particles = o.particles;
  res.lateral_segments = lat.nseg;
  res.dt_s = dt;
  {
    const Box b = box_of(sim, lat);
    res.porosity_initial = porosity_between(sim.state(), b.xl, b.xr, b.yb, b.yt);
  }
  // --- axial compression -----------------------------------------------------------
  const Box b0 = box_of(sim, lat);
  const double H0 = b0.yt - b0.yb, W0 = b0.xr - b0.xl, A0 = H0 * W0;
  const double rate = o.inertial_number * std::sqrt(sigma3 / o.density_kg_m3) / d_mean;
  res.strain_rate_per_s = rate;
  const double v_lateral_max = 2.5 * rate * W0;
  // Specimen area: between the platens and the lateral segments (each segment's share).
  auto specimen_area = [&]() {
    const auto& w = sim.walls();
    const double pitch = (w[kTop].y0 - w[kBottom].y0) / static_cast<double>(lat.nseg);
    double a = 0;
    for (std::size_t i = 0; i < lat.nseg; ++i) a += (w[lat.right(i)].x0 - w[lat.left(i)].x0) * pitch;
    return a;
  };
  // record positions (by id) for the band measurement
  std::vector<std::vector<double>> rec_x, rec_y;
  auto record_positions = [&]() {
    const auto& st = sim.state();
    std::vector<double> px(st.size()), py(st.size());
    for (std::size_t i = 0; i < st.size(); ++i) {
      px[st.id[i]] = st.x[i];
      py[st.id[i]] = st.y[i];
    }
    rec_x.push_back(std::move(px));
    rec_y.push_back(std::move(py));
  };
  res.curve.push_back({0.0, 0.0, syy, sxx});
  record_positions();
  double next_record = o.record_interval_strain;
  double eps = 0;
  const std::uint64_t block_steps = 20;
  const std::uint64_t consolidation_steps = sim.step_count();
  // start the integral terms at zero lateral speed
  std::fill(i_right.begin(), i_right.end(), 0.0);
  std::fill(i_left.begin(), i_left.end(), 0.0);
  while (eps < o.final_axial_strain) {
    const Box b = box_of(sim, lat);
    const double H = b.yt - b.yb;
    const double vp = 0.5 * rate * H;
    sim.set_wall_velocity(kBottom, 0, vp);
    sim.set_wall_velocity(kTop, 0, -vp);
    servo_lateral(v_lateral_max, static_cast<double>(block_steps) / servo_integral_steps);
    set_affine(sim, lat);
    step_block(block_steps);
    const Box bn = box_of(sim, lat);
    eps = 1.0 - (bn.yt - bn.yb) / H0;
    if (eps >= next_record) {
      const double vol = 1.0 - specimen_area() / A0;
      res.curve.push_back({eps, vol, syy, sxx});
      record_positions();
      next_record += o.record_interval_strain;
      if (progress) {
        BiaxialProgressReport r;
        r.phase = BiaxialProgressReport::Phase::compression;
        r.axial_strain = eps;
        r.final_axial_strain = o.final_axial_strain;
        progress(r);
      }
    }
  }
  res.steps = sim.step_count();
  res.consolidation_steps = consolidation_steps;
  // --- evaluation ------------------------------------------------------------------
  // ratio (σ1 − σ3)/(σ1 + σ3), smoothed over 3 records against noise
  const std::size_t nc = res.curve.size();
  std::vector<double> ratio(nc, 0.0);
  for (std::size_t k = 0; k < nc; ++k) {
    const auto& c = res.curve[k];
    ratio[k] = (c.sigma1_pa - c.sigma3_pa) / (c.sigma1_pa + c.sigma3_pa);
  }
  std::vector<double> smooth(nc, 0.0);
  for (std::size_t k = 0; k < nc; ++k) {
    double sum = 0;
    int cnt = 0;
    for (std::size_t q = (k > 0 ? k - 1 : 0); q <= std::min(nc - 1, k + 1); ++q) {
      sum += ratio[q];
      ++cnt;
    }
    smooth[k] = sum / cnt;
  }
  std::size_t kpeak = 1;
  for (std::size_t k = 1; k < nc; ++k)
    if (smooth[k] > smooth[kpeak]) kpeak = k;
  const auto& cp = res.curve[kpeak];
  res.peak_axial_strain = cp.axial_strain;
  res.friction_angle_peak_deg = std::asin(std::clamp(smooth[kpeak], -1.0, 1.0)) / kDeg;
  double s1 = 0, s3 = 0;
  int pc = 0;
  for (std::size_t q = (kpeak > 0 ? kpeak - 1 : 0); q <= std::min(nc - 1, kpeak + 1); ++q) {
    s1 += res.curve[q].sigma1_pa;
    s3 += res.curve[q].sigma3_pa;
    ++pc;
  }
  res.peak_stress_ratio = s1 / s3;
  res.peak_p_pa = 0.5 * (s1 + s3) / pc;
  res.peak_q_pa = 0.5 * (s1 - s3) / pc;
  const double last_third = o.final_axial_strain * 2.0 / 3.0;  // the residual window
  double rs = 0;
  int rn = 0;
  for (std::size_t k = 0; k < nc; ++k)
    if (res.curve[k].axial_strain >= last_third) {
      rs += ratio[k];
      ++rn;
    }
  res.friction_angle_residual_deg = rn ? std::asin(std::clamp(rs / rn, -1.0, 1.0)) / kDeg : 0.0;
  res.dilatancy_angle_deg = dilatancy_angle_deg(res.curve, last_third);
  if (std::isnan(res.dilatancy_angle_deg))  // written as null: say why (helper qa)
    res.notes.push_back("dilatancy_angle_deg: not measured: the last third of the strain holds " +
                        std::to_string(rn) + " record(s) of the stress-strain curve, and the slope of "
                        "its volume change needs three or more apart in strain; run to a larger "
                        "--strain");
  if (const std::string note =
          dilatancy_exceeds_friction_note(res.dilatancy_angle_deg, res.friction_angle_residual_deg,
                                          o.engine.regulation);
      !note.empty())
    res.notes.push_back(note);
  // What makes the numbers doubtful (helper qa: --inertial-number 0.1 let σ3 reach 24× its
  // target and read φ 64.8° for 25°; --cohesion 1e9 never failed and read 79°).
  {
    double s3_sum = 0;
    int s3_n = 0;
    for (const auto& c : res.curve)
      if (c.axial_strain >= 0.005) {
        s3_sum += c.sigma3_pa;
        ++s3_n;
      }
    const double s3_mean = s3_n ? s3_sum / s3_n : sigma3;
    if (std::fabs(s3_mean / sigma3 - 1.0) > 0.25) {
      char w[200];
      std::snprintf(w, sizeof w,
                    "the lateral servo did not hold sigma3: its mean after 0.5 %% strain is %.3g "
                    "of the target (a slower test, a lower --inertial-number, holds it better)",
                    s3_mean / sigma3);
      res.warnings.emplace_back(w);
    }
    // The peak at the last record and the deviator q = (σ1 − σ3)/2 still rising over the
    // last third (a noisy flat plateau may peak at the end by chance; it does not rise by
    // 5 % over a third; the ratio itself saturates near 1 for a strong specimen).
    std::vector<double> eps, qs;
    double q_sum = 0;
    for (std::size_t k = 0; k < nc; ++k)
      if (res.curve[k].axial_strain >= last_third) {
        eps.push_back(res.curve[k].axial_strain);
        qs.push_back(0.5 * (res.curve[k].sigma1_pa - res.curve[k].sigma3_pa));
        q_sum += qs.back();
      }
    const std::size_t m = eps.size();
    const double slope = least_squares_slope(eps, qs);  // NaN (no rise) below 3 records
    const double rise = slope * o.final_axial_strain / 3.0;
    // ... and below the assigned Mohr–Coulomb failure deviator at the final σ3,
    // q_f = (σ3 sin φ + c cos φ)/(1 − sin φ) (q = p sin φ + c cos φ with p = σ3 + q): a
    // specimen already at its strength that drifts up (φ = 5°) has failed.
    const auto& last = res.curve.back();
    const double q_fail = failure_deviator_pa(last.sigma3_pa, o.friction_angle_deg, o.cohesion_pa);
    const double q_end = 0.5 * (last.sigma1_pa - last.sigma3_pa);
    if (kpeak + 1 >= nc && m >= 3 && rise > 0.05 * std::fabs(q_sum / static_cast<double>(m)) &&
        q_end < 0.9 * q_fail) {
      res.warnings.emplace_back(
          "no peak: the deviator was still rising at the final strain, below the assigned "
          "Mohr-Coulomb strength, so the specimen had not failed; the friction angles are "
          "lower bounds (a larger --strain may reach the peak)");
    }
  }
  // shear band from the incremental displacement over the band window
  const double window = o.band_window_strain > 0 ? o.band_window_strain : 1.0;
  const double from_strain = o.band_start_strain >= 0 ? o.band_start_strain : res.curve[kpeak].axial_strain;
  std::size_t kfrom = 0;
  while (kfrom + 1 < nc && res.curve[kfrom].axial_strain < from_strain) ++kfrom;
  kfrom = std::min(kfrom, nc > 8 ? nc - 8 : 0);
  std::size_t kto = kfrom;
  while (kto + 1 < nc && res.curve[kto].axial_strain < res.curve[kfrom].axial_strain + window) ++kto;
  res.band_from_strain = res.curve[kfrom].axial_strain;
  res.band_to_strain = res.curve[kto].axial_strain;
  const auto& wf = sim.walls();
  const double pitch_f = (wf[kTop].y0 - wf[kBottom].y0) / static_cast<double>(lat.nseg);
  // shear strain between two records, particles away from the walls (2 d̄ from the platens
  // and from the lateral segment at the particle's height at the end)
  std::vector<double> gx, gy, gamma;
  std::vector<std::size_t> kept;  // indices of gx/gy/gamma's particles
  auto interior_field = [&](std::size_t ka, std::size_t kb) {
    gx.clear();
    gy.clear();
    gamma.clear();
    kept.clear();
    const auto& xb = rec_x[kb];
    const auto& yb = rec_y[kb];
    const std::vector<double> gamma_all =
        incremental_shear_strain(rec_x[ka], rec_y[ka], xb, yb, 2.5 * d_mean);
    for (std::size_t i = 0; i < gamma_all.size(); ++i) {
      if (gamma_all[i] < 0) continue;
      if (yb[i] < wf[kBottom].y0 + 2 * d_mean || yb[i] > wf[kTop].y0 - 2 * d_mean) continue;
      const auto seg = static_cast<std::size_t>(
          std::clamp((yb[i] - wf[kBottom].y0) / pitch_f, 0.0, static_cast<double>(lat.nseg) - 1e-9));
      if (xb[i] < wf[lat.left(seg)].x0 + 2 * d_mean || xb[i] > wf[lat.right(seg)].x0 - 2 * d_mean) continue;
      gx.push_back(xb[i]);
      gy.push_back(yb[i]);
      gamma.push_back(gamma_all[i]);
      kept.push_back(i);
    }
  };
  // microbands: direction correlation of the shear strain of short increments, summed
  const double inc = o.band_increment_strain;
  const int bins = 36;
  std::vector<double> corr_sum(bins, 0.0);
  for (std::size_t ka = kfrom; ka < kto;) {
    std::size_t kb = ka;
    while (kb < kto && res.curve[kb].axial_strain < res.curve[ka].axial_strain + inc - 1e-9) ++kb;
    interior_field(ka, kb);
    const auto c = shear_strain_direction_correlation(gx, gy, gamma, 1.5 * d_mean, 6.0 * d_mean, bins);
    for (int b = 0; b < bins; ++b) corr_sum[static_cast<std::size_t>(b)] += c[static_cast<std::size_t>(b)];
    ka = kb;
  }
  {
    // fold θ and 180° − θ (conjugate bands) and report the strongest dip
    double best = -1e300;
    for (int b = 0; b < bins / 2; ++b) {
      const double v = corr_sum[static_cast<std::size_t>(b)] + corr_sum[static_cast<std::size_t>(bins - 1 - b)];
      if (v > best) {
        best = v;
        res.shear_band_correlation_angle_deg = (b + 0.5) * 180.0 / bins;
      }
    }
    res.shear_band_correlation = corr_sum;
  }
  interior_field(kfrom, kto);
  {
    const BandStrip strip = shear_band_strip(gx, gy, gamma, 3.0 * d_mean);
    res.shear_band_angle_deg = strip.dip_deg();
    res.shear_band_score = strip.score;
    res.shear_band_theta_deg = strip.theta_deg;
    res.shear_band_offset_m = strip.offset;
  }
  {
    // the null: the scanned particles' non-affine displacements shuffled among them
    const std::vector<double> null =
        shear_band_null_scores(rec_x[kfrom], rec_y[kfrom], rec_x[kto], rec_y[kto], kept, 2.5 * d_mean,
                               3.0 * d_mean, kShearBandNullDraws, o.seed ^ 0x5eedba4dULL);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::size_t k = null.size();
    res.shear_band_null_score = k ? sorted_median(null) : nan;
    res.shear_band_null_score_max = k ? null.back() : nan;
    std::size_t above = 0;
    for (double v : null) above += v >= res.shear_band_score;
    res.shear_band_p_value = k ? static_cast<double>(1 + above) / static_cast<double>(k + 1) : nan;
    res.shear_band_localised = shear_band_is_localised(res.shear_band_score, null);
  }
  res.band_x = gx;
  res.band_y = gy;
  res.band_shear_strain = gamma;
  for (std::size_t i = 0; i < lat.nseg; ++i) {
    res.lateral_profile_y.push_back(wf[kBottom].y0 + (static_cast<double>(i) + 0.5) * pitch_f);
    res.lateral_profile_left_x.push_back(wf[lat.left(i)].x0);
    res.lateral_profile_right_x.push_back(wf[lat.right(i)].x0);
  }
  const auto sum = sim.summary();
  res.max_overlap_ratio = sum.max_overlap_ratio;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char band[200];
  if (res.shear_band_localised)
    std::snprintf(band, sizeof band, "band %.1f deg (score %.3f = %.1fx the shuffled median %.3f, above all %d draws: localised)",
                  res.shear_band_angle_deg, res.shear_band_score, res.shear_band_score / res.shear_band_null_score,
                  res.shear_band_null_score, kShearBandNullDraws);
  else if (std::isfinite(res.shear_band_null_score) && res.shear_band_null_score > 0)
    std::snprintf(band, sizeof band,
                  "scan %.1f deg (score %.3f = %.1fx the shuffled median %.3f, max %.3f; localised needs > max "
                  "and >= 2x: not localised)",
                  res.shear_band_angle_deg, res.shear_band_score, res.shear_band_score / res.shear_band_null_score,
                  res.shear_band_null_score, res.shear_band_null_score_max);
  else
    std::snprintf(band, sizeof band, "scan %.1f deg (score %.3f, no null field: not localised)",
                  res.shear_band_angle_deg, res.shear_band_score);
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "phi %.1f c %.0f s3 %.0f: peak %.2f deg at %.1f %% strain, residual %.2f deg, dilatancy %.1f deg, "
                "%s, microband corr %.1f deg, n0 %.3f, %zu lateral segments, %llu steps, %.1f s",
                o.friction_angle_deg, o.cohesion_pa, sigma3, res.friction_angle_peak_deg,
                100 * res.peak_axial_strain, res.friction_angle_residual_deg, res.dilatancy_angle_deg, band,
                res.shear_band_correlation_angle_deg, res.porosity_initial, lat.nseg,
                static_cast<unsigned long long>(res.steps), res.wall_time_s);
  res.summary = buf;
  return res;
}

}  // namespace smear::sdem
