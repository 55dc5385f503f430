// The Simulation: owner of the particle arrays and contacts; runs one step as
// neighbour list → contact forces → particle stress → regulation → integration.
#include "smear/sdem/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "simulation_impl.hpp"
#include "smear/sdem/contact/classic_dem.hpp"
#include "smear/sdem/contact/cohesion.hpp"
#include "smear/sdem/contact/normal_spring.hpp"
#include "smear/sdem/contact/tangential_spring.hpp"
#include "smear/sdem/integrator.hpp"
#include "smear/sdem/regulation.hpp"

namespace smear::sdem {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Particle loops hand out chunks of this many particles to whichever thread is free
// (schedule(dynamic)): every iteration writes only its own particle's outputs and the only
// reductions are integer counts and a max, so the result does not depend on who ran which
// chunk, while a thread the OS has descheduled (a busy machine) no longer stalls the
// others at every barrier.
constexpr int kChunk = 1024;

[[noreturn]] void bad(const std::string& field, double value, const std::string& rule) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", value);
  throw std::invalid_argument(field + " = " + buf + ": " + rule);
}

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::size_t stride = 1) {
  std::vector<T> out(order.size() * stride);
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t k = 0; k < stride; ++k) out[i * stride + k] = v[order[i] * stride + k];
  v.swap(out);
}

/// Closest point on segment (x0,y0)-(x1,y1) to (px,py).
inline void closest_on_segment(const Wall& w, double px, double py, double& cx, double& cy) {
  const double ex = w.x1 - w.x0, ey = w.y1 - w.y0;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0 ? ((px - w.x0) * ex + (py - w.y0) * ey) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  cx = w.x0 + t * ex;
  cy = w.y0 + t * ey;
}


}  // namespace

const char* to_string(DampingMode mode) {
  switch (mode) {
    case DampingMode::none: return "none";
    case DampingMode::local_absolute: return "local_absolute";
    case DampingMode::local_affine: return "local_affine";
    case DampingMode::local_mean: return "local_mean";
  }
  return "?";
}

DampingMode damping_mode_from_string(const std::string& name) {
  for (auto m : {DampingMode::none, DampingMode::local_absolute, DampingMode::local_affine,
                 DampingMode::local_mean})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("unknown damping mode '" + name +
                              "' (none, local_absolute, local_affine, local_mean)");
}

int default_threads(std::size_t particles) { return particles < 20000 ? 1 : 0; }

void Material::validate() const {
  if (!(friction_angle_deg >= 0 && friction_angle_deg <= 89))
    bad("material '" + name + "' friction_angle_deg", friction_angle_deg, "must be in [0, 89]");
  if (!(cohesion_pa >= 0 && std::isfinite(cohesion_pa)))
    bad("material '" + name + "' cohesion_pa", cohesion_pa, "must be finite and >= 0");
  if (!(density_kg_m3 > 0 && std::isfinite(density_kg_m3)))
    bad("material '" + name + "' density_kg_m3", density_kg_m3, "must be > 0");
  if (!(normal_stiffness_pa > 0 && std::isfinite(normal_stiffness_pa)))
    bad("material '" + name + "' normal_stiffness_pa", normal_stiffness_pa, "must be > 0");
  if (!(tangential_stiffness_ratio >= 0 && tangential_stiffness_ratio <= 2))
    bad("material '" + name + "' tangential_stiffness_ratio", tangential_stiffness_ratio,
        "must be in [0, 2]");
}

void SimulationOptions::validate() const {
  if (!std::isfinite(gravity_x) || !std::isfinite(gravity_y))
    bad("gravity", gravity_x, "must be finite");
  if (!(time_step_safety > 0 && time_step_safety <= 1))
    bad("time_step_safety", time_step_safety, "must be in (0, 1]");
  if (!(time_step_s >= 0 && std::isfinite(time_step_s)))
    bad("time_step_s", time_step_s, "must be >= 0 (0 = derived)");
  if (!(damping_coefficient >= 0 && damping_coefficient < 1))
    bad("damping_coefficient", damping_coefficient, "must be in [0, 1)");
  if (!(contact_damping_ratio >= 0 && contact_damping_ratio <= 1))
    bad("contact_damping_ratio", contact_damping_ratio, "must be in [0, 1]");
  if (!(density_scaling >= 1 && std::isfinite(density_scaling)))
    bad("density_scaling", density_scaling, "must be >= 1");
  const auto in = [](auto lo, auto hi) {
    std::ostringstream s;
    s << "must be in [" << lo << ", " << hi << "]";
    return s.str();
  };
  if (regulation_smoothing_passes < 0 || regulation_smoothing_passes > kMaxSmoothingPasses)
    bad("regulation_smoothing_passes", regulation_smoothing_passes, in(0, kMaxSmoothingPasses));
  if (regulation_correction_passes < 1 || regulation_correction_passes > kMaxCorrectionPasses)
    bad("regulation_correction_passes", regulation_correction_passes, in(1, kMaxCorrectionPasses));
  if (regulation_interval < 1 || regulation_interval > kMaxRegulationInterval)
    bad("regulation_interval", regulation_interval, in(1, kMaxRegulationInterval));
  if (!(plastic_overlap_cap >= 0 && plastic_overlap_cap <= kMaxPlasticOverlapCap))
    bad("plastic_overlap_cap", plastic_overlap_cap, in(0, kMaxPlasticOverlapCap));
  if (!(porosity_n0 >= 0 && porosity_n0 < 0.9))
    bad("porosity_n0", porosity_n0, "must be in [0, 0.9)");
  if (!(verlet_skin_m >= 0 && std::isfinite(verlet_skin_m)))
    bad("verlet_skin_m", verlet_skin_m, "must be >= 0 (0 = derived)");
  if (!(contact_friction >= 0 && contact_friction <= kMaxContactFriction))
    bad("contact_friction", contact_friction, in(0, kMaxContactFriction) + " (0 = no Coulomb limit)");
  if (!(rolling_resistance >= 0 && rolling_resistance <= kMaxRollingResistance))
    bad("rolling_resistance", rolling_resistance, in(0, kMaxRollingResistance) + " (0 = none)");
  if (rolling_resistance > 0 && !rotations)
    bad("rolling_resistance", rolling_resistance, "needs rotations = true");
  if (threads < 0 || threads > 256) bad("threads", threads, "must be in [0, 256]");
}

std::string SimulationSummary::one_line() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "steps %llu, t = %.6g s, dt = %.3g s, %zu particles, %zu contacts, "
                "max overlap %.3g r, regulated %.1f%%, %.2f s wall",
                static_cast<unsigned long long>(steps), time_s, dt_s, particles, contacts,
                max_overlap_ratio, 100.0 * regulated_fraction, wall_time_s);
  return buf;
}

