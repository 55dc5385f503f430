// predict(): the analytic fault-seal prediction of docs/models.md. The equations live in
// their own files (mohr_coulomb, unstable_clay, smear_thickness, shale_smear_factor,
// clay_smear_potential, column (SGR), fault_seal_pressure, lithology); this file only
// places the beds on the fault and evaluates those equations at the stations.
#include "smear/analytic/prediction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_set>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "smear/analytic/clay_smear_potential.hpp"
#include "smear/analytic/column.hpp"
#include "smear/analytic/fault_seal_pressure.hpp"
#include "smear/analytic/mohr_coulomb.hpp"
#include "smear/analytic/shale_smear_factor.hpp"
#include "smear/analytic/smear_thickness.hpp"
#include "smear/analytic/unstable_clay.hpp"
#include "argument_checks.hpp"

namespace smear::analytic {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
/// Below this SGR the Bretan et al. (2003) envelope is an extrapolation.
constexpr double kBretanMinSgrPct = 20.0;
/// Above this SGR the envelope is an extrapolation too (fitted to SGR of about 15–50 %).
constexpr double kBretanMaxSgrPct = 50.0;

/// A thickness-weighted mean of friction angles in [0, 90), kept there: built from
/// differences of cumulative sums it can round to exactly 90 when every angle is just below
/// (89.99999999999999 gave 90 and Eq. 3 refused it; found by the review).
double friction_mean_deg(double phi) {
  return std::clamp(phi, 0.0, std::nextafter(90.0, 0.0));
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

/// The clay cutoffs on the fault (for Eq. 1) as arrays: depth interval, c·Tc²·sin δ and the
/// cap Tc/2 expressed in depth (cap·sin δ), so that CSP = Σ c·Tc²/max(d, Tc/2) with the
/// along-fault distance d = Δz/sin δ needs no per-term multiply.
struct CutoffTable {
  std::vector<double> top_m, base_m, c_tc2_sin, cap_depth_m;
  void reserve(std::size_t n) {
    top_m.reserve(n);
    base_m.reserve(n);
    c_tc2_sin.reserve(n);
    cap_depth_m.reserve(n);
  }
  void add(double top, double base, double c_tc2, double cap_depth) {
    top_m.push_back(top);
    base_m.push_back(base);
    c_tc2_sin.push_back(c_tc2);
    cap_depth_m.push_back(cap_depth);
  }
  /// Eq. 1 summed over every cutoff at depth z. With SSE2, two cutoffs per instruction and
  /// two independent accumulators (the loop is division-bound); the order of the additions
  /// differs from a plain loop only in rounding.
  double csp_at(double z) const {
    const std::size_t n = top_m.size();
    auto term = [&](std::size_t k) {
      return c_tc2_sin[k] / std::max(std::max(top_m[k] - z, z - base_m[k]), cap_depth_m[k]);
    };
    std::size_t k = 0;
    double sum = 0.0;
#if defined(__SSE2__)
    // Two cutoffs per instruction: the divisions dominate the station loop.
    const __m128d vz = _mm_set1_pd(z);
    __m128d acc0 = _mm_setzero_pd(), acc1 = _mm_setzero_pd();
    auto pair = [&](std::size_t j) {
      const __m128d above = _mm_sub_pd(_mm_loadu_pd(&top_m[j]), vz);
      const __m128d below = _mm_sub_pd(vz, _mm_loadu_pd(&base_m[j]));
      const __m128d d = _mm_max_pd(_mm_max_pd(above, below), _mm_loadu_pd(&cap_depth_m[j]));
      return _mm_div_pd(_mm_loadu_pd(&c_tc2_sin[j]), d);
    };
    for (; k + 4 <= n; k += 4) {
      acc0 = _mm_add_pd(acc0, pair(k));
      acc1 = _mm_add_pd(acc1, pair(k + 2));
    }
    for (; k + 2 <= n; k += 2) acc0 = _mm_add_pd(acc0, pair(k));
    alignas(16) double lanes[2];
    _mm_store_pd(lanes, _mm_add_pd(acc0, acc1));
    sum = lanes[0] + lanes[1];
#endif
    for (; k < n; ++k) sum += term(k);
    return sum;
  }
};

/// One bed's smear profile placed on the fault.
struct PlacedProfile {
  double origin_m;  // depth of the top of the footwall cutoff (s = 0)
  double base_m;    // depth of the base of the hanging-wall cutoff (s = Lf)
  SmearProfile profile;
};

/// First layer of `layers` named `name`, by a linear scan for short lists and a sorted
/// index for long ones (a scan per bed was quadratic: 16 s for a 100,000-layer growth fault
/// with shuffled names; helper qa). `layers` must outlive it.
class LayerNameIndex {
 public:
  explicit LayerNameIndex(const std::vector<Layer>& layers) : layers_(layers) {
    if (layers.size() <= kScanLimit) return;
    sorted_.reserve(layers.size());
    for (std::size_t i = 0; i < layers.size(); ++i) sorted_.emplace_back(layers[i].name, i);
    std::sort(sorted_.begin(), sorted_.end());  // by name, then index: the first is first
  }
  const Layer* find(const std::string& name, std::size_t& index) const {
    if (sorted_.empty()) {
      for (std::size_t i = 0; i < layers_.size(); ++i) {
        if (layers_[i].name == name) {
          index = i;
          return &layers_[i];
        }
      }
      return nullptr;
    }
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(),
                                     std::pair<std::string_view, std::size_t>(name, 0));
    if (it == sorted_.end() || it->first != name) return nullptr;
    index = it->second;
    return &layers_[index];
  }

 private:
  static constexpr std::size_t kScanLimit = 32;
  const std::vector<Layer>& layers_;
  std::vector<std::pair<std::string_view, std::size_t>> sorted_;
};

bool same_names_in_order(const std::vector<Layer>& a, const std::vector<Layer>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name) return false;
  }
  return true;
}

