// Smear measurement (docs/design/SDEM.md §3) on synthetic particle layouts whose answer is known.
#include "smear/sdem/smear_measurement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace smear::sdem;

namespace {

constexpr double kDip = 65.0 * 3.14159265358979323846 / 180.0;

// A hexagonal lattice of discs (radius r) filling 0.6 m x 0.3 m. A normal fault dipping 65°
// to the right passes through (0.3, 0.15): its centre line is x_f(y) = 0.3 + (0.15 − y)/tan 65°.
// The hanging wall (right) has moved by `throw_m` down-dip. Across a 2 cm wide zone around
// the centre line the displacement ramps linearly from 0 to the hanging-wall value. The
// footwall bed lies at y ∈ [0.17, 0.22], the hanging-wall bed at y ∈ [0.02, 0.07] (the throw
// seen by the beds is 0.15 m, Tc = 0.05 m). Inside the gap 0.07 < y < 0.17, clay lies in a
// band around the centre line of thickness band(d/Lf) (0 = no clay there), d measured down
// the trace from the footwall cutoff.
struct Layout {
  ParticleState state;
  std::vector<std::uint8_t> source;
  FaultHint hint;
};

double normal_distance(double x, double y) {
  // signed distance normal to the fault line, positive on the hanging-wall side
  double xf = 0.3 + (0.15 - y) / std::tan(kDip);
  return (x - xf) * std::sin(kDip);
}

// Adds a disc of radius r at each site of a hexagonal lattice filling 0.6 m x 0.3 m for which
// `site(x, y, frac, src)` returns true: frac is its share of the hanging wall's displacement,
// src whether it is source bed.
void fill_lattice(Layout& L, double r, const std::function<bool(double, double, double&, bool&)>& site) {
  const double dy = r * std::sqrt(3.0);
  int row = 0;
  for (double y = r; y < 0.3; y += dy, ++row)
    for (double x = r + (row % 2) * r; x < 0.6; x += 2 * r) {
      double frac = 0;
      bool src = false;
      if (!site(x, y, frac, src)) continue;
      L.state.push_back(x, y, r, src ? 1 : 0, 0);
      L.state.ux.back() = frac * L.hint.hanging_wall_ux_m;
      L.state.uy.back() = frac * L.hint.hanging_wall_uy_m;
      L.source.push_back(src ? 1 : 0);
    }
}

Layout make_layout(const std::function<double(double)>& band, double zone_width = 0.02,
                   double r = 0.0015) {
  Layout L;
  const double throw_m = 0.15;
  const double slip = throw_m / std::sin(kDip);
  L.hint = {slip * std::cos(kDip), -slip * std::sin(kDip), 0.05};
  const double lf = 0.10 / std::sin(kDip);
  fill_lattice(L, r, [&](double x, double y, double& frac, bool& src) {
    double b = normal_distance(x, y);
    frac = std::clamp((b + 0.5 * zone_width) / zone_width, 0.0, 1.0);
    if (b < 0 && y >= 0.17 && y <= 0.22) src = true;
    if (b > 0 && y >= 0.02 && y <= 0.07) src = true;
    if (y > 0.07 && y < 0.17) {
      double d = (0.17 - y) / std::sin(kDip) / lf;  // distance down the trace / Lf
      double t = band(d);
      if (t > 0 && std::abs(b) <= 0.5 * t) src = true;
    }
    return true;
  });
  return L;
}

TEST(SmearMeasurement, StraightBandOfKnownThickness) {
  auto L = make_layout([](double) { return 0.01; });
  auto m = measure_smear(L.state, L.source, L.hint);
  ASSERT_EQ(m.status, SmearStatus::ok) << m.message;
  // trace follows the centre line
  for (double y : {0.08, 0.12, 0.16})
    EXPECT_NEAR(trace_x_at(m.trace, y), 0.3 + (0.15 - y) / std::tan(kDip), 0.003) << y;
  // cutoffs at the bed boundaries (0.17 footwall base, 0.07 hanging-wall top)
  EXPECT_NEAR(m.footwall_cutoff_y_m, 0.17, 0.003);
  EXPECT_NEAR(m.hanging_wall_cutoff_y_m, 0.07, 0.003);
  EXPECT_NEAR(m.fault_trace_length_m, 0.10 / std::sin(kDip), 0.007);
  EXPECT_NEAR(m.thickness_mean_m, 0.01, 0.0015);
  EXPECT_GT(m.thickness_min_m, 0.007);
  EXPECT_TRUE(m.continuous);
  ASSERT_EQ(m.profile.size(), 20u);
  EXPECT_NEAR(m.profile.front().d_over_lf, 0.025, 1e-12);
}

TEST(SmearMeasurement, OneDiscFarAwayChangesNothingAndCostsNothing) {
  // A damaged snapshot's disc at y = 10^12 m sized the rows by the extent (10^14 rows, out of
  // memory; helper review): only rows holding particles count now. A sand disc far above the
  // box, in a row of its own, gives no trace point and lies in no far-field window of the bed.
  const auto L = make_layout([](double) { return 0.01; });
  const auto m = measure_smear(L.state, L.source, L.hint);
  for (const double y_far : {1e12, 1e300}) {
    SCOPED_TRACE(y_far);
    auto far = L;
    far.state.push_back(0.3, y_far, 0.0015, 0, 0);
    far.source.push_back(0);
    const auto mf = measure_smear(far.state, far.source, far.hint);
    ASSERT_EQ(mf.status, SmearStatus::ok) << mf.message;
    EXPECT_EQ(mf.trace.size(), m.trace.size());
    EXPECT_EQ(mf.fault_trace_length_m, m.fault_trace_length_m);
    EXPECT_EQ(mf.thickness_mean_m, m.thickness_mean_m);
  }
  // and a source thickness far beyond the box: bounded work, no overflow (a result, whatever it is)
  auto huge = L;
  huge.hint.source_thickness_m = 1e300;
  (void)measure_smear(huge.state, huge.source, huge.hint);
}

// A trace that stops short of the hanging-wall cutoff (below y = 0.10 every particle moved
// with the hanging wall, as where the basement forms the footwall) is clamped at its end:
// the status stays ok, but the coverage says how much of the 0.07–0.17 m gap it reaches
// (by hand about 0.7: the trace's lowest row centre lies near 0.10 m) and the message says so.
// The full trace of the straight band reaches the whole gap, and its message is the verdict alone.
TEST(SmearMeasurement, ATraceShortOfACutoffIsReportedWithItsCoverage) {
  auto full = make_layout([](double) { return 0.01; });
  const auto mf = measure_smear(full.state, full.source, full.hint);
  ASSERT_EQ(mf.status, SmearStatus::ok) << mf.message;
  EXPECT_GT(mf.trace_coverage, 0.95);
  EXPECT_EQ(mf.message, "continuous smear");

  auto L = make_layout([](double) { return 0.01; });
  for (std::size_t i = 0; i < L.state.size(); ++i)
    if (L.state.y[i] < 0.10) {
      L.state.ux[i] = L.hint.hanging_wall_ux_m;
      L.state.uy[i] = L.hint.hanging_wall_uy_m;
    }
  const auto m = measure_smear(L.state, L.source, L.hint);
  ASSERT_EQ(m.status, SmearStatus::ok) << m.message;
  EXPECT_NEAR(m.trace_coverage, 0.7, 0.06);
  EXPECT_LT(m.fault_trace_length_m, 0.8 * mf.fault_trace_length_m);
  EXPECT_NE(m.message.find("reaches only"), std::string::npos) << m.message;
  EXPECT_NE(m.message.find("between the cutoffs"), std::string::npos) << m.message;
}

// The sandbox's geometry (sandbox.hpp): below y = 0.10 the footwall is a rigid basement face
// along the fault's centre line, so no footwall particles lie there (removed), the particles
// beside the face moved at least half the slip (the right half of the 2 cm ramp) and the
// 1 cm of clay lies against the face (0 ≤ b ≤ 1 cm) instead of around the centre line. By
// hand: no row below 0.10 has a particle split, so the trace without the face stops there
// (coverage about 0.7 of the 0.07–0.17 m gap, as in the test above); with the face given in
// the hint it runs down the face to the hanging-wall cutoff at 0.07 m, Lf = 0.10/sin 65° =
// 0.110 m, and every station reads the 1 cm of clay (bins of 3 mm: ±1.5 mm). The trace points
// below the face top lie on the face and are flagged, and the layer dips leave them out.
Layout make_layout_with_face(double face_top_y) {
  auto L = make_layout([](double) { return 0.01; });
  Layout F;
  F.hint = L.hint;
  F.hint.face_top_x_m = 0.3 + (0.15 - face_top_y) / std::tan(kDip);
  F.hint.face_top_y_m = face_top_y;
  F.hint.face_dip_deg = 65.0;
  F.hint.face_length_m = face_top_y / std::sin(kDip);
  for (std::size_t i = 0; i < L.state.size(); ++i) {
    const double x = L.state.x[i], y = L.state.y[i], b = normal_distance(x, y);
    bool src = L.source[i] != 0;
    if (y < face_top_y) {
      if (b < 0) continue;  // inside the basement block
      if (y > 0.07 && y < 0.17) src = b <= 0.01;
    }
    F.state.push_back(x, y, L.state.radius[i], src ? 1 : 0, 0);
    F.state.ux.back() = L.state.ux[i];
    F.state.uy.back() = L.state.uy[i];
    F.source.push_back(src ? 1 : 0);
  }
  return F;
}

TEST(SmearMeasurement, TheTraceFollowsARigidFootwallFaceToACutoffOnIt) {
  const auto F = make_layout_with_face(0.10);
  FaultHint no_face = F.hint;
  no_face.face_length_m = 0;
  const auto m0 = measure_smear(F.state, F.source, no_face);
  ASSERT_EQ(m0.status, SmearStatus::ok) << m0.message;
  EXPECT_NEAR(m0.trace_coverage, 0.7, 0.06);
  SmearMeasurementOptions off;
  off.trace_footwall_face = false;
  const auto m_off = measure_smear(F.state, F.source, F.hint, off);
  EXPECT_EQ(m_off.trace_coverage, m0.trace_coverage);
  EXPECT_EQ(m_off.thickness_mean_m, m0.thickness_mean_m);

  const auto m = measure_smear(F.state, F.source, F.hint);
  ASSERT_EQ(m.status, SmearStatus::ok) << m.message;
  EXPECT_EQ(m.trace_coverage, 1.0);
  EXPECT_EQ(m.message, "continuous smear");
  EXPECT_NEAR(m.hanging_wall_cutoff_y_m, 0.07, 0.003);
  EXPECT_NEAR(m.fault_trace_length_m, 0.10 / std::sin(kDip), 0.007);
  EXPECT_NEAR(m.thickness_mean_m, 0.01, 0.0015);
  for (const auto& s : m.profile) {
    EXPECT_NEAR(s.thickness_m, 0.01, 0.0035) << s.d_over_lf;
    // below the face's top the zone stops at the face: the 1 cm ramp to f = 0.95 is 4 bins
    // of 3 mm with the margin (5 where the station lies just off the face, near its top), not
    // the 17 empty bins inside the basement as well (a station whose strip reaches past the
    // face's top, within 3 mm of it, keeps them)
    if (s.y_m < 0.097) {
      EXPECT_LE(s.zone_width_m, 0.0151) << s.d_over_lf << " " << s.y_m;
    }
    if (s.y_m < 0.085) {
      EXPECT_LE(s.zone_width_m, 0.0121) << s.d_over_lf;
    }
  }
  EXPECT_TRUE(m.continuous);
  std::size_t on_face = 0;
  for (const auto& p : m.trace) {
    if (p.y_m < 0.095 && p.y_m > 0.005) {
      EXPECT_TRUE(p.on_face) << p.y_m;
      EXPECT_NEAR(p.x_m, 0.3 + (0.15 - p.y_m) / std::tan(kDip), 1e-9) << p.y_m;
    }
    if (p.y_m > 0.105) {
      EXPECT_FALSE(p.on_face) << p.y_m;
    }
    on_face += p.on_face ? 1 : 0;
  }
  EXPECT_GE(on_face, 10u);
  // one layer everywhere: the dip fit uses the trace points off the face only
  const std::vector<int> layer(F.state.size(), 0);
  const auto dips = fault_dip_by_layer(F.state, m.trace, layer, 1);
  ASSERT_EQ(dips.size(), 1u);
  EXPECT_EQ(dips[0].rows + on_face, m.trace.size());
  EXPECT_GT(dips[0].y_base_m, 0.095);  // the row straddling the face top (0.0915–0.1005) is a split row
}

// The same geometry at any dip δ, the face top at y = 0.10 and a drag layer: the particles
// within w (normal distance) of the face moved 0.3 of the slip. The fault line passes
// through (0.3, 0.15); beds as above, so the cutoffs lie at 0.17 and 0.07 m and
// Lf = 0.10/sin δ by hand; the clay lies in 0 ≤ b ≤ 1 cm against the face.
Layout make_dipping_face_layout(double dip_deg, double drag_w, double r = 0.0015) {
  const double dip = dip_deg * 3.14159265358979323846 / 180.0;
  const double slip = 0.15 / std::sin(dip), zone = 0.02;
  Layout L;
  L.hint = {slip * std::cos(dip), -slip * std::sin(dip), 0.05};
  L.hint.face_top_x_m = 0.3 + 0.05 * std::cos(dip) / std::sin(dip);
  L.hint.face_top_y_m = 0.10;
  L.hint.face_dip_deg = dip_deg;
  L.hint.face_length_m = 0.10 / std::sin(dip);
  fill_lattice(L, r, [&](double x, double y, double& frac, bool& src) {
    const double b = (x - (0.3 + (0.15 - y) * std::cos(dip) / std::sin(dip))) * std::sin(dip);
    frac = std::clamp((b + 0.5 * zone) / zone, 0.0, 1.0);
    src = (b < 0 && y >= 0.17 && y <= 0.22) || (b > 0 && y >= 0.02 && y <= 0.07);
    if (y < 0.10) {
      if (b < 0) return false;  // the basement block
      if (b < drag_w) frac = 0.3;
      if (y > 0.07) src = b <= 0.01;
    } else if (y < 0.17 && std::abs(b) <= 0.005) {
      src = true;
    }
    return true;
  });
  return L;
}

TEST(SmearMeasurement, TheFaceTraceHasTheLengthOfTheGapAtAnyDip) {
  for (double dip : {90.0, 65.0, 50.0}) {
    const auto L = make_dipping_face_layout(dip, 0.0);
    const auto m = measure_smear(L.state, L.source, L.hint);
    ASSERT_EQ(m.status, SmearStatus::ok) << dip << ": " << m.message;
    EXPECT_EQ(m.trace_coverage, 1.0) << dip;
    EXPECT_NEAR(m.hanging_wall_cutoff_y_m, 0.07, 0.003) << dip;
    EXPECT_NEAR(m.footwall_cutoff_y_m, 0.17, 0.003) << dip;
    const double lf = 0.10 / std::sin(dip * 3.14159265358979323846 / 180.0);
    EXPECT_NEAR(m.fault_trace_length_m, lf, 0.07 * lf) << dip;
    EXPECT_NEAR(m.thickness_mean_m, 0.01, 0.002) << dip;
    // no point of a face row (wholly below the face top: y < 0.10 − half a row, 4.5 mm) lies
    // left of the face, and the trace never turns back up
    for (std::size_t k = 0; k < m.trace.size(); ++k) {
      const auto& p = m.trace[k];
      if (p.y_m < 0.095) {
        EXPECT_GE(p.x_m, 0.3 + (0.15 - p.y_m) / std::tan(dip * 3.14159265358979323846 / 180.0) - 1e-12)
            << dip << " " << p.y_m;
      }
      if (k > 0) {
        EXPECT_LT(p.y_m, m.trace[k - 1].y_m);
      }
    }
  }
}

TEST(SmearMeasurement, AHangingWallThatLagsTheBlockStillGivesItsBedTop) {
  // The hanging wall beyond the 2 cm zone moved 0.8 of the slip, not all of it (as at small
  // throw in the sandbox): no particle of its far-field window passes the f ≥ 0.95 filter of
  // the face rows, so the whole window counts and the cutoff is the bed's top, 0.07 m (a
  // first version read no_source_bed here).
  auto L = make_dipping_face_layout(65.0, 0.0);
  for (std::size_t i = 0; i < L.state.size(); ++i) {
    const double frac = L.state.ux[i] / L.hint.hanging_wall_ux_m;
    if (frac > 0.8) {
      L.state.ux[i] = 0.8 * L.hint.hanging_wall_ux_m;
      L.state.uy[i] = 0.8 * L.hint.hanging_wall_uy_m;
    }
  }
  const auto m = measure_smear(L.state, L.source, L.hint);
  ASSERT_EQ(m.status, SmearStatus::ok) << m.message;
  EXPECT_NEAR(m.hanging_wall_cutoff_y_m, 0.07, 0.003);
  EXPECT_EQ(m.trace_coverage, 1.0);
}

TEST(SmearMeasurement, MaterialDraggedBesideTheFaceIsTracedAtItsEdge) {
  // By hand: the split between the drag layer (f = 0.3) and the hanging wall lies w/sin 65°
  // right of the face in each row (2 cm: 2.21 cm); the trace's face rows sit there, off the
  // face, within a particle diameter (the split is placed between two particles).
  const double w = 0.02, dip = 65.0 * 3.14159265358979323846 / 180.0;
  const auto L = make_dipping_face_layout(65.0, w);
  const auto m = measure_smear(L.state, L.source, L.hint);
  ASSERT_EQ(m.status, SmearStatus::ok) << m.message;
  std::size_t checked = 0;
  for (const auto& p : m.trace)
    if (p.y_m < 0.085 && p.y_m > 0.015) {
      const double x_face = 0.3 + (0.15 - p.y_m) / std::tan(dip);
      EXPECT_FALSE(p.on_face) << p.y_m;
      EXPECT_NEAR(p.x_m - x_face, w / std::sin(dip), 0.003) << p.y_m;
      ++checked;
    }
  EXPECT_GE(checked, 5u);
  // the same layer 0.3 cm wide (under a grain diameter) leaves the trace on the face
  const auto thin = measure_smear(make_dipping_face_layout(65.0, 0.003).state,
                                  make_dipping_face_layout(65.0, 0.003).source, L.hint);
  ASSERT_EQ(thin.status, SmearStatus::ok) << thin.message;
  for (const auto& p : thin.trace)
    if (p.y_m < 0.085 && p.y_m > 0.015) {
      EXPECT_TRUE(p.on_face) << p.y_m;
    }
}

TEST(SmearMeasurement, LinearlyThinningBand) {
  auto L = make_layout([](double d) { return 0.016 - 0.010 * d; });
  auto m = measure_smear(L.state, L.source, L.hint);
  ASSERT_EQ(m.status, SmearStatus::ok) << m.message;
  EXPECT_NEAR(m.thickness_mean_m, 0.011, 0.0015);
  EXPECT_TRUE(m.continuous);
  // the profile follows the imposed thickness station by station
  for (const auto& s : m.profile)
    EXPECT_NEAR(s.thickness_m, 0.016 - 0.010 * s.d_over_lf, 0.003) << s.d_over_lf;
  EXPECT_GT(m.profile.front().thickness_m, m.profile.back().thickness_m + 0.006);
  EXPECT_NEAR(m.thickness_min_m, 0.006, 0.002);
}

TEST(SmearMeasurement, BreachedBand) {
  auto L = make_layout([](double d) { return (d > 0.4 && d < 0.6) ? 0.0 : 0.01; });
  auto m = measure_smear(L.state, L.source, L.hint);
  ASSERT_EQ(m.status, SmearStatus::ok) << m.message;
  EXPECT_FALSE(m.continuous);
  EXPECT_LT(m.thickness_min_m, 0.001);
  for (const auto& s : m.profile) {
    if (s.d_over_lf > 0.45 && s.d_over_lf < 0.55) {
      EXPECT_FALSE(s.sealed) << s.d_over_lf;
    }
  }
  EXPECT_TRUE(m.profile.front().sealed);
  EXPECT_TRUE(m.profile.back().sealed);
}

TEST(SmearMeasurement, StateWithoutFault) {
  auto L = make_layout([](double) { return 0.01; });
  for (std::size_t i = 0; i < L.state.size(); ++i) L.state.ux[i] = L.state.uy[i] = 0.0;
  auto m = measure_smear(L.state, L.source, L.hint);
  EXPECT_EQ(m.status, SmearStatus::no_fault);
  EXPECT_FALSE(m.continuous);
  // the whole box moved rigidly with the basement: still no fault
  for (std::size_t i = 0; i < L.state.size(); ++i) {
    L.state.ux[i] = L.hint.hanging_wall_ux_m;
    L.state.uy[i] = L.hint.hanging_wall_uy_m;
  }
  EXPECT_EQ(measure_smear(L.state, L.source, L.hint).status, SmearStatus::no_fault);
  // a basement that has not moved
  FaultHint still = L.hint;
  still.hanging_wall_ux_m = still.hanging_wall_uy_m = 0;
  EXPECT_EQ(measure_smear(L.state, L.source, still).status, SmearStatus::no_fault);
}

TEST(SmearMeasurement, NoSourceBedAndBadMask) {
  auto L = make_layout([](double) { return 0.01; });
  std::vector<std::uint8_t> none(L.source.size(), 0);
  EXPECT_EQ(measure_smear(L.state, none, L.hint).status, SmearStatus::no_source_bed);
  std::vector<std::uint8_t> short_mask(3, 1);
  EXPECT_THROW(measure_smear(L.state, short_mask, L.hint), std::invalid_argument);
}

}  // namespace