// ----------------------------------------------------------------------------------------
// Setup

void Simulation::Impl::resize_particle_arrays(std::size_t n) {
  for (auto* v : {&inv_mass, &grav_mass, &x_ref, &y_ref, &area})
    v->resize(n, 0.0);
  for (auto& v : smooth) v.resize(n);
  lam.resize(n);
  for (auto& v : fabric) v.resize(n, 0.0);
  weight_sum.resize(n, 0.0);
  vref_x.resize(n, 0.0);
  vref_y.resize(n, 0.0);
  corrected.resize(n, 0);
  has_wall_slot.resize(n, 0);
  wall_id.resize(n * kWallSlots, -1);
  for (auto* v : {&wall_ft, &wall_dp, &wall_fn, &wall_nx, &wall_ny, &wall_a, &wall_delta})
    v->resize(n * kWallSlots, 0.0);
  list_slot.resize(n, kNone);
}

void Simulation::Impl::recompute_params() {
  const std::size_t nm = materials.size();
  pair_params.assign(nm * nm, {});
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) {
      const Material& A = materials[a];
      const Material& B = materials[b];
      PairParams p;
      p.kn = 2.0 * A.normal_stiffness_pa * B.normal_stiffness_pa /
             (A.normal_stiffness_pa + B.normal_stiffness_pa);
      p.kt = p.kn * 0.5 * (A.tangential_stiffness_ratio + B.tangential_stiffness_ratio);
      if (A.tangential_stiffness_ratio == 0 || B.tangential_stiffness_ratio == 0) p.kt = 0;
      p.cohesion = std::min(A.cohesion_pa, B.cohesion_pa);
      pair_params[a * nm + b] = p;
    }
  wall_params = pair_params;  // walls use the same mixing with their own material
  sin_phi.resize(nm);
  cos_phi.resize(nm);
  for (std::size_t m = 0; m < nm; ++m) {
    sin_phi[m] = std::sin(materials[m].friction_angle_deg * kPi / 180.0);
    cos_phi[m] = std::cos(materials[m].friction_angle_deg * kPi / 180.0);
  }
}

void Simulation::Impl::recompute_masses() {
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double m = materials[s.material[i]].density_kg_m3 * kPi * s.radius[i] * s.radius[i];
    grav_mass[i] = m;
    inv_mass[i] = 1.0 / (m * opt.density_scaling);
    area[i] = kPi * s.radius[i] * s.radius[i] / (1.0 - opt.porosity_n0);
  }
}

void Simulation::Impl::recompute_dt() {
  double kn_max = 0;
  for (const auto& p : pair_params) kn_max = std::max(kn_max, p.kn);
  double m_min = std::numeric_limits<double>::max();
  for (double im : inv_mass) m_min = std::min(m_min, 1.0 / im);
  if (s.size() == 0) {
    double rho_min = std::numeric_limits<double>::max();
    for (const auto& m : materials) rho_min = std::min(rho_min, m.density_kg_m3);
    m_min = rho_min * opt.density_scaling * kPi * 1e-8;  // nominal 0.1 mm disc
  }
  const double derived = opt.time_step_safety * std::sqrt(m_min / kn_max);
  dt = opt.time_step_s > 0 ? opt.time_step_s : derived;
}

void Simulation::Impl::init() {
  opt.validate();
  if (materials.empty()) throw std::invalid_argument("material table is empty");
  for (const auto& m : materials) m.validate();
  const std::size_t n = s.size();
  for (auto* v : {&s.y, &s.vx, &s.vy, &s.radius, &s.ux, &s.uy, &s.sxx, &s.syy, &s.sxy})
    if (v->size() != n) throw std::invalid_argument("particle arrays have different lengths");
  if (s.omega.size() != n) s.omega.assign(n, 0.0);
  if (s.material.size() != n || s.tag.size() != n)
    throw std::invalid_argument("particle material/tag arrays have different lengths");
  if (s.id.size() != n) {
    s.id.resize(n);
    std::iota(s.id.begin(), s.id.end(), 0u);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (s.material[i] >= materials.size())
      bad("particle " + std::to_string(i) + " material", s.material[i], "is not in the table");
    if (!(s.radius[i] > 0) || !std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
      bad("particle " + std::to_string(i) + " radius", s.radius[i],
          "must be > 0 with a finite position");
    // a NaN velocity used to pass and spread through the contacts (found by helper qa)
    if (!std::isfinite(s.vx[i]) || !std::isfinite(s.vy[i]) || !std::isfinite(s.omega[i]))
      bad("particle " + std::to_string(i) + " velocity x", s.vx[i],
          "the velocity (vx, vy, omega) must be finite");
  }
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].material >= materials.size())
      bad("wall " + std::to_string(w) + " material", walls[w].material, "is not in the table");
  next_id = 0;
  for (auto id : s.id) next_id = std::max(next_id, id + 1);
  index_of_id.assign(next_id, kNone);
  for (std::size_t i = 0; i < n; ++i) {
    if (index_of_id[s.id[i]] != kNone) throw std::invalid_argument("duplicate particle id");
    index_of_id[s.id[i]] = static_cast<std::uint32_t>(i);
  }
  resolve_threads();
  resize_particle_arrays(n);
  recompute_params();
  recompute_masses();
  recompute_dt();
  double r_min = std::numeric_limits<double>::max();
  for (double r : s.radius) r_min = std::min(r_min, r);
  if (n == 0) r_min = 1e-4;
  skin = opt.verlet_skin_m > 0 ? opt.verlet_skin_m : 0.5 * r_min;
  wall_shift_x.assign(walls.size(), 0.0);
  wall_shift_y.assign(walls.size(), 0.0);
  wall_forces.assign(walls.size(), {});
  rng.s = opt.seed ^ 0x5DEECE66Dull;
  need_rebuild = true;
}

// ----------------------------------------------------------------------------------------
// Neighbour list rebuild with history transfer

void Simulation::Impl::permute_particles(const std::vector<std::uint32_t>& order) {
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.radius, &s.ux, &s.uy, &s.sxx, &s.syy, &s.sxy,
                  &s.omega, &inv_mass, &grav_mass, &area})
    permute(*v, order);
  permute(s.material, order);
  permute(s.tag, order);
  permute(s.id, order);
  permute(list_slot, order);
  permute(wall_id, order, kWallSlots);
  for (auto* v : {&wall_ft, &wall_dp}) permute(*v, order, kWallSlots);
  for (std::size_t i = 0; i < s.size(); ++i) index_of_id[s.id[i]] = static_cast<std::uint32_t>(i);
}