/// θs window of a bed: non-clay layers of both walls between the top of the footwall cutoff
/// and the base of the hanging-wall cutoff; if there are none, the nearest non-clay layer
/// above the bed in the hanging wall and below it in the footwall. Returns φs (kept below
/// 90°, friction_mean_deg), or NaN when no non-clay layer exists.
double bounding_sand_friction_deg(const Column& fw, const Column& hw,
                                  const std::vector<Layer>& fw_layers,
                                  const std::vector<Layer>& hw_layers, std::size_t i_fw,
                                  std::size_t j_hw, double window_top_m, double window_base_m) {
  const auto a = fw.non_clay_between(window_top_m, window_base_m);
  const auto b = hw.non_clay_between(window_top_m, window_base_m);
  const double t = a.thickness_m + b.thickness_m;
  if (t > 0.0) return friction_mean_deg((a.phi_thickness_deg_m + b.phi_thickness_deg_m) / t);
  double sum = 0.0, thick = 0.0;
  for (std::size_t k = i_fw + 1; k < fw_layers.size(); ++k) {
    if (fw_layers[k].lithology != Lithology::clay) {
      sum += fw_layers[k].friction_angle_deg * fw_layers[k].thickness_m;
      thick += fw_layers[k].thickness_m;
      break;
    }
  }
  for (std::size_t k = j_hw; k-- > 0;) {
    if (hw_layers[k].lithology != Lithology::clay) {
      sum += hw_layers[k].friction_angle_deg * hw_layers[k].thickness_m;
      thick += hw_layers[k].thickness_m;
      break;
    }
  }
  return thick > 0.0 ? friction_mean_deg(sum / thick) : std::numeric_limits<double>::quiet_NaN();
}

