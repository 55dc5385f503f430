// Smear measurement, docs/design/SDEM.md §3 (method described in smear_measurement.hpp).
#include "smear/sdem/smear_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace smear::sdem {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Row {
  double y;
  double x;
  bool face_row = false;  ///< the row lies on the footwall face (measure_smear step 1)
};

/// Area-weighted quantile q of values v with weights w.
double weighted_quantile(std::vector<std::pair<double, double>> vw, double q) {
  std::sort(vw.begin(), vw.end());
  double total = 0;
  for (const auto& p : vw) total += p.second;
  double acc = 0;
  for (const auto& p : vw) {
    acc += p.second;
    if (acc >= q * total) return p.first;
  }
  return vw.back().first;
}

/// Arclength along the trace at height y (trace is top to bottom, one point per row).
double trace_s_at(const std::vector<TracePoint>& trace, double y) {
  if (y >= trace.front().y_m) return trace.front().s_m;
  if (y <= trace.back().y_m) return trace.back().s_m;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    if (y >= trace[i].y_m) {
      const auto& a = trace[i - 1];
      const auto& b = trace[i];
      double t = (a.y_m - y) / (a.y_m - b.y_m);
      return a.s_m + t * (b.s_m - a.s_m);
    }
  }
  return trace.back().s_m;
}

/// Point on the trace at arclength s (clamped).
void trace_point_at_s(const std::vector<TracePoint>& trace, double s, double& x, double& y) {
  if (s <= trace.front().s_m) {
    x = trace.front().x_m;
    y = trace.front().y_m;
    return;
  }
  for (std::size_t i = 1; i < trace.size(); ++i) {
    if (s <= trace[i].s_m) {
      const auto& a = trace[i - 1];
      const auto& b = trace[i];
      double t = (b.s_m > a.s_m) ? (s - a.s_m) / (b.s_m - a.s_m) : 0.0;
      x = a.x_m + t * (b.x_m - a.x_m);
      y = a.y_m + t * (b.y_m - a.y_m);
      return;
    }
  }
  x = trace.back().x_m;
  y = trace.back().y_m;
}

}  // namespace

const char* to_string(SmearStatus s) {
  switch (s) {
    case SmearStatus::ok: return "ok";
    case SmearStatus::no_fault: return "no_fault";
    case SmearStatus::no_source_bed: return "no_source_bed";
    case SmearStatus::beds_in_contact: return "beds_in_contact";
  }
  return "unknown";
}

double trace_x_at(const std::vector<TracePoint>& trace, double y) {
  if (trace.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (y >= trace.front().y_m) return trace.front().x_m;
  if (y <= trace.back().y_m) return trace.back().x_m;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    if (y >= trace[i].y_m) {
      const auto& a = trace[i - 1];
      const auto& b = trace[i];
      double t = (a.y_m - y) / (a.y_m - b.y_m);
      return a.x_m + t * (b.x_m - a.x_m);
    }
  }
  return trace.back().x_m;
}