void Simulation::Impl::rebuild() {
  const std::size_t n = s.size();
  // Old list and history, indexed by the particles' list_slot.
  NeighbourList old = std::move(nl);
  std::vector<double> old_ft = std::move(ft), old_dp = std::move(dp), old_mr = std::move(mr);
  std::vector<std::uint8_t> old_bonded = std::move(bonded);
  double r_max = 0;
  for (double r : s.radius) r_max = std::max(r_max, r);
  if (n > 0) permute_particles(morton_order(s.x, s.y, 2.0 * r_max + skin));
  nl = NeighbourList{};
  nl.build(s.x, s.y, s.radius, skin, threads);
  const std::size_t np = nl.pairs();
  ft.assign(np, 0.0);
  dp.assign(np, 0.0);
  mr.assign(rolling_moment_pairs(), 0.0);
  bonded.assign(np, 0);
  touching.assign(np, 0);
  pc.assign(np, {});
  fn_damp.assign(np, 0.0);
  build_adjacency();
  const long ln = static_cast<long>(n);
  const bool have_old = !old.row_start.empty();
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
  for (long li = 0; li < ln; ++li) {
    const auto i = static_cast<std::size_t>(li);
    const std::uint32_t oi = list_slot[i];
    if (!have_old || oi == kNone) continue;
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t oj = list_slot[nl.partner[k]];
      if (oj == kNone) continue;
      const std::uint32_t a = std::min(oi, oj), b = std::max(oi, oj);
      for (std::uint32_t q = old.row_start[a]; q < old.row_start[a + 1]; ++q)
        if (old.partner[q] == b) {
          ft[k] = old_ft[q];  // unchanged when the pair's order flips (see compute_pair_contacts)
          dp[k] = old_dp[q];
          // the rolling moment is the one on the pair's first disc: it flips with the order
          if (!mr.empty() && !old_mr.empty()) mr[k] = oi < oj ? old_mr[q] : -old_mr[q];
          bonded[k] = old_bonded[q];
          break;
        }
    }
  }
  // Wall slots: walls within r + skin, in wall order, keeping their history. Forces are
  // recomputed for the particles that have a slot (collect_wall_particles); all others 0.
  std::fill(wall_fn.begin(), wall_fn.end(), 0.0);
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
  for (long li = 0; li < ln; ++li) {
    const auto i = static_cast<std::size_t>(li);
    std::int16_t ids[kWallSlots];
    double hft[kWallSlots], hdp[kWallSlots];
    int used = 0;
    for (std::size_t w = 0; w < walls.size() && used < kWallSlots; ++w) {
      double cx, cy;
      closest_on_segment(walls[w], s.x[i], s.y[i], cx, cy);
      const double ddx = cx - s.x[i], ddy = cy - s.y[i];
      const double cut = s.radius[i] + skin;
      if (ddx * ddx + ddy * ddy >= cut * cut) continue;
      ids[used] = static_cast<std::int16_t>(w);
      hft[used] = 0;
      hdp[used] = 0;
      for (int q = 0; q < kWallSlots; ++q)
        if (wall_id[i * kWallSlots + q] == static_cast<std::int16_t>(w)) {
          hft[used] = wall_ft[i * kWallSlots + q];
          hdp[used] = wall_dp[i * kWallSlots + q];
        }
      ++used;
    }
    for (int q = 0; q < kWallSlots; ++q) {
      wall_id[i * kWallSlots + q] = q < used ? ids[q] : -1;
      wall_ft[i * kWallSlots + q] = q < used ? hft[q] : 0.0;
      wall_dp[i * kWallSlots + q] = q < used ? hdp[q] : 0.0;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    list_slot[i] = static_cast<std::uint32_t>(i);
    x_ref[i] = s.x[i];
    y_ref[i] = s.y[i];
  }
  collect_wall_particles();
  std::fill(wall_shift_x.begin(), wall_shift_x.end(), 0.0);
  std::fill(wall_shift_y.begin(), wall_shift_y.end(), 0.0);
  need_rebuild = false;
  ++rebuilds;
}

// ----------------------------------------------------------------------------------------
// Contact forces

void Simulation::Impl::compute_pair_contacts() {
  const std::size_t n = s.size();
  // Sets pair k's touching flag; a change flags both discs for compaction. i's thread flags
  // j too, which another thread may be flagging: relaxed atomic stores of 1 (the flags are
  // read after the parallel loop ends).
  auto set_touching = [this](std::uint32_t k, std::size_t a, std::size_t b, std::uint8_t now) {
    if (touching[k] != now) {
      std::atomic_ref<std::uint8_t>(touch_dirty[a]).store(1, std::memory_order_relaxed);
      std::atomic_ref<std::uint8_t>(touch_dirty[b]).store(1, std::memory_order_relaxed);
    }
    touching[k] = now;
  };
  const std::size_t nm = materials.size();
  const long ln = static_cast<long>(n);
  const double zeta = opt.contact_damping_ratio;
  const double h = dt;
  const double mu = opt.contact_friction;
  const bool rolling = !mr.empty();
  const double eta = opt.rolling_resistance;
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
  for (long li = 0; li < ln; ++li) {
    const auto i = static_cast<std::size_t>(li);
    const double xi = s.x[i], yi = s.y[i], ri = s.radius[i];
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      const double dx = s.x[j] - xi, dy = s.y[j] - yi;
      const double d2 = dx * dx + dy * dy;
      const double rsum = ri + s.radius[j];
      if (!bonded[k] && d2 >= rsum * rsum) {
        set_touching(k, i, j, 0);
        ft[k] = 0;
        dp[k] = 0;
        if (rolling) mr[k] = 0;
        pc[k].fn = 0;
        continue;
      }
      const PairParams& pp = pair_params[s.material[i] * nm + s.material[j]];
      const double d = std::sqrt(d2);
      const double ux = dx / d, uy = dy / d;
      const double overlap = rsum - d;
      const double limit = contact::tension_limit(pp.cohesion, ri, s.radius[j]);
      if (limit > 0 && overlap > 0) bonded[k] = 1;
      const double dvx = s.vx[j] - s.vx[i], dvy = s.vy[j] - s.vy[i];
      const double approach = -(dvx * ux + dvy * uy);
      const double mred = 1.0 / (inv_mass[i] + inv_mass[j]);
      const double fel = contact::normal_spring_force({pp.kn, 0.0}, overlap, dp[k], 0.0, mred);
      const auto outcome = contact::apply_tension_limit(fel, bonded[k] != 0, limit);
      if (!outcome.bonded && outcome.fn <= 0.0) {
        // Open contact: no force. Forget the history once the discs no longer overlap.
        bonded[k] = 0;
        set_touching(k, i, j, 0);
        pc[k].fn = 0;
        ft[k] = 0;
        if (rolling) mr[k] = 0;
        if (overlap <= 0) dp[k] = 0;
        continue;
      }
      bonded[k] = outcome.bonded ? 1 : 0;
      double fdamp = 0;
      if (zeta > 0) fdamp = 2.0 * zeta * std::sqrt(pp.kn * mred) * approach;
      if (!outcome.bonded && outcome.fn + fdamp < 0) fdamp = -outcome.fn;
      const double ai = ri - 0.5 * overlap, aj = s.radius[j] - 0.5 * overlap;
      const double tx = -uy, ty = ux;
      const double vt = dvx * tx + dvy * ty - s.omega[i] * ai - s.omega[j] * aj;
      ft[k] = contact::tangential_spring_force({pp.kt}, ft[k], vt, h);
      // vt, ft and the normal change sign together when i and j swap roles, so ft is
      // the same for either order of the pair (rebuild() relies on it).
      ft[k] = contact::coulomb_limited(ft[k], outcome.fn, mu);
      if (rolling)
        mr[k] = contact::rolling_moment(mr[k], pp.kt, contact::rolling_radius(ri, s.radius[j]),
                                        s.omega[i], s.omega[j], h, eta, outcome.fn);
      pc[k] = {outcome.fn + fdamp, ux, uy, overlap};
      fn_damp[k] = fdamp;
      set_touching(k, i, j, 1);
    }
  }
}