namespace {

// A normal fault that refracts: it dips 60° through the top and bottom "sand" layers and
// 45° through the "clay" between (y ∈ [0.1, 0.2] m), i.e. Eq. 3 for φ = 30° and 0°. Its
// centre line passes through (0.35, 0) and bends at the layer boundaries; the hanging
// wall (right of it) has moved 2 cm down a 60° dip, the footwall not at all.
double refracted_fault_x(double y) {
  const double c60 = 1.0 / std::tan(60.0 * 3.14159265358979323846 / 180.0);
  const double c45 = 1.0;
  if (y <= 0.1) return 0.35 - y * c60;
  if (y <= 0.2) return 0.35 - 0.1 * c60 - (y - 0.1) * c45;
  return 0.35 - 0.1 * c60 - 0.1 * c45 - (y - 0.2) * c60;
}

struct LayeredFault {
  ParticleState state;
  std::vector<int> layer;
  std::vector<std::uint8_t> source;
  FaultHint hint;
};

LayeredFault make_refracted_fault(double r = 0.001) {
  LayeredFault L;
  const double dip = 60.0 * 3.14159265358979323846 / 180.0;
  const double slip = 0.02 / std::sin(dip);
  L.hint = {slip * std::cos(dip), -slip * std::sin(dip), 0.1};
  const double dy = r * std::sqrt(3.0);
  int row = 0;
  for (double y = r; y < 0.3; y += dy, ++row)
    for (double x = r + (row % 2) * r; x < 0.6; x += 2 * r) {
      const int layer = y > 0.2 ? 0 : (y > 0.1 ? 1 : 2);  // top to bottom
      L.state.push_back(x, y, r, static_cast<std::uint16_t>(layer), 0);
      const bool hanging = x > refracted_fault_x(y);
      L.state.ux.back() = hanging ? L.hint.hanging_wall_ux_m : 0.0;
      L.state.uy.back() = hanging ? L.hint.hanging_wall_uy_m : 0.0;
      L.layer.push_back(layer);
      L.source.push_back(layer == 1 ? 1 : 0);
    }
  return L;
}

}  // namespace