SmearMeasurement measure_smear(const ParticleState& st, const std::vector<std::uint8_t>& source,
                               const FaultHint& hint, const SmearMeasurementOptions& opt) {
  if (source.size() != st.size())
    throw std::invalid_argument("measure_smear: source_mask size differs from particle count");
  SmearMeasurement m;
  const std::size_t n = st.size();
  const double uhw2 = hint.hanging_wall_ux_m * hint.hanging_wall_ux_m +
                      hint.hanging_wall_uy_m * hint.hanging_wall_uy_m;
  if (n == 0 || uhw2 <= 0.0) {
    m.status = SmearStatus::no_fault;
    m.message = n == 0 ? "no particles" : "the basement block has not moved";
    return m;
  }
  const double tc = hint.source_thickness_m > 0 ? hint.source_thickness_m : 0.1;
  double rmean = 0;
  double ymin = std::numeric_limits<double>::max(), ymax = -ymin;
  for (std::size_t i = 0; i < n; ++i) {
    rmean += st.radius[i];
    ymin = std::min(ymin, st.y[i]);
    ymax = std::max(ymax, st.y[i]);
  }
  rmean /= double(n);
  const double row_h = opt.row_height_m > 0 ? opt.row_height_m : 6.0 * rmean;
  const double strip = opt.strip_length_m > 0 ? opt.strip_length_m : 6.0 * rmean;
  const double bw = opt.bin_width_m > 0 ? opt.bin_width_m : 2.0 * rmean;

  std::vector<double> f(n), area(n);
  for (std::size_t i = 0; i < n; ++i) {
    f[i] = (st.ux[i] * hint.hanging_wall_ux_m + st.uy[i] * hint.hanging_wall_uy_m) / uhw2;
    area[i] = kPi * st.radius[i] * st.radius[i];
  }

  // 1. Fault trace: best footwall/hanging-wall split per row.
  // Only rows that hold particles can give a trace point, so the rows are the particles
  // grouped by row number (a double: one stray disc far away must not size a vector; a
  // damaged snapshot's disc at y = 1e9 asked for 10^11 rows, helper review)
  const double nrows = std::max(1.0, std::ceil((ymax - ymin) / row_h));
  std::vector<std::pair<double, std::size_t>> by_row(n);
  for (std::size_t i = 0; i < n; ++i)
    by_row[i] = {std::min(nrows - 1.0, std::floor((st.y[i] - ymin) / row_h)), i};
  std::sort(by_row.begin(), by_row.end(), [&](const auto& a, const auto& b) {
    return a.first > b.first;  // top to bottom; within a row sorted by x below
  });
  // The footwall face of the hint, if any: rows lying wholly below its top, with their
  // centre above its lower end, have no footwall particles.
  const bool face = opt.trace_footwall_face && hint.face_length_m > 0 &&
                    hint.face_dip_deg > 0 && hint.face_dip_deg < 180;
  const double face_sin = std::sin(hint.face_dip_deg * kPi / 180.0);
  const double face_cos = std::cos(hint.face_dip_deg * kPi / 180.0);
  const double face_bottom_y = hint.face_top_y_m - hint.face_length_m * face_sin;
  auto face_x_at = [&](double y) { return hint.face_top_x_m + (hint.face_top_y_m - y) * face_cos / face_sin; };
  // The split that best separates f < ½ (left) from f ≥ ½ (right) among the particles idx
  // (sorted by x), or none: fewer than 4 particles, a hanging-wall share of the area outside
  // 5–95 %, less than 80 % of the area classified, or the split at an end.
  auto best_split = [&](const std::vector<std::size_t>& idx, double& x_split) {
    if (idx.size() < 4) return false;
    double total = 0, hw_total = 0;
    for (auto i : idx) {
      total += area[i];
      if (f[i] >= 0.5) hw_total += area[i];
    }
    if (hw_total < 0.05 * total || hw_total > 0.95 * total) return false;
    // score(k) = footwall area left of k + hanging-wall area right of k
    double left_fw = 0, right_hw = hw_total, best = -1;
    std::size_t best_k = 0;
    for (std::size_t k = 0; k <= idx.size(); ++k) {
      double score = left_fw + right_hw;
      if (score > best) {
        best = score;
        best_k = k;
      }
      if (k < idx.size()) {
        std::size_t i = idx[k];
        if (f[i] < 0.5) left_fw += area[i];
        else right_hw -= area[i];
      }
    }
    if (best < 0.8 * total || best_k == 0 || best_k == idx.size()) return false;
    x_split = 0.5 * (st.x[idx[best_k - 1]] + st.x[idx[best_k]]);
    return true;
  };
  std::vector<Row> found;
  std::vector<std::size_t> near;
  std::vector<std::size_t> idx;
  for (std::size_t g = 0; g < n;) {  // top to bottom, one row at a time
    const double r = by_row[g].first;
    idx.clear();
    for (; g < n && by_row[g].first == r; ++g) idx.push_back(by_row[g].second);
    const double y_row = ymin + (r + 0.5) * row_h;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return st.x[a] < st.x[b] || (st.x[a] == st.x[b] && a < b);
    });
    if (face && y_row + 0.5 * row_h <= hint.face_top_y_m && y_row > face_bottom_y) {
      // A face row: the split among the particles within 2 Tc of the face (material
      // dragged down beside it that moved less than half the slip) where that lies right
      // of the face, else the face; no point where no particle lies that close.
      const double x_face = face_x_at(y_row);
      near.clear();
      for (auto i : idx)
        if (st.x[i] >= x_face && st.x[i] <= x_face + 2.0 * tc) near.push_back(i);
      if (near.empty()) continue;
      double xs = 0;
      const bool split = best_split(near, xs) && xs > x_face;
      found.push_back({y_row, split ? xs : x_face, true});
      continue;
    }
    double xc = 0;
    if (best_split(idx, xc)) found.push_back({y_row, xc});
  }
  if (found.size() < 3) {
    m.status = SmearStatus::no_fault;
    m.message = "no band where the displacement jumps from footwall to hanging-wall values";
    return m;
  }
  // Running median of x over rows; in a face row the result is clamped to the face (then
  // the point lies on it), so a lone face row between split rows is smoothed away.
  const std::size_t half = opt.smoothing_rows / 2;
  for (std::size_t i = 0; i < found.size(); ++i) {
    std::size_t lo = i >= half ? i - half : 0;
    std::size_t hi = std::min(found.size() - 1, i + half);
    std::vector<double> xs;
    for (std::size_t j = lo; j <= hi; ++j) xs.push_back(found[j].x);
    std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
    TracePoint p{xs[xs.size() / 2], found[i].y, 0.0};
    if (found[i].face_row && p.x_m <= face_x_at(found[i].y)) {
      p.x_m = face_x_at(found[i].y);
      p.on_face = true;
    }
    if (!m.trace.empty()) {
      const auto& q = m.trace.back();
      p.s_m = q.s_m + std::hypot(p.x_m - q.x_m, p.y_m - q.y_m);
    }
    m.trace.push_back(p);
  }

  // 2. Bed boundaries far from the fault, and the cutoffs.
  std::vector<std::pair<double, double>> fw, hw, hw_all;
  std::size_t n_source = 0;
  // Below the face's top (where the trace reaches it) the hanging-wall window leaves out
  // fault-zone particles (f < 1 − f_edge): there it reaches into the clay dragged down along
  // the face, whose top is not the bed's. Above it, and in the footwall window, f is not
  // used: the hanging wall's far field above the face has moved only 0.6–0.9 of the slip at
  // small throw, and the footwall's 0.05–0.2, so f does not tell bed from zone there.
  const bool trace_on_face =
      std::any_of(m.trace.begin(), m.trace.end(), [](const TracePoint& p) { return p.on_face; });
  const double y_face_start = trace_on_face ? hint.face_top_y_m : -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (!source[i]) continue;
    ++n_source;
    double dx = st.x[i] - trace_x_at(m.trace, st.y[i]);
    if (dx <= -opt.far_min * tc && dx >= -opt.far_max * tc) fw.push_back({st.y[i], area[i]});
    if (dx >= opt.far_min * tc && dx <= opt.far_max * tc) {
      hw_all.push_back({st.y[i], area[i]});
      if (st.y[i] >= y_face_start || f[i] >= 1.0 - opt.f_edge) hw.push_back({st.y[i], area[i]});
    }
  }
  // a hanging wall that has not moved with the block (f < 1 − f_edge all through the window)
  // has no zone to tell apart: the whole window then
  if (hw.size() < 3) hw = hw_all;
  if (n_source == 0 || fw.size() < 3 || hw.size() < 3) {
    m.status = SmearStatus::no_source_bed;
    m.message = n_source == 0 ? "no source-bed particles"
                              : "the source bed is not found on both sides of the fault";
    return m;
  }
  m.footwall_bed_base_m = weighted_quantile(fw, 0.02) - rmean;
  m.footwall_bed_top_m = weighted_quantile(fw, 0.98) + rmean;
  m.hanging_wall_bed_base_m = weighted_quantile(hw, 0.02) - rmean;
  m.hanging_wall_bed_top_m = weighted_quantile(hw, 0.98) + rmean;
  const double y_fw = m.footwall_bed_base_m, y_hw = m.hanging_wall_bed_top_m;
  m.footwall_cutoff_y_m = y_fw;
  m.footwall_cutoff_x_m = trace_x_at(m.trace, y_fw);
  m.hanging_wall_cutoff_y_m = y_hw;
  m.hanging_wall_cutoff_x_m = trace_x_at(m.trace, y_hw);
  if (y_hw >= y_fw) {
    m.status = SmearStatus::beds_in_contact;
    // The criterion, with its numbers: the message used to say "throw < Tc" also where the
    // throw was above Tc (found by helper qa).
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "the footwall and hanging-wall beds still touch across the fault: the "
                  "hanging-wall bed top (y = %.4g m) is not below the footwall bed base (y = %.4g "
                  "m), each measured beside the fault and padded by a mean grain radius (%.3g m); "
                  "the throw must exceed the bed thickness by about a grain diameter more",
                  y_hw, y_fw, rmean);
    m.message = msg;
    m.continuous = true;
    return m;
  }
  const double s_fw = trace_s_at(m.trace, y_fw), s_hw = trace_s_at(m.trace, y_hw);
  m.fault_trace_length_m = s_hw - s_fw;
  if (m.fault_trace_length_m <= 0) {
    m.status = SmearStatus::no_fault;
    m.message = "the fault trace does not span the gap between the cutoffs";
    return m;
  }
  {
    // How much of the cutoff gap [y_hw, y_fw] the trace reaches (trace_s_at clamps at its
    // ends, so a short trace gives a short Lf; helper review).
    double y_lo = m.trace.front().y_m, y_hi = y_lo;
    for (const auto& p : m.trace) {
      y_lo = std::min(y_lo, p.y_m);
      y_hi = std::max(y_hi, p.y_m);
    }
    const double covered = std::max(0.0, std::min(y_hi, y_fw) - std::max(y_lo, y_hw));
    m.trace_coverage = std::min(1.0, covered / (y_fw - y_hw));
    // the trace's points are row centres: within a row height of a cutoff is a full span
    const double short_by = std::max(0.0, y_lo - y_hw) + std::max(0.0, y_fw - y_hi);
    if (short_by > row_h) {
      char msg[400];
      std::snprintf(msg, sizeof msg,
                    "the fault trace (y = %.4g to %.4g m) reaches only %.0f%% of the height "
                    "between the cutoffs (hanging-wall bed top y = %.4g m, footwall bed base "
                    "y = %.4g m): a cutoff beyond the trace is placed at its end, so Lf and the "
                    "stations describe the traced part only",
                    y_lo, y_hi, 100.0 * m.trace_coverage, y_hw, y_fw);
      m.message = msg;
    }
  }

  // 3. Stations.
  const std::size_t ns = std::max<std::size_t>(1, opt.stations);
  const double bmax = tc;
  // (at most 10^6 bins a side: a Tc of 1e300 m overflowed the int; never for a real bed)
  const int nb = int(std::min(std::ceil(bmax / bw), 1e6));
  const int nbins = 2 * nb;
  std::vector<double> bin_area(nbins), bin_src(nbins), bin_f(nbins);
  m.continuous = true;
  double sum = 0, mn = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k < ns; ++k) {
    SmearStation s;
    s.d_over_lf = (double(k) + 0.5) / double(ns);
    const double sk = s_fw + s.d_over_lf * m.fault_trace_length_m;
    trace_point_at_s(m.trace, sk, s.x_m, s.y_m);
    const double ds = std::max(strip, 2.0 * row_h);
    double xa, ya, xb, yb;
    trace_point_at_s(m.trace, sk - ds, xa, ya);
    trace_point_at_s(m.trace, sk + ds, xb, yb);
    double tx = xb - xa, ty = yb - ya, tl = std::hypot(tx, ty);
    if (tl <= 0) {
      tx = 0;
      ty = -1;
    } else {
      tx /= tl;
      ty /= tl;
    }
    // normal pointing to the hanging wall (+x side)
    double nx = -ty, ny = tx;
    if (nx < 0) {
      nx = -nx;
      ny = -ny;
    }
    std::fill(bin_area.begin(), bin_area.end(), 0.0);
    std::fill(bin_src.begin(), bin_src.end(), 0.0);
    std::fill(bin_f.begin(), bin_f.end(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      double px = st.x[i] - s.x_m, py = st.y[i] - s.y_m;
      double a = px * tx + py * ty;
      if (std::abs(a) > 0.5 * strip) continue;
      double b = px * nx + py * ny;
      if (std::abs(b) >= bmax) continue;
      int bi = std::clamp(int(std::floor(b / bw)) + nb, 0, nbins - 1);
      bin_area[bi] += area[i];
      bin_f[bi] += f[i] * area[i];
      if (source[i]) bin_src[bi] += area[i];
    }
    auto in_zone = [&](int bi) {
      if (bin_area[bi] <= 0) return true;  // gaps do not end the zone
      double fm = bin_f[bi] / bin_area[bi];
      return fm > opt.f_edge && fm < 1.0 - opt.f_edge;
    };
    // Below the face's top the bins beyond the face lie in the basement block, not in the
    // zone: the zone may not run past the face (else those empty bins, which do not end a
    // zone, widened it by up to Tc). A point s + a·t + b·n of the strip lies on the face
    // (x = face_x_at(y)) at b = (face_x_at(s.y + a·ty) − s.x − a·tx)/(nx + ny·cot δ); the
    // strip's bins wholly beyond the face are those below the smaller b of its two ends.
    int lo_min = 0;
    if (face && s.y_m < hint.face_top_y_m) {
      const double den = nx + ny * face_cos / face_sin;
      if (std::fabs(den) > 1e-12) {
        auto b_face = [&](double a) { return (face_x_at(s.y_m + a * ty) - s.x_m - a * tx) / den; };
        const double b_min = std::min(b_face(-0.5 * strip), b_face(0.5 * strip));
        // the highest point of the strip's footwall side (it climbs where the trace leans
        // back over the footwall, ny < 0): past the face's top lies footwall sediment
        const double y_hi = s.y_m + 0.5 * strip * std::fabs(ty) + bmax * std::max(0.0, -ny);
        if (y_hi <= hint.face_top_y_m && b_min > -bmax)
          lo_min = std::clamp(int(std::floor(b_min / bw + 0.25)) + nb, 0, nb);  // a bin less than a quarter past the face counts
      }
    }
    int lo = std::max(nb - 1, lo_min), hi = nb;  // the bins either side of the trace
    while (lo > lo_min && in_zone(lo - 1)) --lo;
    while (hi < nbins - 1 && in_zone(hi + 1)) ++hi;
    lo = std::max(lo_min, lo - opt.zone_margin_bins);
    hi = std::min(nbins - 1, hi + opt.zone_margin_bins);
    double thick = 0;
    for (int bi = lo; bi <= hi; ++bi) {
      if (bin_area[bi] <= 0) continue;
      double frac = bin_src[bi] / bin_area[bi];
      thick += frac * bw;
      if (frac >= 0.5) s.sealed = true;
    }
    s.thickness_m = thick;
    s.zone_width_m = double(hi - lo + 1) * bw;
    if (!s.sealed) m.continuous = false;
    sum += thick;
    mn = std::min(mn, thick);
    m.profile.push_back(s);
  }
  m.thickness_mean_m = sum / double(ns);
  m.thickness_min_m = mn;
  m.status = SmearStatus::ok;
  const std::string verdict = m.continuous ? "continuous smear" : "smear breached at one or more stations";
  m.message = m.message.empty() ? verdict : verdict + "; " + m.message;
  return m;
}