void Simulation::Impl::compute_wall_contacts() {
  if (walls.empty()) return;
  const std::size_t nm = materials.size();
  // Slots of particles without a wall stay empty (wall_fn = 0) from the last rebuild on.
  const long lw = static_cast<long>(wall_particles.size());
  const double zeta = opt.contact_damping_ratio;
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
  for (long lq = 0; lq < lw; ++lq) {
    const std::size_t i = wall_particles[static_cast<std::size_t>(lq)];
    for (int q = 0; q < kWallSlots; ++q) {
      const std::size_t slot = i * kWallSlots + q;
      const int w = wall_id[slot];
      wall_fn[slot] = 0;
      if (w < 0) continue;
      const Wall& wall = walls[static_cast<std::size_t>(w)];
      double cx, cy;
      closest_on_segment(wall, s.x[i], s.y[i], cx, cy);
      const double dx = cx - s.x[i], dy = cy - s.y[i];
      const double d = std::sqrt(dx * dx + dy * dy);
      const double overlap = s.radius[i] - d;
      if (overlap <= 0 || d <= 0) {
        wall_ft[slot] = 0;
        wall_dp[slot] = 0;
        continue;
      }
      const PairParams& pp = wall_params[wall.material * nm + s.material[i]];
      const double ux = dx / d, uy = dy / d;  // particle -> wall
      const double dvx = wall.vx - s.vx[i], dvy = wall.vy - s.vy[i];
      const double approach = -(dvx * ux + dvy * uy);
      const double mred = 1.0 / inv_mass[i];
      double fel = contact::normal_spring_force({pp.kn, 0.0}, overlap, wall_dp[slot], 0.0, mred);
      if (fel <= 0) {
        wall_ft[slot] = 0;
        continue;
      }
      double fdamp = zeta > 0 ? 2.0 * zeta * std::sqrt(pp.kn * mred) * approach : 0.0;
      if (fel + fdamp < 0) fdamp = -fel;
      const double tx = -uy, ty = ux;
      const double vt = dvx * tx + dvy * ty - s.omega[i] * d;
      wall_ft[slot] = contact::tangential_spring_force({pp.kt}, wall_ft[slot], vt, dt);
      wall_fn[slot] = fel + fdamp;
      wall_nx[slot] = ux;
      wall_ny[slot] = uy;
      wall_a[slot] = d;
      wall_delta[slot] = overlap;
    }
  }
}

// ----------------------------------------------------------------------------------------
// Love–Weber particle stress: σp = (1/Ap) Σc sym(lpc ⊗ fc) (docs/design/SDEM.md §1), tension positive.

void Simulation::Impl::build_adjacency() {
  const std::size_t n = s.size();
  adj_start.assign(n + 1, 0);
  touch_rows.assign(n, 0);
  touch_count.assign(n, 0);
  touch_dirty.assign(n, 1);
  if (nl.row_start.size() != n + 1) return;
  for (std::size_t i = 0; i < n; ++i)
    adj_start[i + 1] = adj_start[i] + (nl.row_start[i + 1] - nl.row_start[i]) +
                       (nl.col_start[i + 1] - nl.col_start[i]);
  adj_pair.resize(adj_start[n]);
  adj_other.resize(adj_start[n]);
  tadj_pair.resize(adj_start[n]);
  tadj_other.resize(adj_start[n]);
  const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
  for (long li = 0; li < ln; ++li) {
    const auto i = static_cast<std::size_t>(li);
    std::uint32_t e = adj_start[i];
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k, ++e) {
      adj_pair[e] = k;
      adj_other[e] = nl.partner[k];
    }
    for (std::uint32_t c = nl.col_start[i]; c < nl.col_start[i + 1]; ++c, ++e) {
      adj_pair[e] = nl.col_pair[c];
      adj_other[e] = nl.first[nl.col_pair[c]];
    }
  }
}

void Simulation::Impl::collect_wall_particles() {
  wall_particles.clear();
  has_wall_slot.assign(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int q = 0; q < kWallSlots; ++q)
      if (wall_id[i * kWallSlots + q] >= 0) {
        wall_particles.push_back(static_cast<std::uint32_t>(i));
        has_wall_slot[i] = 1;
        break;
      }
}

void Simulation::Impl::resolve_threads() {
  threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
}

void Simulation::Impl::compact_touching(std::size_t i) {
  if (touch_dirty[i]) {  // else last step's list is still the touching set
    touch_dirty[i] = 0;
    const std::uint32_t e0 = adj_start[i];
    const std::uint32_t e_mid = e0 + (nl.row_start[i + 1] - nl.row_start[i]);
    std::uint32_t out = e0;
    for (std::uint32_t e = e0; e < adj_start[i + 1]; ++e) {
      if (e == e_mid) touch_rows[i] = out - e0;
      const std::uint32_t k = adj_pair[e];
      tadj_pair[out] = k;
      tadj_other[out] = adj_other[e];
      out += touching[k];
    }
    if (e_mid == adj_start[i + 1]) touch_rows[i] = out - e0;
    touch_count[i] = out - e0;
  }
  if (opt.damping == DampingMode::local_mean) neighbour_mean_velocity(i);
}

void Simulation::Impl::compact_contacts() {
  const long ln = static_cast<long>(s.size());
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
  for (long li = 0; li < ln; ++li) compact_touching(static_cast<std::size_t>(li));
}