/// The documented ranges of predict()'s inputs (prediction.hpp): std::invalid_argument naming
/// the field otherwise (a negative thickness, a dip of 0 or an angle of 120° used to give
/// numbers that looked plausible, or infinities).
void check_inputs(const Stratigraphy& strat, const Fault& fault, const Calibration& calibration) {
  using detail::finite_above;
  using detail::finite_at_least;
  using detail::require;
  if (strat.footwall.empty()) throw std::invalid_argument("predict: the footwall has no layers");
  if (strat.hanging_wall.empty()) {
    throw std::invalid_argument(
        "predict: the hanging wall has no layers (give the same list as the footwall when the "
        "walls match)");
  }
  for (const auto* wall : {&strat.footwall, &strat.hanging_wall}) {
    for (std::size_t i = 0; i < wall->size(); ++i) {
      const Layer& l = (*wall)[i];
      // the message (and its allocation) only when a value is bad
      auto check = [&](bool ok, const char* name, double value, const char* rule) {
        if (ok) return;
        const std::string at = std::string("predict: ") +
                               (wall == &strat.footwall ? "footwall" : "hanging_wall") + "[" +
                               std::to_string(i) + "]";
        detail::invalid_argument(at, name, value, rule);
      };
      check(finite_above(l.thickness_m, 0.0), "thickness_m", l.thickness_m, "must be finite and > 0");
      check(l.friction_angle_deg >= 0.0 && l.friction_angle_deg < 90.0, "friction_angle_deg",
            l.friction_angle_deg, "must be in [0, 90)");
      check(finite_at_least(l.cohesion_pa, 0.0), "cohesion_pa", l.cohesion_pa,
            "must be finite and >= 0");
      check(l.vshale >= 0.0 && l.vshale <= 1.0, "vshale", l.vshale, "must be in [0, 1]");
    }
  }
  require(finite_at_least(fault.throw_m, 0.0), "predict: fault", "throw_m", fault.throw_m,
          "must be finite and >= 0");
  if (fault.dip_deg) {
    require(*fault.dip_deg > 0.0 && *fault.dip_deg <= 90.0, "predict: fault", "dip_deg",
            *fault.dip_deg, "must be in (0, 90]");
  }
  require(finite_at_least(fault.depth_top_m, 0.0), "predict: fault", "depth_top_m",
          fault.depth_top_m, "must be finite and >= 0");
  require(finite_at_least(fault.max_burial_m, 0.0), "predict: fault", "max_burial_m",
          fault.max_burial_m, "must be finite and >= 0");
  require(finite_above(fault.ssf_critical, 0.0), "predict: fault", "ssf_critical",
          fault.ssf_critical, "must be finite and > 0");
  require(fault.stations >= 2, "predict: fault", "stations", fault.stations, "must be >= 2");
  require(finite_at_least(fault.hydrocarbon_density_kg_m3, 0.0), "predict: fault",
          "hydrocarbon_density_kg_m3", fault.hydrocarbon_density_kg_m3, "must be finite and >= 0");
  require(std::isfinite(fault.water_density_kg_m3) &&
              fault.water_density_kg_m3 > fault.hydrocarbon_density_kg_m3,
          "predict: fault", "water_density_kg_m3", fault.water_density_kg_m3,
          "must be finite and above hydrocarbon_density_kg_m3");
  require(finite_above(calibration.k, 0.0), "predict: calibration", "k", calibration.k,
          "must be finite and > 0");
  require(finite_at_least(calibration.csp_c, 0.0), "predict: calibration", "csp_c",
          calibration.csp_c, "must be finite and >= 0");
}

}  // namespace