TEST(FaultDipByLayer, ReadsTheRefractionOfAKinkedFault) {
  const auto L = make_refracted_fault();
  const auto m = measure_smear(L.state, L.source, L.hint);
  ASSERT_GE(m.trace.size(), 20u);
  const auto dips = fault_dip_by_layer(L.state, m.trace, L.layer, 3);
  ASSERT_EQ(dips.size(), 3u);
  const double expected[3] = {60.0, 45.0, 60.0};
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(dips[l].layer, l);
    EXPECT_GE(dips[l].rows, 10u) << "layer " << l;
    EXPECT_NEAR(dips[l].dip_deg, expected[l], 2.0) << "layer " << l;
    EXPECT_GE(dips[l].y_top_m, dips[l].y_base_m);
  }
  // every trace point belongs to the layer it lies in (the footwall side holds that layer)
  EXPECT_GT(dips[0].y_base_m, 0.2 - 0.01);
  EXPECT_LT(dips[2].y_top_m, 0.1 + 0.01);
}

TEST(FaultDipByLayer, StraightFaultReadsTheSameDipInEveryLayer) {
  // the 65° fault of make_layout: every layer the trace crosses reads 65°
  auto L = make_layout([](double) { return 0.01; });
  const auto m = measure_smear(L.state, L.source, L.hint);
  std::vector<int> layer(L.state.size());
  for (std::size_t i = 0; i < layer.size(); ++i) layer[i] = L.state.y[i] > 0.15 ? 0 : 1;
  const auto dips = fault_dip_by_layer(L.state, m.trace, layer, 2);
  for (const auto& d : dips) {
    EXPECT_GE(d.rows, 10u);
    EXPECT_NEAR(d.dip_deg, 65.0, 1.5);
  }
}