void Simulation::Impl::neighbour_mean_velocity(std::size_t i) {
  // v_ref of local_mean damping: mean velocity of i and its contact neighbours (velocities
  // do not change between the contact sweep and the integration).
  double sx = s.vx[i], sy = s.vy[i];
  const std::uint32_t e0 = adj_start[i];
  for (std::uint32_t e = e0; e < e0 + touch_count[i]; ++e) {
    sx += s.vx[tadj_other[e]];
    sy += s.vy[tadj_other[e]];
  }
  const int cnt = 1 + static_cast<int>(touch_count[i]);
  vref_x[i] = sx / cnt;
  vref_y[i] = sy / cnt;
}

void Simulation::Impl::compute_stress(std::vector<double>* out[3], bool fabric_too, bool compact) {
  const std::size_t n = s.size();
  const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
  for (long li = 0; li < ln; ++li) {
    const auto i = static_cast<std::size_t>(li);
    double sxx = 0, syy = 0, sxy = 0;
    double gxx = 0, gyy = 0, gxy = 0, w = area[i];
    // sym(n ⊗ f) with f = −fn n + ft t, t = (−ny, nx); weighted by the lever arm a.
    auto add = [&](double a, double f_n, double f_t, double ux, double uy) {
      sxx += a * (-f_n * ux * ux - f_t * ux * uy);
      syy += a * (-f_n * uy * uy + f_t * ux * uy);
      sxy += a * (-f_n * ux * uy + 0.5 * f_t * (ux * ux - uy * uy));
      if (fabric_too) {
        gxx += a * a * ux * ux;
        gyy += a * a * uy * uy;
        gxy += a * a * ux * uy;
      }
    };
    const double ri = s.radius[i];
    if (compact) compact_touching(i);  // in this sweep, while i's entries are in cache
    for (std::uint32_t e = adj_start[i]; e < adj_start[i] + touch_count[i]; ++e) {
      const std::uint32_t k = tadj_pair[e];
      const PairStep& c = pc[k];
      add(ri - 0.5 * c.delta, c.fn, ft[k], c.nx, c.ny);
      if (fabric_too) w += area[tadj_other[e]];
    }
    for (int q = 0; q < (has_wall_slot[i] ? kWallSlots : 0); ++q) {
      const std::size_t slot = i * kWallSlots + q;
      if (wall_fn[slot] != 0)
        add(wall_a[slot], wall_fn[slot], wall_ft[slot], wall_nx[slot], wall_ny[slot]);
    }
    const double inv_a = 1.0 / area[i];
    (*out[0])[i] = sxx * inv_a;
    (*out[1])[i] = syy * inv_a;
    (*out[2])[i] = sxy * inv_a;
    if (fabric_too) {
      fabric[0][i] = gxx;
      fabric[1][i] = gyy;
      fabric[2][i] = gxy;
      weight_sum[i] = w;
      // first smoothing iterate Ap σp (regulate())
      smooth[1][i] = {area[i] * (*out[0])[i], area[i] * (*out[1])[i], area[i] * (*out[2])[i], 0.0};
    }
  }
}

// ----------------------------------------------------------------------------------------
// Mohr–Coulomb regulation (docs/design/SDEM.md starting recipe, steps 2–5; docs/sdem.md)

void Simulation::Impl::regulate() {
  const std::size_t n = s.size();
  const long ln = static_cast<long>(n);
  const std::size_t nm = materials.size();
  long count_corrected = 0;
  // Steps 3–4 for particle i with smoothed stress (sxx, syy, sxy): excess E, and Λ from
  // ½(GΛ + ΛG) = −Ap E with the fabric G of compute_stress (regularised by 5% of its trace).
  auto excess_to_lambda = [&](std::size_t i, double sxx, double syy, double sxy) -> int {
    const std::uint16_t m = s.material[i];
    const Stress2 E = mohr_coulomb_excess({sxx, syy, sxy}, sin_phi[m], cos_phi[m],
                                          materials[m].cohesion_pa);
    lam[i] = {0.0, 0.0, 0.0, s.radius[i]};
    corrected[i] = 0;
    if (E.xx == 0 && E.yy == 0 && E.xy == 0) return 0;
    Stress2 G{fabric[0][i], fabric[1][i], fabric[2][i]};
    const double tr = G.xx + G.yy;
    if (tr <= 0) return 0;
    G.xx += 0.05 * tr;
    G.yy += 0.05 * tr;
    const double A = area[i];
    const Stress2 L = solve_fabric_sylvester(G, {-A * E.xx, -A * E.yy, -A * E.xy});
    lam[i].xx = L.xx;
    lam[i].yy = L.yy;
    lam[i].xy = L.xy;
    corrected[i] = 1;
    return 1;
  };
  for (int pass = 0; pass < opt.regulation_correction_passes; ++pass) {
    std::vector<double>* sig[3] = {&s.sxx, &s.syy, &s.sxy};
    if (pass > 0) compute_stress(sig, true);
    long corrected_now = 0;
    const int passes = opt.regulation_smoothing_passes;
    if (passes == 0) {
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads) reduction(+ : corrected_now)
      for (long li = 0; li < ln; ++li) {
        const auto i = static_cast<std::size_t>(li);
        corrected_now += excess_to_lambda(i, s.sxx[i], s.syy[i], s.sxy[i]);
      }
    } else {
      // Step 2: area-weighted smoothing over contact neighbours, σ̄i = Σ Aq σq / Σ Aq over
      // i and its contact neighbours, `passes` times. The iterates are kept as Aq σq
      // (ping-pong in smooth[]; compute_stress wrote the first); the last pass goes
      // straight on to steps 3–4.
      const SmoothIterate* cur = smooth[1].data();
      int ping = 0;
      for (int sp = 0; sp < passes; ++sp) {
        const bool last = sp + 1 == passes;
        SmoothIterate* nxt = smooth[ping].data();
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads) reduction(+ : corrected_now)
        for (long li = 0; li < ln; ++li) {
          const auto i = static_cast<std::size_t>(li);
          double a = cur[i].xx, b = cur[i].yy, c = cur[i].xy;
          for (std::uint32_t e = adj_start[i]; e < adj_start[i] + touch_count[i]; ++e) {
            const SmoothIterate& q = cur[tadj_other[e]];
            a += q.xx;
            b += q.yy;
            c += q.xy;
          }
          const double w = weight_sum[i];
          const double sa = a / w, sb = b / w, sc = c / w;
          if (last) {
            corrected_now += excess_to_lambda(i, sa, sb, sc);
          } else {
            nxt[i] = {area[i] * sa, area[i] * sb, area[i] * sc, 0.0};
          }
        }
        cur = nxt;
        ping ^= 1;
      }
    }
    if (pass == 0) count_corrected = corrected_now;
    if (corrected_now == 0) break;
    // Step 4 continued: contact force changes, δf_c(on i) = ½(ai Λi + aj Λj)·n, normal
    // force clamped at the tension limit, plastic overlap capped; stored as history.
    const double cap_frac = opt.plastic_overlap_cap;
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
    for (long li = 0; li < ln; ++li) {
      const auto i = static_cast<std::size_t>(li);
      const double ri = s.radius[i];
      for (std::uint32_t e = adj_start[i]; e < adj_start[i] + touch_rows[i]; ++e) {
        const std::uint32_t k = tadj_pair[e];
        const std::uint32_t j = tadj_other[e];
        if (!corrected[i] && !corrected[j]) continue;
        PairStep& pk = pc[k];
        const double ux = pk.nx, uy = pk.ny;
        const LambdaRecord& lam_i = lam[i];
        const LambdaRecord& lam_j = lam[j];  // Λ and radius of j: one cache line
        const double rj = lam_j.radius;
        const double ai = ri - 0.5 * pk.delta, aj = rj - 0.5 * pk.delta;
        const double lxx = 0.5 * (ai * lam_i.xx + aj * lam_j.xx);
        const double lyy = 0.5 * (ai * lam_i.yy + aj * lam_j.yy);
        const double lxy = 0.5 * (ai * lam_i.xy + aj * lam_j.xy);
        const double dfx = lxx * ux + lxy * uy, dfy = lxy * ux + lyy * uy;
        const PairParams& pp = pair_params[s.material[i] * nm + s.material[j]];
        const double limit = bonded[k] ? contact::tension_limit(pp.cohesion, ri, rj) : 0.0;
        double fel = pk.fn - fn_damp[k] - (dfx * ux + dfy * uy);
        // frictionless pairs (kt = 0) carry no tangential force, corrected or not
        double f_t = pp.kt > 0 ? ft[k] + (-dfx * uy + dfy * ux) : 0.0;
        if (fel < -limit) {
          fel = -limit;
          f_t = 0;
        }
        const double cap = cap_frac * 0.5 * (ri + rj);
        double plastic = pk.delta - fel / pp.kn;
        if (plastic > cap) {
          plastic = cap;
          fel = pp.kn * (pk.delta - cap);
        } else if (plastic < -cap) {
          plastic = -cap;
          fel = pp.kn * (pk.delta + cap);
        }
        dp[k] = plastic;
        ft[k] = f_t;
        pk.fn = fel + fn_damp[k];
      }
      if (!corrected[i] || !has_wall_slot[i]) continue;
      for (int q = 0; q < kWallSlots; ++q) {
        const std::size_t slot = i * kWallSlots + q;
        if (wall_fn[slot] == 0) continue;
        const int w = wall_id[slot];
        const double ux = wall_nx[slot], uy = wall_ny[slot], a = wall_a[slot];
        const double dfx = a * (lam[i].xx * ux + lam[i].xy * uy);
        const double dfy = a * (lam[i].xy * ux + lam[i].yy * uy);
        const PairParams& pp = wall_params[walls[static_cast<std::size_t>(w)].material * nm + s.material[i]];
        double fel = wall_fn[slot] - (dfx * ux + dfy * uy);
        double f_t = pp.kt > 0 ? wall_ft[slot] + (-dfx * uy + dfy * ux) : 0.0;
        if (fel < 0) {
          fel = 0;
          f_t = 0;
        }
        const double cap = cap_frac * ri;
        double plastic = wall_delta[slot] - fel / pp.kn;
        if (plastic > cap) {
          plastic = cap;
          fel = pp.kn * (wall_delta[slot] - cap);
        } else if (plastic < -cap) {
          plastic = -cap;
          fel = pp.kn * (wall_delta[slot] + cap);
        }
        wall_dp[slot] = plastic;
        wall_ft[slot] = f_t;
        wall_fn[slot] = fel > 0 ? fel : 0.0;
      }
    }
  }
  regulated_fraction = n ? static_cast<double>(count_corrected) / static_cast<double>(n) : 0.0;
}