Prediction predict(const Stratigraphy& strat, const Fault& fault, const Calibration& calibration) {
  check_inputs(strat, fault, calibration);

  Prediction out;
  out.calibration = calibration;
  out.notes = strat.input_notes;
  const auto& fw_layers = strat.footwall;
  const auto& hw_layers = strat.hanging_wall;
  const double throw_m = fault.throw_m;

  // 1. Columns and the station interval.
  const Column fw(fw_layers, fault.depth_top_m);
  const Column hw(hw_layers, fault.depth_top_m + throw_m);
  const double z_top = fault.depth_top_m;
  const double z_bot = std::max(fw.bottom_depth_m(), hw.bottom_depth_m());

  // 2. Fault dip.
  if (fault.dip_deg) {
    out.dip_deg = *fault.dip_deg;
  } else {
    const auto a = fw.non_clay_between(z_top, z_bot);
    const auto b = hw.non_clay_between(z_top, z_bot);
    const double t = a.thickness_m + b.thickness_m;
    double phi;
    if (t > 0.0) {
      phi = (a.phi_thickness_deg_m + b.phi_thickness_deg_m) / t;
    } else {
      double sum = 0.0, thick = 0.0;
      for (const auto& l : fw_layers) {
        sum += l.friction_angle_deg * l.thickness_m;
        thick += l.thickness_m;
      }
      phi = sum / thick;
      out.notes.push_back(
          "no non-clay layer: the default fault dip uses the mean friction "
          "angle of all footwall layers");
    }
    out.dip_deg = failure_plane_angle_deg(friction_mean_deg(phi));
    out.dip_from_sand = true;
  }
  const double inv_sin_dip = 1.0 / std::sin(out.dip_deg * kDegToRad);

  // 3. Clay source beds.
  const bool by_position = same_names_in_order(fw_layers, hw_layers);
  const std::optional<LayerNameIndex> hw_names =
      by_position ? std::nullopt : std::optional<LayerNameIndex>(std::in_place, hw_layers);
  std::vector<PlacedProfile> profiles;
  profiles.reserve(fw_layers.size());
  out.beds.reserve(fw_layers.size());
  std::size_t clay_beds = 0;
  for (std::size_t i = 0; i < fw_layers.size(); ++i) {
    const Layer& lf = fw_layers[i];
    if (lf.lithology != Lithology::clay) continue;
    ++clay_beds;
    BedPrediction b;
    b.name = lf.name;
    std::size_t j = i;
    const Layer* lh = by_position ? &hw_layers[i] : hw_names->find(lf.name, j);
    if (lh == nullptr || lh->lithology != Lithology::clay) {
      b.note = lh == nullptr ? "no hanging-wall layer named '" + lf.name +
                                   "': the hanging-wall cutoff cannot be placed, no smear"
                             : "the hanging-wall layer '" + lf.name +
                                   "' is not clay: the bed is not a smear source across the "
                                   "fault, no smear";
      b.note += " (theta_sand_deg, phi_sand_deg, fault_trace_length_m, bed_throw_m, ssf and "
                "hanging_wall_cutoff_base_m are not defined and reported as 0)";
      b.clay_thickness_m = lf.thickness_m;
      b.footwall_cutoff_top_m = fw.layer_top_m(i);  // defined by the footwall alone (helper qa)
      b.phi_clay_deg = lf.friction_angle_deg;
      b.theta_clay_deg = failure_plane_angle_deg(lf.friction_angle_deg);
      out.beds.push_back(std::move(b));
      continue;
    }
    const double z1 = fw.layer_top_m(i), z3 = hw.layer_top_m(j), z4 = hw.layer_base_m(j);
    const double t_fw = lf.thickness_m, t_hw = lh->thickness_m;
    b.clay_thickness_m = 0.5 * (t_fw + t_hw);
    // the bed's throw is the fault's throw plus the difference of what lies above the bed
    // on either wall: exactly throw_m for one layers list (z3 − z1 is not, in floating point,
    // and SSF = throw/Tc at SSFc then read a hair above it; helper qa)
    b.throw_m = throw_m + (hw.thickness_above_m(j) - fw.thickness_above_m(i));
    b.footwall_cutoff_top_m = z1;
    b.hanging_wall_cutoff_base_m = z4;
    b.phi_clay_deg =
        friction_mean_deg((lf.friction_angle_deg * t_fw + lh->friction_angle_deg * t_hw) / (t_fw + t_hw));
    b.theta_clay_deg = failure_plane_angle_deg(b.phi_clay_deg);
    // The bed's throw window (docs/models.md, choice 1): from the top of its footwall cutoff
    // to the base of its hanging-wall cutoff, [z1, z4], for every thickness of either side.
    const double phi_sand = bounding_sand_friction_deg(fw, hw, fw_layers, hw_layers, i, j,
                                                       std::min(z1, z3), std::max(z1, z4));
    const bool reverse = b.throw_m < 0.0;
    // Lf from the top of the footwall cutoff to the base of the hanging-wall cutoff:
    // (bed throw + hanging-wall thickness)/sin δ, = (throw + Tc)/sin δ when both walls match.
    // Lf and SSF of a negative separation mean nothing: reported as 0, not negative.
    b.fault_trace_length_m = reverse ? 0.0 : fault_trace_length_m(b.throw_m, t_hw, out.dip_deg);
    b.ssf = reverse ? 0.0 : shale_smear_factor(b.throw_m, b.clay_thickness_m);
    const char* reverse_note =
        "the hanging-wall cutoff lies above the footwall cutoff (reverse offset, bed_throw_m "
        "< 0): not modelled, no smear (fault_trace_length_m, ssf and unstable_volume_m2 "
        "reported as 0)";
    if (std::isnan(phi_sand)) {
      // no sand anywhere: θs is undefined, reported as 0 like an unmatched bed's (helper qa;
      // it used to copy the clay's angle)
      b.note = reverse ? std::string(reverse_note) +
                             "; no non-clay layer lies between the cutoffs, so theta_sand_deg and "
                             "phi_sand_deg are reported as 0"
                       : "no non-clay layer bounds the bed: no friction contrast, no smear "
                         "(theta_sand_deg and phi_sand_deg are not defined and reported as 0)";
      out.beds.push_back(std::move(b));
      continue;
    }
    b.phi_sand_deg = phi_sand;
    b.theta_sand_deg = failure_plane_angle_deg(phi_sand);
    // a reverse offset has no unstable clay in this model (V is reported as 0, helper qa)
    b.unstable_volume_m2 =
        reverse ? 0.0 : unstable_clay_volume_m2(b.theta_clay_deg, b.theta_sand_deg, t_fw, t_hw);
    if (reverse) {
      b.note = reverse_note;
    } else if (b.throw_m == 0.0) {
      b.note = "the bed is not offset (throw 0): no slip has moved clay into the fault, no smear";
    } else if (b.unstable_volume_m2 <= 0.0 && b.phi_clay_deg < b.phi_sand_deg) {
      b.note = "Eq. 4 gives V = " + fmt(b.unstable_volume_m2) +
               " m2 for clay thickness " + fmt(b.clay_thickness_m) +
               " m (too thin to yield a smear in floating point), so no smear";
    } else if (b.unstable_volume_m2 <= 0.0) {
      b.note = "phi_clay " + fmt(b.phi_clay_deg) + " deg >= phi_sand " + fmt(b.phi_sand_deg) +
               " deg: the clay is not weaker than the bounding sand, Mohr-Coulomb predicts no "
               "unstable clay (Eq. 4 gives V <= 0), so no smear";
    } else {
      b.smear_thickness_mean_m =
          mean_smear_thickness_m(calibration.k, b.unstable_volume_m2, b.fault_trace_length_m);
      b.continuous = smear_is_continuous(b.ssf, fault.ssf_critical);
      // Below one clay thickness of throw the cutoffs overlap: the clay still lies against
      // itself over part of the fault, yet Eq. 4's V does not shrink with the throw, so
      // T̄cs = k V/Lf grows as the throw falls (helper qa). The paper tested Eq. 5 at SSF ≈ 4.
      if (b.ssf < 1.0) {
        b.note = "bed_throw_m < clay_thickness_m (ssf < 1): the clay is still juxtaposed "
                 "against itself over part of the fault, and Eq. 5 (V of Eq. 4 does not "
                 "depend on the throw, Lf shrinks with it) gives a mean smear that grows as "
                 "the throw falls; the paper tested Eq. 5 after 42 cm of fault offset on 10 cm "
                 "of clay (ssf about 4), so treat smear_thickness_mean_m here as outside its tested range";
      }
      profiles.push_back({z1, z4, SmearProfile::make(b.smear_thickness_mean_m, b.fault_trace_length_m,
                                                 b.clay_thickness_m)});
    }
    out.beds.push_back(std::move(b));
  }
  {
    // one note per such bed up to a few, then one note for the rest (a 100,000-layer column
    // wrote 50,005 notes)
    const std::optional<LayerNameIndex> fw_names =
        by_position ? std::nullopt : std::optional<LayerNameIndex>(std::in_place, fw_layers);
    constexpr std::size_t kNamed = 5;
    std::size_t unmatched = 0;
    for (std::size_t h = 0; h < hw_layers.size(); ++h) {
      const Layer& l = hw_layers[h];
      std::size_t j = 0;
      if (l.lithology != Lithology::clay) continue;
      // a footwall layer of the same name that is not clay leaves it unmatched too (it was
      // not named; predict review)
      const Layer* in_fw = by_position ? &fw_layers[h] : fw_names->find(l.name, j);
      if (in_fw != nullptr && in_fw->lithology == Lithology::clay) continue;
      if (++unmatched <= kNamed) {
        out.notes.push_back("hanging-wall clay bed '" + l.name +
                            (in_fw == nullptr ? "' has no footwall layer of the same name"
                                              : "' is not clay in the footwall") +
                            ": it adds to CSP but is not a smear source bed");
      }
    }
    if (unmatched > kNamed) {
      out.notes.push_back(std::to_string(unmatched - kNamed) +
                          " more hanging-wall clay beds have no footwall clay layer of the "
                          "same name: they add to CSP but are not smear source beds");
    }
  }
  if (clay_beds == 0) {
    out.notes.push_back("no clay source beds (no footwall layer is clay): no smear predicted");
  }

  // Cutoffs for Eq. 1: every clay layer of either wall, stored as arrays for the loop below.
  CutoffTable cutoffs;
  cutoffs.reserve(fw_layers.size() + hw_layers.size());
  auto add_cutoffs = [&](const Column& col, const std::vector<Layer>& layers) {
    for (std::size_t i = 0; i < layers.size(); ++i) {
      if (layers[i].lithology != Lithology::clay) continue;
      const double t = layers[i].thickness_m;
      cutoffs.add(col.layer_top_m(i), col.layer_base_m(i), calibration.csp_c * t * t / inv_sin_dip,
                  csp_distance_cap_m(t) / inv_sin_dip);
    }
  };
  add_cutoffs(fw, fw_layers);
  add_cutoffs(hw, hw_layers);
  // Depth extent of each smear profile, to skip beds that do not reach a station.
  // The base is the hanging-wall cutoff's base depth itself (not origin + Lf·sin δ, which can
  // round below it), and s is clamped to Lf, so a station exactly at the base of a cutoff gets
  // the profile's end value instead of 0 (found by helper qa; Lf·sin δ and the depth differ
  // in the last bit for round inputs, e.g. throw 50, Tc 10, dip 70).
  std::vector<double> profile_base_m;
  profile_base_m.reserve(profiles.size());
  for (const auto& p : profiles) profile_base_m.push_back(p.base_m);

  // 4. Stations. Depths increase, so each wall is walked with forward-only cursors.
  const int n = fault.stations;
  out.stations.resize(static_cast<std::size_t>(n));
  const double dz = (z_bot - z_top) / (n - 1);
  // h = AFPD/((ρw − ρhc)·g) with AFPD in bar: one factor for every station.
  const double metres_per_bar =
      column_height_m(1.0, fault.water_density_kg_m3, fault.hydrocarbon_density_kg_m3);
  Column::Cursor fw_here, fw_above, hw_here, hw_below, fw_shale, hw_shale;
  bool low_sgr = false;
  std::size_t high_sgr = 0;
  double highest_column_m = 0.0;
  for (int s = 0; s < n; ++s) {
    Station& st = out.stations[static_cast<std::size_t>(s)];
    const double z = s == n - 1 ? z_bot : z_top + dz * s;
    st.depth_m = z;
    st.distance_m = (z - z_top) * inv_sin_dip;
    const std::size_t i_fw = fw.layer_at(z, fw_here), i_hw = hw.layer_at(z, hw_here);
    st.juxtaposition = juxtaposition_of(fw.lithology_of(i_fw), hw.lithology_of(i_hw));
    // SGR (Yielding et al. 1997): mean of the footwall window [z − throw, z] and the
    // hanging-wall window [z, z + throw]; identical when both walls hold the same sequence.
    // Same arithmetic as Column::sgr_pct (station_sgr.hpp relies on bit-identical values).
    st.sgr_pct = 0.5 * (fw.sgr_pct(z - throw_m, z, fw_above, fw_shale) +
                        hw.sgr_pct(z, z + throw_m, hw_shale, hw_below));
    st.csp = cutoffs.csp_at(z);
    double thickness = 0.0;
    for (std::size_t b = 0; b < profiles.size(); ++b) {
      if (z < profiles[b].origin_m || z > profile_base_m[b]) continue;
      thickness += profiles[b].profile.thickness_m(std::min(
          (z - profiles[b].origin_m) * inv_sin_dip, profiles[b].profile.trace_length_m));
    }
    st.smear_thickness_m = thickness;
    st.afpd_bar = across_fault_pressure_difference_bar(st.sgr_pct, std::max(fault.max_burial_m, z));
    st.column_height_m = st.afpd_bar * metres_per_bar;
    low_sgr = low_sgr || st.sgr_pct < kBretanMinSgrPct;
    if (st.sgr_pct > kBretanMaxSgrPct) {
      ++high_sgr;
      highest_column_m = std::max(highest_column_m, st.column_height_m);
    }
  }
  // docs/design/MODELS.md: "Near d -> 0 cap d at Tc/2 and say so": the stations where a cutoff's term
  // of Eq. 1 used the cap (inside a clay cutoff or within Tc/2 of it along the fault).
  {
    std::vector<char> capped(static_cast<std::size_t>(n), 0);
    std::size_t count = 0;
    for (std::size_t k = 0; k < cutoffs.top_m.size(); ++k) {
      const double lo = cutoffs.top_m[k] - cutoffs.cap_depth_m[k];
      const double hi = cutoffs.base_m[k] + cutoffs.cap_depth_m[k];
      if (!(dz > 0) || hi < z_top || lo > z_bot) continue;
      const auto first = static_cast<int>(std::max(0.0, std::floor((lo - z_top) / dz)));
      const auto last = static_cast<int>(std::min(n - 1.0, std::ceil((hi - z_top) / dz)));
      for (int s = first; s <= last; ++s) {
        const double z = out.stations[static_cast<std::size_t>(s)].depth_m;
        const double d = std::max(cutoffs.top_m[k] - z, z - cutoffs.base_m[k]);
        if (d < cutoffs.cap_depth_m[k] && !capped[static_cast<std::size_t>(s)]) {
          capped[static_cast<std::size_t>(s)] = 1;
          ++count;
        }
      }
    }
    if (count > 0) {
      out.notes.push_back("csp: the distance d of Eq. 1 is capped at Tc/2 at " +
                          std::to_string(count) + " of " + std::to_string(n) +
                          " stations (inside a clay cutoff or within Tc/2 of it along the fault)");
    }
  }
  if (low_sgr) {
    out.notes.push_back(
        "afpd_bar at stations with sgr_pct < 20 extrapolates the Bretan et al. "
        "(2003) envelope: such fault rock is usually taken as non-sealing");
  }
  if (high_sgr > 0) {
    // 10^(SGR/27 − C) grows without bound: SGR 85 % gives 445 bar and a 13.7 km column
    // (found by helper qa); say that these are beyond the data the envelope was fitted to.
    // one snprintf, not streams: predict() runs 10^5 times a second
    char note[384];
    std::snprintf(note, sizeof note,
                  "afpd_bar and column_height_m at %zu of %d stations with sgr_pct > 50 "
                  "extrapolate the Bretan et al. (2003) envelope beyond the SGR it was fitted to "
                  "(about 15-50 %%): up to %.4g m of column, an upper bound at best (other limits, "
                  "e.g. top-seal capacity or the trap's spill point, usually govern)",
                  high_sgr, n, highest_column_m);
    out.notes.emplace_back(note);
  }
  // Cohesion enters no equation of the analytic model (Eq. 3's failure angle depends on φ
  // alone): a user who gives it is told (helper qa), in the model's words.
  for (const auto* wall : {&fw_layers, &hw_layers}) {
    if (std::any_of(wall->begin(), wall->end(), [](const Layer& l) { return l.cohesion_pa > 0; })) {
      out.notes.push_back(
          "cohesion_pa is read but not used: the failure plane angle of Eq. 3 (45 + phi/2) and "
          "so Eqs. 4-5 depend on the friction angle alone");
      break;
    }
  }
  // An angle in radians passes every range check (a 70° dip given as 1.2217 predicted a
  // smear 44 times too thin; library review): say what it would be in degrees.
  constexpr double kHalfPi = 1.5707963267948966;
  if (fault.dip_deg && *fault.dip_deg <= kHalfPi)
    out.notes.push_back("fault dip_deg = " + fmt(*fault.dip_deg) +
                        " is a dip of under 1.6 deg: if it was given in radians it is " +
                        fmt(*fault.dip_deg / kDegToRad) + " deg (angles are in degrees)");
  std::unordered_set<std::string> radian_like;  // one note per layer name (a set: 10^5 layers)
  for (const auto* wall : {&fw_layers, &hw_layers})
    for (const auto& l : *wall)
      if (l.friction_angle_deg > 0.0 && l.friction_angle_deg <= kHalfPi && radian_like.insert(l.name).second) {
        out.notes.push_back("layer '" + l.name + "': friction_angle_deg = " + fmt(l.friction_angle_deg) +
                            " is under 1.6 deg: if it was given in radians it is " +
                            fmt(l.friction_angle_deg / kDegToRad) + " deg (angles are in degrees)");
      }
  const bool same_walls =
      fw_layers.size() == hw_layers.size() &&
      std::equal(fw_layers.begin(), fw_layers.end(), hw_layers.begin(), [](const Layer& a, const Layer& b) {
        return a.name == b.name && a.thickness_m == b.thickness_m && a.vshale == b.vshale;
      });
  if (!same_walls) {
    out.notes.push_back(
        "growth fault: sgr_pct uses the throw of the top horizon (throw_m) as its window at "
        "every depth, the mean of the footwall and hanging-wall windows (docs/models.md choice "
        "7), although deeper beds are offset by their own bed_throw_m");
  }
  if (!profiles.empty()) {
    out.notes.push_back(
        "smear_thickness_m along the fault is smear's modelled profile (Eq. 5 "
        "mean with a CSP-like 1/d shape from both cutoffs), not the paper's claim");
  }
  if (!calibration.calibrated && calibration.k == 1.0) {
    out.notes.push_back("uncalibrated: k = 1 in Eq. 5");
  } else if (!calibration.calibrated) {
    // A library caller who sets k but not `calibrated` was told "k = 1" (helper qa).
    out.notes.push_back("k = " + fmt(calibration.k) +
                        " in Eq. 5 was set without marking the calibration as calibrated "
                        "(Calibration::calibrated is false)");
  }
  return out;
}

}  // namespace smear::analytic