std::vector<LayerFaultDip> fault_dip_by_layer(const ParticleState& st,
                                              const std::vector<TracePoint>& trace,
                                              const std::vector<int>& layer_of, int layers,
                                              double window_m) {
  if (layer_of.size() != st.size())
    throw std::invalid_argument("fault_dip_by_layer: layer_of size differs from particle count");
  std::vector<LayerFaultDip> out(static_cast<std::size_t>(std::max(layers, 0)));
  for (int l = 0; l < layers; ++l) out[static_cast<std::size_t>(l)].layer = l;
  if (trace.size() < 3 || layers <= 0 || st.size() == 0) return out;
  double rmean = 0;
  for (double r : st.radius) rmean += r;
  rmean /= double(st.size());
  const double window = window_m > 0 ? window_m : 4.0 * rmean;
  // half the row spacing of the trace (its points are one per row, top to bottom)
  std::vector<double> gaps;
  for (std::size_t k = 1; k < trace.size(); ++k) gaps.push_back(std::fabs(trace[k - 1].y_m - trace[k].y_m));
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double half_row = 0.5 * std::max(gaps[gaps.size() / 2], 2.0 * rmean);
  // the layer of each trace point: most particle area just on its footwall side
  std::vector<std::vector<const TracePoint*>> in_layer(out.size());
  std::vector<double> area_of(out.size());
  for (const auto& p : trace) {
    if (p.on_face) continue;  // the basement's dip, not a layer's
    std::fill(area_of.begin(), area_of.end(), 0.0);
    for (std::size_t i = 0; i < st.size(); ++i) {
      const int l = layer_of[i];
      if (l < 0 || l >= layers) continue;
      if (std::fabs(st.y[i] - p.y_m) > half_row) continue;
      if (st.x[i] >= p.x_m || st.x[i] < p.x_m - window) continue;
      area_of[static_cast<std::size_t>(l)] += st.radius[i] * st.radius[i];
    }
    const auto best = std::max_element(area_of.begin(), area_of.end());
    if (*best > 0) in_layer[static_cast<std::size_t>(best - area_of.begin())].push_back(&p);
  }
  for (std::size_t l = 0; l < out.size(); ++l) {
    const auto& pts = in_layer[l];
    out[l].rows = pts.size();
    if (pts.empty()) continue;
    out[l].y_top_m = pts.front()->y_m;
    out[l].y_base_m = pts.back()->y_m;
    if (pts.size() < 3) continue;
    double my = 0, mx = 0;
    for (const auto* p : pts) {
      my += p->y_m;
      mx += p->x_m;
    }
    my /= double(pts.size());
    mx /= double(pts.size());
    double syy = 0, sxy = 0;
    for (const auto* p : pts) {
      syy += (p->y_m - my) * (p->y_m - my);
      sxy += (p->y_m - my) * (p->x_m - mx);
    }
    if (syy <= 0) continue;
    const double dx_dy = sxy / syy;
    // from the horizontal on the hanging-wall side (+x): < 90° while x falls upwards
    out[l].dip_deg = std::atan2(1.0, -dx_dy) * 180.0 / kPi;
  }
  return out;
}

}  // namespace smear::sdem