// ----------------------------------------------------------------------------------------
// Integration (integrator.hpp)

void Simulation::Impl::integrate() {
  const std::size_t n = s.size();
  const long ln = static_cast<long>(n);
  // Reference velocity of local damping: local_mean's was taken in the contact sweep
  // (neighbour_mean_velocity); the affine field here; none/absolute use 0.
  if (opt.damping == DampingMode::local_affine) {
    const double* L = affine;
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads)
    for (long li = 0; li < ln; ++li) {
      const auto i = static_cast<std::size_t>(li);
      vref_x[i] = L[0] * (s.x[i] - L[4]) + L[1] * (s.y[i] - L[5]) + L[6];
      vref_y[i] = L[2] * (s.x[i] - L[4]) + L[3] * (s.y[i] - L[5]) + L[7];
    }
  }
  const bool zero_ref = opt.damping != DampingMode::local_affine && opt.damping != DampingMode::local_mean;
  const double alpha = opt.damping == DampingMode::none ? 0.0 : opt.damping_coefficient;
  const double half_skin2 = 0.25 * skin * skin;
  int moved_far = 0;
  const bool rolling = !mr.empty();
  // Net contact force and torque per particle, summed in a fixed order (row pairs, column
  // pairs, wall slots), then the particle is advanced in the same sweep: the gather reads
  // only pair and wall data, never another particle's position or velocity.
