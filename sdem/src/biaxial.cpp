// The biaxial compression test (biaxial.hpp; SDEM.md §4.3–4.4).
#include "smear/sdem/biaxial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>

#include "smear/sdem/packing.hpp"

namespace smear::sdem {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

[[noreturn]] void bad(const std::string& field, double value, const std::string& rule) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", value);
  throw std::invalid_argument(field + " = " + buf + ": " + rule);
}

enum WallIndex { kBottom = 0, kRight = 1, kTop = 2, kLeft = 3 };

struct Box {
  double xl, xr, yb, yt;
};

Box box_of(const Simulation& sim) {
  const auto& w = sim.walls();
  return {w[kLeft].x0, w[kRight].x0, w[kBottom].y0, w[kTop].y0};
}

/// Stresses on the walls, compression positive: {σxx from the lateral walls, σyy from the platens}.
std::pair<double, double> wall_stresses(const Simulation& sim) {
  const Box b = box_of(sim);
  const double sxx = 0.5 * (sim.wall_force(kRight).fx - sim.wall_force(kLeft).fx) / (b.yt - b.yb);
  const double syy = 0.5 * (sim.wall_force(kTop).fy - sim.wall_force(kBottom).fy) / (b.xr - b.xl);
  return {sxx, syy};
}

void set_affine(Simulation& sim) {
  const Box b = box_of(sim);
  const auto& w = sim.walls();
  const double lxx = (w[kRight].vx - w[kLeft].vx) / (b.xr - b.xl);
  const double lyy = (w[kTop].vy - w[kBottom].vy) / (b.yt - b.yb);
  sim.set_affine_field(lxx, 0, 0, lyy, 0.5 * (b.xl + b.xr), 0.5 * (b.yb + b.yt),
                       0.5 * (w[kRight].vx + w[kLeft].vx), 0.5 * (w[kTop].vy + w[kBottom].vy));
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
  engine.validate();
}

EnvelopeFit fit_mohr_coulomb_envelope(const std::vector<double>& p, const std::vector<double>& q) {
  if (p.size() != q.size() || p.size() < 2)
    throw std::invalid_argument("envelope fit needs at least two (p, q) points");
  const double n = static_cast<double>(p.size());
  double sp = 0, sq = 0, spp = 0, spq = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sp += p[i];
    sq += q[i];
    spp += p[i] * p[i];
    spq += p[i] * q[i];
  }
  const double slope = (n * spq - sp * sq) / (n * spp - sp * sp);
  const double intercept = (sq - slope * sp) / n;
  EnvelopeFit f;
  const double s = std::clamp(slope, -1.0, 1.0);
  f.friction_angle_deg = std::asin(s) / kDeg;
  f.cohesion_pa = intercept / std::cos(std::asin(s));
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double e = q[i] - (intercept + slope * p[i]);
    ss_res += e * e;
    ss_tot += (q[i] - sq / n) * (q[i] - sq / n);
  }
  f.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  return f;
}