TEST(FaultDipByLayer, ATraceLeaningOverTheFootwallReadsAbove90) {
  // mirror the layout in x about its centre: the hanging wall (moved) is still on the right,
  // but the boundary now climbs to the right, i.e. leans back over the footwall
  auto L = make_refracted_fault();
  LayeredFault M;
  M.hint = L.hint;
  for (std::size_t i = 0; i < L.state.size(); ++i) {
    const double x = 0.6 - L.state.x[i], y = L.state.y[i];
    M.state.push_back(x, y, L.state.radius[i], L.state.material[i], 0);
    const bool hanging = x > 0.6 - refracted_fault_x(y);
    M.state.ux.back() = hanging ? M.hint.hanging_wall_ux_m : 0.0;
    M.state.uy.back() = hanging ? M.hint.hanging_wall_uy_m : 0.0;
    M.layer.push_back(L.layer[i]);
    M.source.push_back(L.source[i]);
  }
  const auto m = measure_smear(M.state, M.source, M.hint);
  const auto dips = fault_dip_by_layer(M.state, m.trace, M.layer, 3);
  const double expected[3] = {120.0, 135.0, 120.0};
  for (int l = 0; l < 3; ++l) EXPECT_NEAR(dips[l].dip_deg, expected[l], 2.0) << "layer " << l;
}

TEST(FaultDipByLayer, TooShortATraceAndBadInput) {
  const auto L = make_refracted_fault(0.002);
  // no trace: nothing measured, but one entry per layer
  auto dips = fault_dip_by_layer(L.state, {}, L.layer, 3);
  ASSERT_EQ(dips.size(), 3u);
  for (const auto& d : dips) {
    EXPECT_EQ(d.rows, 0u);
    EXPECT_EQ(d.dip_deg, 0.0);
  }
  // particles without a layer (negative) are ignored: with none, no layer is found
  std::vector<int> none(L.state.size(), -1);
  const auto m = measure_smear(L.state, L.source, L.hint);
  for (const auto& d : fault_dip_by_layer(L.state, m.trace, none, 3)) EXPECT_EQ(d.rows, 0u);
  EXPECT_THROW(fault_dip_by_layer(L.state, m.trace, std::vector<int>(3, 0), 3), std::invalid_argument);
  EXPECT_TRUE(fault_dip_by_layer(L.state, m.trace, L.layer, 0).empty());
}