#pragma omp parallel for schedule(dynamic, kChunk) num_threads(threads) reduction(max : moved_far)
  for (long li = 0; li < ln; ++li) {
    const auto i = static_cast<std::size_t>(li);
    double fxi = 0, fyi = 0, ti = 0;
    const double ri = s.radius[i];
    const std::uint32_t e0 = adj_start[i];
    const std::uint32_t e_mid = e0 + touch_rows[i];
    for (std::uint32_t e = e0; e < e_mid; ++e) {
      const std::uint32_t k = tadj_pair[e];
      const PairStep& c = pc[k];
      // force on i: −fn n + ft t
      fxi += -c.fn * c.nx - ft[k] * c.ny;
      fyi += -c.fn * c.ny + ft[k] * c.nx;
      ti += (ri - 0.5 * c.delta) * ft[k];
      if (rolling) ti += mr[k];
    }
    for (std::uint32_t e = e_mid; e < e0 + touch_count[i]; ++e) {
      const std::uint32_t k = tadj_pair[e];
      const PairStep& c = pc[k];
      fxi += c.fn * c.nx + ft[k] * c.ny;
      fyi += c.fn * c.ny - ft[k] * c.nx;
      ti += (ri - 0.5 * c.delta) * ft[k];
      if (rolling) ti -= mr[k];
    }
    for (int q = 0; q < (has_wall_slot[i] ? kWallSlots : 0); ++q) {
      const std::size_t slot = i * kWallSlots + q;
      if (wall_fn[slot] == 0) continue;
      fxi += -wall_fn[slot] * wall_nx[slot] - wall_ft[slot] * wall_ny[slot];
      fyi += -wall_fn[slot] * wall_ny[slot] + wall_ft[slot] * wall_nx[slot];
      ti += wall_a[slot] * wall_ft[slot];
    }
    // the net force and torque are used here only, so they are not stored per particle
    advance_particle(s, i, fxi + grav_mass[i] * opt.gravity_x, fyi + grav_mass[i] * opt.gravity_y,
                     ti, inv_mass[i], zero_ref ? 0.0 : vref_x[i],
                     zero_ref ? 0.0 : vref_y[i], alpha, dt, opt.rotations);
    const double ddx = s.x[i] - x_ref[i], ddy = s.y[i] - y_ref[i];
    if (ddx * ddx + ddy * ddy > half_skin2) moved_far = 1;
  }
  // Walls: forces (serial, fixed order) and motion.
  for (auto& wf : wall_forces) wf = {};
  for (const std::uint32_t i : wall_particles)
    for (int q = 0; q < kWallSlots; ++q) {
      const std::size_t slot = i * kWallSlots + q;
      if (wall_fn[slot] == 0) continue;
      WallForce& wf = wall_forces[static_cast<std::size_t>(wall_id[slot])];
      wf.fx += wall_fn[slot] * wall_nx[slot] + wall_ft[slot] * wall_ny[slot];
      wf.fy += wall_fn[slot] * wall_ny[slot] - wall_ft[slot] * wall_nx[slot];
      ++wf.contacts;
    }
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].x0 += walls[w].vx * dt;
    walls[w].x1 += walls[w].vx * dt;
    walls[w].y0 += walls[w].vy * dt;
    walls[w].y1 += walls[w].vy * dt;
    wall_shift_x[w] += walls[w].vx * dt;
    wall_shift_y[w] += walls[w].vy * dt;
    if (wall_shift_x[w] * wall_shift_x[w] + wall_shift_y[w] * wall_shift_y[w] > half_skin2)
      moved_far = 1;
  }
  if (moved_far) need_rebuild = true;
}

void Simulation::Impl::one_step() {
  if (need_rebuild) rebuild();
  compute_pair_contacts();
  compute_wall_contacts();
  const bool reg = opt.regulation && (steps % static_cast<std::uint64_t>(opt.regulation_interval) == 0);
  if (reg) {
    std::vector<double>* sig[3] = {&s.sxx, &s.syy, &s.sxy};
    compute_stress(sig, true, true);
    regulate();
    stress_stale = true;  // forces changed since the stress was computed
  } else {
    compact_contacts();
    stress_stale = true;
  }
  integrate();
  time += dt;
  ++steps;
}

// ----------------------------------------------------------------------------------------
// Public interface

Simulation::Simulation(ParticleState particles, MaterialTable materials, std::vector<Wall> walls,
                       SimulationOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = options;
  impl_->s = std::move(particles);
  impl_->materials = std::move(materials);
  impl_->walls = std::move(walls);
  impl_->init();
}
Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::step(std::uint64_t n) {
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < n; ++k) impl_->one_step();
  impl_->wall_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double Simulation::time() const { return impl_->time; }
std::uint64_t Simulation::step_count() const { return impl_->steps; }
double Simulation::dt() const { return impl_->dt; }
const SimulationOptions& Simulation::options() const { return impl_->opt; }

SimulationSummary Simulation::summary() const {
  const Impl& m = *impl_;
  SimulationSummary out;
  out.steps = m.steps;
  out.time_s = m.time;
  out.dt_s = m.dt;
  out.particles = m.s.size();
  double rsum = 0;
  for (double r : m.s.radius) rsum += r;
  const double r_mean = m.s.size() ? rsum / static_cast<double>(m.s.size()) : 1.0;
  for (std::size_t k = 0; k < m.touching.size(); ++k)
    if (m.touching[k]) {
      ++out.contacts;
      out.max_overlap_ratio = std::max(out.max_overlap_ratio, m.pc[k].delta / r_mean);
    }
  out.neighbour_rebuilds = m.rebuilds;
  out.regulated_fraction = m.regulated_fraction;
  out.wall_time_s = m.wall_time;
  std::size_t bytes = 0;
  auto add = [&](const auto& v) { bytes += v.capacity() * sizeof(v[0]); };
  for (const auto* v : {&m.s.x, &m.s.y, &m.s.vx, &m.s.vy, &m.s.radius, &m.s.ux, &m.s.uy, &m.s.sxx,
                        &m.s.syy, &m.s.sxy, &m.s.omega, &m.inv_mass, &m.grav_mass,
                        &m.x_ref, &m.y_ref, &m.area, &m.wall_ft, &m.wall_dp, &m.wall_fn,
                        &m.wall_nx, &m.wall_ny, &m.wall_a, &m.wall_delta, &m.ft, &m.dp, &m.mr, &m.fn_damp})
    add(*v);
  for (const auto& v : m.smooth) add(v);
  add(m.lam);
  for (const auto& v : m.fabric) add(v);
  add(m.weight_sum); add(m.vref_x); add(m.vref_y); add(m.pc); add(m.adj_start); add(m.adj_pair); add(m.adj_other);
  add(m.touch_rows); add(m.touch_count); add(m.tadj_pair); add(m.tadj_other);
  add(m.s.material); add(m.s.tag); add(m.s.id); add(m.corrected); add(m.list_slot);
  add(m.wall_id); add(m.has_wall_slot); add(m.bonded); add(m.touching); add(m.touch_dirty); add(m.index_of_id);
  add(m.nl.row_start); add(m.nl.partner); add(m.nl.first); add(m.nl.col_start); add(m.nl.col_pair);
  out.memory_bytes = bytes;
  return out;
}

const ParticleState& Simulation::state() const {
  Impl& m = *impl_;
  if (m.stress_stale && m.nl.row_start.size() == m.s.size() + 1) {
    std::vector<double>* sig[3] = {&m.s.sxx, &m.s.syy, &m.s.sxy};
    m.compute_stress(sig);
    m.stress_stale = false;
  }
  return m.s;
}

std::size_t Simulation::index_of(std::uint32_t id) const {
  if (id >= impl_->index_of_id.size() || impl_->index_of_id[id] == kNone) return SIZE_MAX;
  return impl_->index_of_id[id];
}

void Simulation::set_material(std::size_t index, std::uint16_t material) {
  Impl& m = *impl_;
  if (index >= m.s.size()) throw std::out_of_range("set_material: particle index out of range");
  if (material >= m.materials.size()) throw std::out_of_range("set_material: no such material");
  m.s.material[index] = material;
  const double mass = m.materials[material].density_kg_m3 * kPi * m.s.radius[index] * m.s.radius[index];
  m.grav_mass[index] = mass;
  m.inv_mass[index] = 1.0 / (mass * m.opt.density_scaling);
}