std::pair<double, double> shear_band_orientation(const std::vector<double>& x,
                                                 const std::vector<double>& y,
                                                 const std::vector<double>& gamma,
                                                 double band_width) {
  // Weights: shear strain above the median (the band stands out of the background).
  std::vector<double> sorted = gamma;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted.empty() ? 0 : sorted[sorted.size() / 2];
  std::vector<double> w(gamma.size());
  double total = 0;
  for (std::size_t i = 0; i < gamma.size(); ++i) total += (w[i] = std::max(0.0, gamma[i] - median));
  if (total <= 0) return {0.0, 0.0};
  double best_theta = 0, best_score = -1;
  std::vector<std::pair<double, double>> proj(x.size());
  for (int tenth = 5; tenth < 1800; tenth += 5) {  // θ = 0.5° ... 179.5°
    const double th = tenth * 0.1 * kDeg;
    const double mx = -std::sin(th), my = std::cos(th);
    for (std::size_t i = 0; i < x.size(); ++i) proj[i] = {x[i] * mx + y[i] * my, w[i]};
    std::sort(proj.begin(), proj.end());
    // sliding window of width band_width: the largest weight inside one band
    double inside = 0, best = 0;
    std::size_t lo = 0;
    for (std::size_t hi = 0; hi < proj.size(); ++hi) {
      inside += proj[hi].second;
      while (proj[hi].first - proj[lo].first > band_width) inside -= proj[lo++].second;
      best = std::max(best, inside);
    }
    const double score = best / total;
    if (score > best_score) {
      best_score = score;
      best_theta = tenth * 0.1;
    }
  }
  const double dip = best_theta <= 90 ? best_theta : 180.0 - best_theta;
  return {dip, best_score};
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
  const double ext = 0.4 * w0;
  std::vector<Wall> walls(4);
  walls[kBottom] = {-ext, 0, w0 + ext, 0, 1, 0, 0};
  walls[kRight] = {w0, -ext, w0, h0 + ext, 1, 0, 0};
  walls[kTop] = {-ext, h0, w0 + ext, h0, 1, 0, 0};
  walls[kLeft] = {0, -ext, 0, h0 + ext, 1, 0, 0};
  SimulationOptions eo = o.engine;
  eo.gravity_x = eo.gravity_y = 0;
  // small specimens: one thread (OpenMP barriers cost more than they save below ~20k discs)
  eo.threads = o.threads > 0 ? o.threads : (o.particles < 20000 ? 1 : 0);
  eo.seed = o.seed;
  const bool regulation = eo.regulation;
  eo.regulation = false;
  Simulation sim(std::move(s), {consolidation, platen}, walls, eo);
  const double dt = sim.dt();
  const double kn = grain.normal_stiffness_pa;
  const double sigma3 = o.confining_pa;

  // Servo: outward wall speed v = (σ_measured − σ_target)·L/(½ kn τ), τ = 1000 steps
  // (longer than a wave's transit through the specimen, so the servo does not ring).
  auto servo_speed = [&](double measured, double target, double length, double vmax) {
    const double v = (measured - target) * length / (0.5 * kn * 1000.0 * dt);
    return std::clamp(v, -vmax, vmax);
  };
  // --- isotropic consolidation -----------------------------------------------------
  const double v_consolidate = 5e-3 * o.radius_min_m / dt;
  double sxx = 0, syy = 0;
  std::uint64_t settled_checks = 0;
  for (int block = 0; block < 4000; ++block) {
    const Box b = box_of(sim);
    // far from the target: walls close at the capped speed; near it: servo
    auto speed = [&](double measured, double length) {
      if (measured < 0.5 * sigma3) return -v_consolidate;
      return servo_speed(measured, sigma3, length, v_consolidate);
    };
    const double vx = speed(sxx, b.xr - b.xl);
    const double vy = speed(syy, b.yt - b.yb);
    sim.set_wall_velocity(kLeft, -0.5 * vx, 0);
    sim.set_wall_velocity(kRight, 0.5 * vx, 0);
    sim.set_wall_velocity(kBottom, 0, -0.5 * vy);
    sim.set_wall_velocity(kTop, 0, 0.5 * vy);
    set_affine(sim);
    sim.step(50);
    std::tie(sxx, syy) = wall_stresses(sim);
    const bool near = std::fabs(sxx - sigma3) < 0.02 * sigma3 && std::fabs(syy - sigma3) < 0.02 * sigma3;
    settled_checks = near ? settled_checks + 1 : 0;
    if (settled_checks >= 10) break;
  }
  // switch to the assigned material and let the specimen find equilibrium at σ3
  sim.set_material_parameters(0, grain);
  sim.set_regulation(regulation);
  {
    const Box b = box_of(sim);
    sim.set_love_weber_porosity(
        porosity_between(sim.state(), b.xl, b.xr, b.yb, b.yt));
  }
  for (int block = 0; block < 40; ++block) {
    const Box b = box_of(sim);
    const double vx = servo_speed(sxx, sigma3, b.xr - b.xl, v_consolidate);
    const double vy = servo_speed(syy, sigma3, b.yt - b.yb, v_consolidate);
    sim.set_wall_velocity(kLeft, -0.5 * vx, 0);
    sim.set_wall_velocity(kRight, 0.5 * vx, 0);
    sim.set_wall_velocity(kBottom, 0, -0.5 * vy);
    sim.set_wall_velocity(kTop, 0, 0.5 * vy);
    set_affine(sim);
    sim.step(50);
    std::tie(sxx, syy) = wall_stresses(sim);
  }
  BiaxialResult res;
  res.confining_pa = sigma3;
  res.particles = o.particles;
  res.dt_s = dt;
  {
    const Box b = box_of(sim);
    res.porosity_initial = porosity_between(sim.state(), b.xl, b.xr, b.yb, b.yt);
  }
  // --- axial compression -----------------------------------------------------------
  const Box b0 = box_of(sim);
  const double H0 = b0.yt - b0.yb, W0 = b0.xr - b0.xl, A0 = H0 * W0;
  const double rate = o.inertial_number * std::sqrt(sigma3 / o.density_kg_m3) / d_mean;
  res.strain_rate_per_s = rate;
  const double v_lateral_max = 5.0 * rate * W0;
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
  // lateral servo: proportional + integral (the integral term carries the dilation speed)
  double v_integral = 0;
  const std::uint64_t consolidation_steps = sim.step_count();
  while (eps < o.final_axial_strain) {
    const Box b = box_of(sim);
    const double H = b.yt - b.yb;
    const double vp = 0.5 * rate * H;
    const double v_prop = servo_speed(sxx, sigma3, b.xr - b.xl, v_lateral_max);
    v_integral = std::clamp(v_integral + v_prop * (static_cast<double>(block_steps) / 2000.0),
                            -v_lateral_max, v_lateral_max);
    const double vx = std::clamp(v_prop + v_integral, -v_lateral_max, v_lateral_max);
    sim.set_wall_velocity(kBottom, 0, vp);
    sim.set_wall_velocity(kTop, 0, -vp);
    sim.set_wall_velocity(kLeft, -0.5 * vx, 0);
    sim.set_wall_velocity(kRight, 0.5 * vx, 0);
    set_affine(sim);
    sim.step(block_steps);
    std::tie(sxx, syy) = wall_stresses(sim);
    const Box bn = box_of(sim);
    eps = 1.0 - (bn.yt - bn.yb) / H0;
    if (eps >= next_record) {
      const double vol = 1.0 - (bn.yt - bn.yb) * (bn.xr - bn.xl) / A0;
      res.curve.push_back({eps, vol, syy, sxx});
      record_positions();
      next_record += o.record_interval_strain;
      if (progress) progress(eps, o.final_axial_strain);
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
  double rs = 0;
  int rn = 0;
  for (std::size_t k = 0; k < nc; ++k)
    if (res.curve[k].axial_strain >= o.final_axial_strain * 2.0 / 3.0) {
      rs += ratio[k];
      ++rn;
    }
  res.friction_angle_residual_deg = rn ? std::asin(std::clamp(rs / rn, -1.0, 1.0)) / kDeg : 0.0;
  // shear band from the incremental displacement between the peak and the end (at least
  // the last 5% of strain)
  const double window = o.band_window_strain > 0 ? o.band_window_strain : 1.0;
  const double from_strain = o.band_start_strain >= 0 ? o.band_start_strain : res.curve[kpeak].axial_strain;
  std::size_t kfrom = 0;
  while (kfrom + 1 < nc && res.curve[kfrom].axial_strain < from_strain) ++kfrom;
  kfrom = std::min(kfrom, nc > 8 ? nc - 8 : 0);
  std::size_t kto = kfrom;
  while (kto + 1 < nc && res.curve[kto].axial_strain < res.curve[kfrom].axial_strain + window) ++kto;
  const auto& xa = rec_x[kfrom];
  const auto& ya = rec_y[kfrom];
  const auto& xb = rec_x[kto];
  const auto& yb = rec_y[kto];
  const std::size_t n = xa.size();
  const double radius = 2.5 * d_mean;
  std::vector<double> gx, gy, gamma;
  const Box bf = box_of(sim);
  for (std::size_t i = 0; i < n; ++i) {
    // stay 2 d̄ away from the walls at the end
    if (xb[i] < bf.xl + 2 * d_mean || xb[i] > bf.xr - 2 * d_mean || yb[i] < bf.yb + 2 * d_mean ||
        yb[i] > bf.yt - 2 * d_mean)
      continue;
    // least squares: du = F·dx over neighbours
    double sxx_ = 0, sxy_ = 0, syy_ = 0, bxx = 0, bxy = 0, byx = 0, byy = 0;
    int cnt = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = xa[j] - xa[i], dy = ya[j] - ya[i];
      if (dx * dx + dy * dy > radius * radius || j == i) continue;
      const double dux = (xb[j] - xa[j]) - (xb[i] - xa[i]);
      const double duy = (yb[j] - ya[j]) - (yb[i] - ya[i]);
      sxx_ += dx * dx;
      sxy_ += dx * dy;
      syy_ += dy * dy;
      bxx += dux * dx;
      bxy += dux * dy;
      byx += duy * dx;
      byy += duy * dy;
      ++cnt;
    }
    const double det = sxx_ * syy_ - sxy_ * sxy_;
    if (cnt < 4 || det <= 0) continue;
    // F = B S⁻¹
    const double ixx = syy_ / det, ixy = -sxy_ / det, iyy = sxx_ / det;
    const double fxx = bxx * ixx + bxy * ixy, fxy = bxx * ixy + bxy * iyy;
    const double fyx = byx * ixx + byy * ixy, fyy = byx * ixy + byy * iyy;
    const double g = std::sqrt((fxx - fyy) * (fxx - fyy) + (fxy + fyx) * (fxy + fyx));
    gx.push_back(xb[i]);
    gy.push_back(yb[i]);
    gamma.push_back(g);
  }
  std::tie(res.shear_band_angle_deg, res.shear_band_score) =
      shear_band_orientation(gx, gy, gamma, 3.0 * d_mean);
  const auto sum = sim.summary();
  res.max_overlap_ratio = sum.max_overlap_ratio;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "phi %.1f c %.0f s3 %.0f: peak %.2f deg at %.3f, residual %.2f deg, band %.1f deg "
                "(score %.2f), n0 %.3f, %llu steps, %.1f s",
                o.friction_angle_deg, o.cohesion_pa, sigma3, res.friction_angle_peak_deg,
                res.peak_axial_strain, res.friction_angle_residual_deg, res.shear_band_angle_deg,
                res.shear_band_score, res.porosity_initial, static_cast<unsigned long long>(res.steps),
                res.wall_time_s);
  res.summary = buf;
  return res;
}

}  // namespace smear::sdem