void Simulation::set_tag(std::size_t index, std::uint16_t tag) {
  if (index >= impl_->s.size()) throw std::out_of_range("set_tag: particle index out of range");
  impl_->s.tag[index] = tag;
}

void Simulation::set_velocity(std::size_t index, double vx, double vy) {
  if (index >= impl_->s.size()) throw std::out_of_range("set_velocity: index out of range");
  if (!std::isfinite(vx) || !std::isfinite(vy))
    throw std::invalid_argument("set_velocity: the velocity must be finite");
  impl_->s.vx[index] = vx;
  impl_->s.vy[index] = vy;
}

std::uint32_t Simulation::add_particle(double x, double y, double radius, std::uint16_t material,
                                       std::uint16_t tag, double vx, double vy) {
  Impl& m = *impl_;
  if (material >= m.materials.size()) throw std::out_of_range("add_particle: no such material");
  if (!(radius > 0) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(vx) || !std::isfinite(vy))
    throw std::invalid_argument("add_particle: radius must be > 0, the position and velocity finite");
  const std::uint32_t id = m.next_id++;
  m.s.push_back(x, y, radius, material, tag);
  m.s.id.back() = id;
  m.s.vx.back() = vx;
  m.s.vy.back() = vy;
  const std::size_t n = m.s.size();
  m.resize_particle_arrays(n);
  m.list_slot[n - 1] = kNone;
  for (int q = 0; q < kWallSlots; ++q) m.wall_id[(n - 1) * kWallSlots + q] = -1;
  m.index_of_id.push_back(static_cast<std::uint32_t>(n - 1));
  const double mass = m.materials[material].density_kg_m3 * kPi * radius * radius;
  m.grav_mass[n - 1] = mass;
  m.inv_mass[n - 1] = 1.0 / (mass * m.opt.density_scaling);
  m.area[n - 1] = kPi * radius * radius / (1.0 - m.opt.porosity_n0);
  if (m.opt.time_step_s == 0) {
    double kn_max = 0;
    for (const auto& p : m.pair_params) kn_max = std::max(kn_max, p.kn);
    m.dt = std::min(m.dt, m.opt.time_step_safety * std::sqrt(mass * m.opt.density_scaling / kn_max));
  }
  m.need_rebuild = true;
  return id;
}

std::size_t Simulation::remove_outside(double x_lo, double x_hi, double y_lo, double y_hi) {
  Impl& m = *impl_;
  std::vector<std::uint32_t> keep;
  keep.reserve(m.s.size());
  for (std::size_t i = 0; i < m.s.size(); ++i) {
    if (m.s.x[i] >= x_lo && m.s.x[i] <= x_hi && m.s.y[i] >= y_lo && m.s.y[i] <= y_hi)
      keep.push_back(static_cast<std::uint32_t>(i));
    else
      m.index_of_id[m.s.id[i]] = kNone;
  }
  const std::size_t removed = m.s.size() - keep.size();
  if (removed == 0) return 0;
  m.permute_particles(keep);
  m.resize_particle_arrays(keep.size());
  m.need_rebuild = true;
  return removed;
}

void Simulation::scale_radii(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) bad("scale_radii factor", factor, "must be > 0");
  Impl& m = *impl_;
  for (double& r : m.s.radius) r *= factor;
  m.recompute_masses();
  m.recompute_dt();
  m.need_rebuild = true;
}

void Simulation::reset_displacement() {
  std::fill(impl_->s.ux.begin(), impl_->s.ux.end(), 0.0);
  std::fill(impl_->s.uy.begin(), impl_->s.uy.end(), 0.0);
}

double Simulation::kinetic_energy() const {
  const Impl& m = *impl_;
  double e = 0;
  for (std::size_t i = 0; i < m.s.size(); ++i) {
    const double v2 = m.s.vx[i] * m.s.vx[i] + m.s.vy[i] * m.s.vy[i];
    const double mass = 1.0 / m.inv_mass[i];
    e += 0.5 * mass * v2;
    if (m.opt.rotations) e += 0.25 * mass * m.s.radius[i] * m.s.radius[i] * m.s.omega[i] * m.s.omega[i];
  }
  return e;
}

double Simulation::max_speed() const {
  double v2 = 0;
  const auto& s = impl_->s;
  for (std::size_t i = 0; i < s.size(); ++i) v2 = std::max(v2, s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
  return std::sqrt(v2);
}

const MaterialTable& Simulation::materials() const { return impl_->materials; }

void Simulation::set_material_parameters(std::uint16_t mat, const Material& material) {
  Impl& m = *impl_;
  if (mat >= m.materials.size()) throw std::out_of_range("set_material_parameters: no such material");
  material.validate();
  m.materials[mat] = material;
  m.recompute_params();
  m.recompute_masses();
  m.recompute_dt();
}

const std::vector<Wall>& Simulation::walls() const { return impl_->walls; }

void Simulation::set_wall_velocity(std::size_t wall, double vx, double vy) {
  if (wall >= impl_->walls.size()) throw std::out_of_range("set_wall_velocity: no such wall");
  impl_->walls[wall].vx = vx;
  impl_->walls[wall].vy = vy;
}

void Simulation::set_wall_geometry(std::size_t wall, double x0, double y0, double x1, double y1) {
  Impl& m = *impl_;
  if (wall >= m.walls.size()) throw std::out_of_range("set_wall_geometry: no such wall");
  Wall& w = m.walls[wall];
  w.x0 = x0;
  w.y0 = y0;
  w.x1 = x1;
  w.y1 = y1;
  m.need_rebuild = true;
}

WallForce Simulation::wall_force(std::size_t wall) const {
  if (wall >= impl_->walls.size()) throw std::out_of_range("wall_force: no such wall");
  return impl_->wall_forces[wall];
}

void Simulation::set_affine_field(double lxx, double lxy, double lyx, double lyy, double x0,
                                  double y0, double v0x, double v0y) {
  double* a = impl_->affine;
  a[0] = lxx; a[1] = lxy; a[2] = lyx; a[3] = lyy; a[4] = x0; a[5] = y0; a[6] = v0x; a[7] = v0y;
}

void Simulation::set_regulation(bool on) { impl_->opt.regulation = on; }

void Simulation::set_threads(int threads) {
  if (threads < 0 || threads > 256) bad("threads", threads, "must be in [0, 256]");
  impl_->opt.threads = threads;
  impl_->resolve_threads();
}

void Simulation::set_love_weber_porosity(double n0) {
  if (!(n0 >= 0 && n0 < 0.9)) bad("porosity_n0", n0, "must be in [0, 0.9)");
  impl_->opt.porosity_n0 = n0;
  impl_->recompute_masses();
}

double Simulation::random_uniform() {
  return impl_->rng.uniform();
}

}  // namespace smear::sdem
