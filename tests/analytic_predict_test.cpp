// predict(): docs/design/MODELS.md's example, the paper's configuration, multi-bed and growth-fault
// geometry, CSP summed over two beds, the physical invariants and the no-smear cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "smear/analytic/clay_smear_potential.hpp"
#include "smear/analytic/prediction.hpp"
#include "support/models_example.hpp"

using namespace smear::analytic;

namespace {

using smear::test::bed;
using smear::test::models_example;
using smear::test::same_both_sides;
Fault fault(double throw_m, std::optional<double> dip, int stations = 200, double top = 0.0) {
  Fault f;
  f.throw_m = throw_m;
  f.dip_deg = dip;
  f.stations = stations;
  f.depth_top_m = top;
  return f;
}
Stratigraphy paper_sandbox(double phi_clay, double tc) {
  return same_both_sides({bed("upper sand", 0.10, Lithology::sand, 35, 0.0),
                          bed("clay", tc, Lithology::clay, phi_clay, 1.0),
                          bed("lower sand", 0.10, Lithology::sand, 35, 0.0)});
}

}  // namespace

TEST(Predict, ModelsExampleNumbers) {
  Fault f = fault(50, 70.0, 200, 1200);
  f.max_burial_m = 2500;
  const auto p = predict(models_example(), f, {});
  ASSERT_EQ(p.beds.size(), 1u);
  const auto& b = p.beds[0];
  EXPECT_EQ(b.name, "clay A");
  EXPECT_NEAR(b.theta_clay_deg, 51.0, 1e-12);
  EXPECT_NEAR(b.theta_sand_deg, 62.5, 1e-12);
  EXPECT_NEAR(b.unstable_volume_m2, 28.92, 0.005);
  EXPECT_NEAR(b.fault_trace_length_m, 63.85, 0.005);
  EXPECT_NEAR(b.smear_thickness_mean_m, 0.4530, 0.00005);
  EXPECT_NEAR(b.ssf, 5.0, 1e-12);
  EXPECT_FALSE(b.continuous);  // 5 > SSFc = 4
  EXPECT_FALSE(p.calibration.calibrated);
  EXPECT_EQ(p.stations.size(), 200u);
  EXPECT_DOUBLE_EQ(p.stations.front().depth_m, 1200.0);
  EXPECT_DOUBLE_EQ(p.stations.back().depth_m, 1310.0);  // hanging-wall base 1250 + 60
  EXPECT_NEAR(p.stations.back().distance_m, 110.0 / std::sin(70.0 * M_PI / 180.0), 1e-9);
}

TEST(Predict, CspCapAtTcOverTwoIsSaid) {
  // docs/design/MODELS.md: "cap d at Tc/2 and say so". Example: stations every 110/199 m from 1200 to
  // 1310 m; clay cutoffs 1220-1230 (footwall) and 1270-1280 m (hanging wall); the cap
  // Tc/2 = 5 m along the fault is 5·sin 70° = 4.698 m in depth, so the stations in
  // (1215.302, 1234.698) and (1265.302, 1284.698) use it: 35 + 35 = 70 of 200 (counted by hand
  // over the station depths 1200 + 110·s/199).
  Fault f = fault(50, 70.0, 200, 1200);
  const auto p = predict(models_example(), f, {});
  bool said = false;
  for (const auto& n : p.notes)
    said = said || n.find("capped at Tc/2 at 70 of 200 stations") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Predict, AnglesThatLookLikeRadiansAreSaidInDegrees) {
  // 70° given as 1.2217 rad passes (0, 90]: the note gives 1.2217 rad = 70 deg; so for a
  // friction angle of 0.2094 (12°). Degrees of 2 or more, and φ = 0, say nothing.
  auto has = [](const Prediction& p, const std::string& text) {
    return std::any_of(p.notes.begin(), p.notes.end(),
                       [&](const std::string& n) { return n.find(text) != std::string::npos; });
  };
  const auto p = predict(models_example(), fault(50, 1.2217, 200, 1200), {});
  EXPECT_TRUE(has(p, "fault dip_deg = 1.222 is a dip of under 1.6 deg: if it was given in radians it is 70 deg"));
  Stratigraphy s = models_example();
  s.footwall[1].friction_angle_deg = 0.2094;
  const auto q = predict(s, fault(50, 70.0, 200, 1200), {});
  EXPECT_TRUE(has(q, "friction_angle_deg = 0.2094 is under 1.6 deg: if it was given in radians it is 12 deg"));
  EXPECT_FALSE(has(q, "fault dip_deg"));
  s.footwall[1].friction_angle_deg = 0.0;
  EXPECT_FALSE(has(predict(s, fault(50, 2.0, 200, 1200), {}), "radians"));
}

TEST(Predict, PaperConfigurationDipsAtThetaSand) {
  // φc = 5°, φs = 35°, Tc = 0.10 m, throw 0.42 m, no dip given -> δ = θs = 62.5°.
  // V/Lf = 3.957641e-3/0.586239 = 6.7509e-3 m (arithmetic in analytic_equations_test.cpp).
  const auto p = predict(paper_sandbox(5.0, 0.10), fault(0.42, std::nullopt), {});
  EXPECT_TRUE(p.dip_from_sand);
  EXPECT_NEAR(p.dip_deg, 62.5, 1e-12);
  ASSERT_EQ(p.beds.size(), 1u);
  EXPECT_NEAR(p.beds[0].smear_thickness_mean_m, 6.7509e-3, 1e-7);
  EXPECT_NEAR(p.beds[0].ssf, 4.2, 1e-12);
  EXPECT_FALSE(p.beds[0].continuous);
}

TEST(Predict, CalibrationConstantScalesThickness) {
  Calibration c;
  c.k = 2.5;
  c.calibrated = true;
  c.source = "test";
  const auto p1 = predict(models_example(), fault(50, 70.0), {});
  const auto p2 = predict(models_example(), fault(50, 70.0), c);
  EXPECT_NEAR(p2.beds[0].smear_thickness_mean_m, 2.5 * p1.beds[0].smear_thickness_mean_m, 1e-12);
  EXPECT_TRUE(p2.calibration.calibrated);
}

TEST(Predict, ThetaSandIsThicknessWeightedOverNonClayInTheWindow) {
  // sand1 10 m φ30, clay 2 m, sand2 5 m φ36, sand3 20 m φ40; throw 4, dip 90, top 0.
  // Window [10, 16] (FW cutoff top to HW cutoff base): FW sand2 [12,16] 4 m φ36,
  // HW sand1 [10,14] 4 m φ30 -> φs = (4·36 + 4·30)/8 = 33°, θs = 61.5°.
  const auto s = same_both_sides(
      {bed("sand1", 10, Lithology::sand, 30, 0.1), bed("clay", 2, Lithology::clay, 10, 0.9),
       bed("sand2", 5, Lithology::sand, 36, 0.1), bed("sand3", 20, Lithology::sand, 40, 0.1)});
  const auto p = predict(s, fault(4, 90.0), {});
  ASSERT_EQ(p.beds.size(), 1u);
  EXPECT_NEAR(p.beds[0].phi_sand_deg, 33.0, 1e-12);
  EXPECT_NEAR(p.beds[0].theta_sand_deg, 61.5, 1e-12);
}

TEST(Predict, TwoBedsAndCspSummedOverFourCutoffs) {
  // sand 10 (φ30) | clay A 2 (φ10) | sand 8 | clay B 4 (φ20) | sand 20; throw 6, dip 90.
  // FW cutoffs: A [10,12], B [20,24]; HW (shifted 6): A [16,18], B [26,30].
  const auto s = same_both_sides(
      {bed("sand1", 10, Lithology::sand, 30, 0.1), bed("clay A", 2, Lithology::clay, 10, 0.9),
       bed("sand2", 8, Lithology::sand, 30, 0.1), bed("clay B", 4, Lithology::clay, 20, 0.9),
       bed("sand3", 20, Lithology::sand, 30, 0.1)});
  const auto p = predict(s, fault(6, 90.0, 51), {});  // stations every 1 m from 0 to 50
  ASSERT_EQ(p.beds.size(), 2u);
  // Bed A: θc 50°, θs 60°: V = (0.839100 − 0.577350)·4 = 1.046997, Lf = 8, T = 0.130875.
  EXPECT_NEAR(p.beds[0].unstable_volume_m2, 1.046997, 1e-6);
  EXPECT_NEAR(p.beds[0].fault_trace_length_m, 8.0, 1e-12);
  EXPECT_NEAR(p.beds[0].smear_thickness_mean_m, 0.130875, 1e-6);
  EXPECT_NEAR(p.beds[0].ssf, 3.0, 1e-12);
  EXPECT_TRUE(p.beds[0].continuous);
  // Bed B: θc 55°: V = (0.700208 − 0.577350)·16 = 1.965716, Lf = 10, T = 0.196572, SSF 1.5.
  EXPECT_NEAR(p.beds[1].unstable_volume_m2, 1.965716, 1e-6);
  EXPECT_NEAR(p.beds[1].smear_thickness_mean_m, 0.196572, 1e-6);
  EXPECT_NEAR(p.beds[1].ssf, 1.5, 1e-12);
  // CSP at z = 14: A_fw d 2 -> 4/2, A_hw d 2 -> 4/2, B_fw d 6 -> 16/6, B_hw d 12 -> 16/12 = 8.
  ASSERT_NEAR(p.stations[14].depth_m, 14.0, 1e-12);
  EXPECT_NEAR(p.stations[14].csp, 8.0, 1e-12);
  // z = 11, inside A_fw: d capped at 1 -> 4; A_hw 4/5; B_fw 16/9; B_hw 16/15 -> 7.644444.
  EXPECT_NEAR(p.stations[11].csp, 4.0 + 0.8 + 16.0 / 9.0 + 16.0 / 15.0, 1e-12);
  // Juxtaposition at 11: FW clay A, HW sand1 [6,16]: sand-clay; at 40: sand-sand.
  EXPECT_EQ(p.stations[11].juxtaposition, Juxtaposition::sand_clay);
  EXPECT_EQ(p.stations[40].juxtaposition, Juxtaposition::sand_sand);
}

TEST(Predict, ClayOnClayWhenThrowIsSmallerThanTheBed) {
  // FW clay [20,30], HW clay [24,34]; stations every 1 m from 0 to 64; at 26 m both are clay.
  const auto q = predict(models_example(), fault(4, 90.0, 65), {});
  ASSERT_NEAR(q.stations[26].depth_m, 26.0, 1e-9);
  EXPECT_EQ(q.stations[26].juxtaposition, Juxtaposition::clay_clay);
  EXPECT_TRUE(q.beds[0].continuous);  // SSF 0.4
}

TEST(Predict, GrowthFaultWithSeparateSequences) {
  // FW: sand 10 | clay 5 (φ10) | sand 30; HW: sand 16 | clay 8 (φ10) | sand 30; all sand φ35.
  // Top offset 10, dip 60: FW clay [10,15], HW clay [26,34]; bed throw 16, Tc = 6.5,
  // Lf = (16 + 8)/sin 60° = 27.712813, V = ½(cot 50° − cot 62.5°)(5² + 8²) = 14.174700,
  // T = 0.511485, SSF = 16/6.5 = 2.461538.
  Stratigraphy s;
  s.footwall = {bed("sand", 10, Lithology::sand, 35, 0.1), bed("clay", 5, Lithology::clay, 10, 0.8),
                bed("base", 30, Lithology::sand, 35, 0.1)};
  s.hanging_wall = {bed("sand", 16, Lithology::sand, 35, 0.1),
                    bed("clay", 8, Lithology::clay, 10, 0.8),
                    bed("base", 30, Lithology::sand, 35, 0.1)};
  const auto p = predict(s, fault(10, 60.0), {});
  ASSERT_EQ(p.beds.size(), 1u);
  const auto& b = p.beds[0];
  EXPECT_NEAR(b.throw_m, 16.0, 1e-12);
  EXPECT_NEAR(b.clay_thickness_m, 6.5, 1e-12);
  EXPECT_NEAR(b.fault_trace_length_m, 27.712813, 1e-6);
  EXPECT_NEAR(b.unstable_volume_m2, 14.174700, 1e-6);
  EXPECT_NEAR(b.smear_thickness_mean_m, 0.511485, 1e-6);
  EXPECT_NEAR(b.ssf, 2.461538, 1e-6);
  EXPECT_NEAR(b.theta_sand_deg, 62.5, 1e-12);
}

TEST(Predict, ReverseOffsetBedHasNoNegativeLengths) {
  // FW: sand 40 | clay 5; HW: sand 5 | clay 5; top offset 10: FW clay top 40, HW clay top
  // 15, bed throw 15 - 40 = -25 (reverse separation): no smear, Lf and SSF 0, not negative.
  Stratigraphy s;
  s.footwall = {bed("us", 40, Lithology::sand, 35, 0.1), bed("clay", 5, Lithology::clay, 10, 0.8),
                bed("base", 30, Lithology::sand, 35, 0.1)};
  s.hanging_wall = {bed("us", 5, Lithology::sand, 35, 0.1), bed("clay", 5, Lithology::clay, 10, 0.8),
                    bed("base", 30, Lithology::sand, 35, 0.1)};
  const auto p = predict(s, fault(10, 60.0), {});
  ASSERT_EQ(p.beds.size(), 1u);
  const auto& b = p.beds[0];
  EXPECT_NEAR(b.throw_m, -25.0, 1e-12);
  EXPECT_EQ(b.unstable_volume_m2, 0.0);  // not Eq. 4's value of a normal offset (helper qa)
  EXPECT_NEAR(b.phi_sand_deg, 35.0, 1e-12);  // the sand between the cutoffs
  EXPECT_EQ(b.fault_trace_length_m, 0.0);
  EXPECT_EQ(b.ssf, 0.0);
  EXPECT_EQ(b.smear_thickness_mean_m, 0.0);
  EXPECT_FALSE(b.continuous);
  EXPECT_NE(b.note.find("reverse offset"), std::string::npos);
}

TEST(Predict, ThickFootwallClayUsesOnlyTheSandInsideTheThrowWindow) {
  // Growth fault, top offset 2, dip 60. FW: sand A 10 (φ30) | clay 20 (φ10) | sand B 30 (φ35);
  // HW: sand A 10 (φ30) | clay 5 (φ10) | sand B 30 (φ25). FW clay [10,30], HW clay [12,17]:
  // bed throw 2, window [10,17] (top of the FW cutoff to the base of the HW cutoff). In it the
  // FW holds only clay and the HW 2 m of sand A above its clay, so φs = 30° (HW sand B, below
  // the bed at 17-30 m opposite the thick FW clay, is outside the window): θs = 60°, θc = 50°,
  // V = ½(cot 50° − cot 60°)(20² + 5²) = 55.621739, Lf = (2 + 5)/sin 60° = 8.082904,
  // T = 6.881406, SSF = 2/12.5 = 0.16. (The window used to run to the FW clay base, 30 m,
  // which averaged HW sand B in: φs 25.67°.)
  Stratigraphy s;
  s.footwall = {bed("sand A", 10, Lithology::sand, 30, 0.1), bed("clay", 20, Lithology::clay, 10, 0.8),
                bed("sand B", 30, Lithology::sand, 35, 0.1)};
  s.hanging_wall = {bed("sand A", 10, Lithology::sand, 30, 0.1),
                    bed("clay", 5, Lithology::clay, 10, 0.8),
                    bed("sand B", 30, Lithology::sand, 25, 0.1)};
  Fault f = fault(2, 60.0, 5);
  const auto p = predict(s, f, {});
  ASSERT_EQ(p.beds.size(), 1u);
  const auto& b = p.beds[0];
  EXPECT_NEAR(b.throw_m, 2.0, 1e-12);
  EXPECT_NEAR(b.phi_sand_deg, 30.0, 1e-9);
  EXPECT_NEAR(b.theta_sand_deg, 60.0, 1e-9);
  EXPECT_NEAR(b.unstable_volume_m2, 55.621739, 1e-6);
  EXPECT_NEAR(b.fault_trace_length_m, 8.082904, 1e-6);
  EXPECT_NEAR(b.smear_thickness_mean_m, 6.881406, 1e-6);
  EXPECT_NEAR(b.ssf, 0.16, 1e-12);
}

TEST(Predict, ReverseOffsetAllClayBedGivesTheReverseNoteAndNoNegativeLength) {
  // All clay, no sand to bound the bed: FW c1 10 | c2 10, HW c1 2 | c2 5, top offset 1, dip
  // 90. FW c2 top 10, HW c2 top 3: bed throw −7 (reverse). Lf and SSF are 0, not −2 and
  // −0.93, and the note names the reverse offset, not the missing friction contrast.
  Stratigraphy s;
  s.footwall = {bed("c1", 10, Lithology::clay, 10, 0.8), bed("c2", 10, Lithology::clay, 10, 0.8)};
  s.hanging_wall = {bed("c1", 2, Lithology::clay, 10, 0.8), bed("c2", 5, Lithology::clay, 10, 0.8)};
  Fault f = fault(1, 90.0, 5);
  const auto p = predict(s, f, {});
  ASSERT_EQ(p.beds.size(), 2u);
  const auto& b = p.beds[1];
  EXPECT_NEAR(b.throw_m, -7.0, 1e-12);
  EXPECT_EQ(b.fault_trace_length_m, 0.0);
  EXPECT_EQ(b.ssf, 0.0);
  EXPECT_EQ(b.smear_thickness_mean_m, 0.0);
  EXPECT_NE(b.note.find("reverse offset"), std::string::npos);
  EXPECT_EQ(b.phi_sand_deg, 0.0);
  EXPECT_NE(b.note.find("phi_sand_deg are reported as 0"), std::string::npos) << b.note;
  // c1 is offset normally (throw 1) but no sand bounds it: θs is undefined and reported as
  // 0, as for an unmatched bed (it used to copy the clay's angle; helper qa)
  const auto& c1 = p.beds[0];
  EXPECT_NEAR(c1.throw_m, 1.0, 1e-12);
  EXPECT_EQ(c1.phi_sand_deg, 0.0);
  EXPECT_EQ(c1.theta_sand_deg, 0.0);
  EXPECT_EQ(c1.unstable_volume_m2, 0.0);
  EXPECT_NE(c1.note.find("no friction contrast"), std::string::npos);
}

TEST(Predict, FrictionAnglesJustBelowNinetyStayBelowNinetyInTheirMeans) {
  // Sands of φ = 89.99999999999999 (inside [0, 90)): the thickness-weighted φs, built from
  // differences of cumulative sums, rounded to exactly 90 and Eq. 3 refused it (exit 1 in
  // the CLI; found by the review). The means are kept below 90.
  const double phi = std::nextafter(90.0, 0.0);
  Stratigraphy s;
  s.footwall = {bed("upper", 7.3, Lithology::sand, phi, 0.1), bed("clay", 0.37, Lithology::clay, 10, 0.8),
                bed("lower", 11.1, Lithology::sand, phi, 0.1)};
  s.hanging_wall = s.footwall;
  for (std::optional<double> dip : {std::optional<double>(70.0), std::optional<double>()}) {
    const auto p = predict(s, fault(50, dip, 200, 1234.5), {});
    ASSERT_EQ(p.beds.size(), 1u);
    EXPECT_LT(p.beds[0].phi_sand_deg, 90.0);
    EXPECT_NEAR(p.beds[0].theta_sand_deg, 90.0, 1e-9);
    EXPECT_GT(p.beds[0].unstable_volume_m2, 0.0);
  }
}

TEST(Predict, NotesSayWhereTheModelExtrapolatesOrIgnoresAnInput) {
  auto has = [](const Prediction& p, const std::string& what) {
    for (const auto& n : p.notes)
      if (n.find(what) != std::string::npos) return true;
    return false;
  };
  const auto base = predict(models_example(), fault(50, 70.0), {});
  EXPECT_FALSE(has(base, "sgr_pct > 50"));
  EXPECT_FALSE(has(base, "cohesion_pa is read but not used"));
  EXPECT_FALSE(has(base, "growth fault"));
  // Sands of Vsh 0.6: SGR over the 50 m window through the clay = (10·0.8 + 40·0.6)/50 = 64 %,
  // so AFPD = 10^(64/27 − 0.5) = 74.0 bar and a 2.3 km column: beyond the envelope's data.
  Stratigraphy shaly = models_example();
  for (auto* wall : {&shaly.footwall, &shaly.hanging_wall}) {
    (*wall)[0].vshale = 0.6;
    (*wall)[2].vshale = 0.6;
  }
  EXPECT_TRUE(has(predict(shaly, fault(50, 70.0), {}), "sgr_pct > 50 extrapolate"));
  // cohesion is an input the analytic model does not use: said, and nothing else changes
  Stratigraphy cohesive = models_example();
  cohesive.footwall[1].cohesion_pa = 2e6;
  cohesive.hanging_wall[1].cohesion_pa = 2e6;
  const auto c = predict(cohesive, fault(50, 70.0), {});
  EXPECT_TRUE(has(c, "cohesion_pa is read but not used"));
  EXPECT_EQ(c.beds[0].smear_thickness_mean_m, base.beds[0].smear_thickness_mean_m);
  // a thicker hanging-wall bed (same names, in order) is a growth fault for SGR's window
  Stratigraphy growth = models_example();
  growth.hanging_wall[1].thickness_m = 15;
  EXPECT_TRUE(has(predict(growth, fault(50, 70.0), {}), "growth fault: sgr_pct uses the throw"));
}

TEST(Predict, UnmatchedClayBedIsReportedNotSmeared) {
  Stratigraphy s;
  s.footwall = {bed("sand", 10, Lithology::sand, 35, 0.1),
                bed("clay X", 5, Lithology::clay, 10, 0.8),
                bed("base", 30, Lithology::sand, 35, 0.1)};
  s.hanging_wall = {bed("sand", 15, Lithology::sand, 35, 0.1),
                    bed("base", 30, Lithology::sand, 35, 0.1)};
  const auto p = predict(s, fault(10, 60.0), {});
  ASSERT_EQ(p.beds.size(), 1u);
  EXPECT_EQ(p.beds[0].smear_thickness_mean_m, 0.0);
  EXPECT_NE(p.beds[0].note.find("no hanging-wall layer named"), std::string::npos);
}

TEST(Predict, ProfileMeanOverStationsMatchesEq5) {
  // Dense stations; the along-fault mean of the profile over [0, Lf] is T̄cs.
  const auto p = predict(models_example(), fault(50, 70.0, 20001), {});
  const auto& b = p.beds[0];
  double sum = 0.0;
  int n = 0;
  double min_t = 1e9, min_s = 0.0;
  const double sin_dip = std::sin(70.0 * M_PI / 180.0);
  for (const auto& st : p.stations) {
    const double s = (st.depth_m - b.footwall_cutoff_top_m) / sin_dip;
    if (s < 0.0 || s > b.fault_trace_length_m) continue;
    sum += st.smear_thickness_m;
    ++n;
    if (st.smear_thickness_m < min_t) {
      min_t = st.smear_thickness_m;
      min_s = s;
    }
  }
  EXPECT_NEAR(sum / n, b.smear_thickness_mean_m, 0.01 * b.smear_thickness_mean_m);
  EXPECT_NEAR(min_s / b.fault_trace_length_m, 0.5, 0.01);  // minimum halfway (Fig. 4C)
}

TEST(Invariants, ThicknessVanishesAsClayFrictionApproachesSand) {
  double previous = 1e9;
  for (double phi_c : {5.0, 20.0, 30.0, 34.0, 34.9, 34.99}) {
    const double t = predict(paper_sandbox(phi_c, 0.10), fault(0.42, std::nullopt), {})
                         .beds[0]
                         .smear_thickness_mean_m;
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t, previous);
    previous = t;
  }
  EXPECT_LT(previous, 1e-3 * 6.7509e-3);
  const auto at = predict(paper_sandbox(35.0, 0.10), fault(0.42, std::nullopt), {});
  EXPECT_EQ(at.beds[0].smear_thickness_mean_m, 0.0);
  EXPECT_EQ(at.beds[0].unstable_volume_m2, 0.0);
}

TEST(Invariants, ThicknessScalesWithClayThicknessSquaredAtFixedLf) {
  // Lf = (throw + Tc)/sin δ fixed at 0.52/sin 62.5° while Tc doubles and triples.
  const double t1 =
      predict(paper_sandbox(5, 0.10), fault(0.42, 62.5), {}).beds[0].smear_thickness_mean_m;
  const auto p2 = predict(paper_sandbox(5, 0.20), fault(0.32, 62.5), {});
  const auto p3 = predict(paper_sandbox(5, 0.30), fault(0.22, 62.5), {});
  EXPECT_NEAR(p2.beds[0].fault_trace_length_m, 0.586239, 1e-6);
  EXPECT_NEAR(p3.beds[0].fault_trace_length_m, 0.586239, 1e-6);
  EXPECT_NEAR(p2.beds[0].smear_thickness_mean_m / t1, 4.0, 1e-9);
  EXPECT_NEAR(p3.beds[0].smear_thickness_mean_m / t1, 9.0, 1e-9);
}

TEST(NoSmear, NoClayBeds) {
  const auto s = same_both_sides(
      {bed("a", 10, Lithology::sand, 30, 0.1), bed("b", 10, Lithology::sand, 35, 0.2)});
  const auto p = predict(s, fault(5, 70.0), {});
  EXPECT_TRUE(p.beds.empty());
  bool said = false;
  for (const auto& n : p.notes) said = said || n.find("no clay source beds") != std::string::npos;
  EXPECT_TRUE(said);
  for (const auto& st : p.stations) {
    EXPECT_EQ(st.smear_thickness_m, 0.0);
    EXPECT_EQ(st.csp, 0.0);
  }
}

TEST(NoSmear, ClayNotWeakerThanSand) {
  const auto p = predict(paper_sandbox(40.0, 0.10), fault(0.42, 62.5), {});
  ASSERT_EQ(p.beds.size(), 1u);
  EXPECT_EQ(p.beds[0].unstable_volume_m2, 0.0);
  EXPECT_EQ(p.beds[0].smear_thickness_mean_m, 0.0);
  EXPECT_FALSE(p.beds[0].continuous);
  EXPECT_NE(p.beds[0].note.find("not weaker"), std::string::npos) << p.beds[0].note;
}

TEST(NoSmear, ZeroThrow) {
  const auto p = predict(models_example(), fault(0, 70.0), {});
  EXPECT_EQ(p.beds[0].smear_thickness_mean_m, 0.0);
  EXPECT_FALSE(p.beds[0].continuous);
  EXPECT_NE(p.beds[0].note.find("not offset"), std::string::npos);
}

TEST(Predict, ThrowBelowTheClayThicknessIsSaidAndFollowsEq5) {
  // 10 m clay, 6 m throw on a 70° fault: SSF 0.6, the cutoffs overlap. Eq. 5 still gives
  // T̄cs = V/Lf with V = [cot 51° − cot 62.5°]·10² = 28.921698 m² and
  // Lf = (6 + 10)/sin 70° = 17.026844 m: 1.698594 m, thicker than at 50 m of throw (0.4530 m).
  const auto p = predict(models_example(), fault(6, 70.0), {});
  ASSERT_EQ(p.beds.size(), 1u);
  const auto& b = p.beds[0];
  EXPECT_NEAR(b.ssf, 0.6, 1e-12);
  EXPECT_NEAR(b.fault_trace_length_m, 17.026844, 1e-6);
  EXPECT_NEAR(b.smear_thickness_mean_m, 28.921698 / 17.026844, 1e-6);
  EXPECT_TRUE(b.continuous);
  EXPECT_NE(b.note.find("ssf < 1"), std::string::npos) << b.note;
  EXPECT_NE(b.note.find("outside its tested range"), std::string::npos) << b.note;
  // at SSF exactly 1 (throw = Tc) and above there is no such note
  EXPECT_TRUE(predict(models_example(), fault(10, 70.0), {}).beds[0].note.empty());
  EXPECT_TRUE(predict(models_example(), fault(50, 70.0), {}).beds[0].note.empty());
}

TEST(Predict, KSetWithoutMarkingCalibratedIsNotCalledKEqualsOne) {
  // The README's library snippet set k = 1.852 and got the note "uncalibrated: k = 1"
  // (helper qa): the note now says what k was used.
  auto has = [](const Prediction& p, const std::string& s) {
    return std::any_of(p.notes.begin(), p.notes.end(),
                       [&](const std::string& n) { return n.find(s) != std::string::npos; });
  };
  Calibration c;
  c.k = 1.852;
  auto p = predict(models_example(), fault(50, 70.0), c);
  EXPECT_NEAR(p.beds[0].smear_thickness_mean_m, 1.852 * 28.921698 / 63.850666, 1e-5);
  EXPECT_FALSE(has(p, "k = 1 in Eq. 5"));
  EXPECT_TRUE(has(p, "k = 1.852 in Eq. 5 was set without marking"));
  c.calibrated = true;
  p = predict(models_example(), fault(50, 70.0), c);
  EXPECT_FALSE(has(p, "k = 1"));
  EXPECT_FALSE(has(p, "without marking"));
  p = predict(models_example(), fault(50, 70.0), {});
  EXPECT_TRUE(has(p, "uncalibrated: k = 1 in Eq. 5"));
}

TEST(Predict, LongGrowthColumnsMatchBedsByNameAndSummariseUnmatchedBeds) {
  // 40 layers (20 clay beds "c0".."c19" between sands) on the footwall; the hanging wall
  // has the same layers under an extra 3 m sand, so beds are matched by name (through the
  // sorted index above 32 layers): every bed's throw is the fault throw + 3 m. Then 10
  // hanging-wall-only clay beds: 5 are named in notes, the rest summarised in one.
  std::vector<Layer> fw;
  for (int i = 0; i < 20; ++i) {
    const std::string s = "s" + std::to_string(i), c = "c" + std::to_string(i);
    fw.push_back(bed(s.c_str(), 10, Lithology::sand, 32, 0.1));
    fw.push_back(bed(c.c_str(), 2 + 0.1 * i, Lithology::clay, 10, 0.8));
  }
  Stratigraphy strat;
  strat.footwall = fw;
  strat.hanging_wall = fw;
  strat.hanging_wall.insert(strat.hanging_wall.begin(), bed("extra", 3, Lithology::sand, 32, 0.1));
  auto p = predict(strat, fault(20, 65.0), {});
  ASSERT_EQ(p.beds.size(), 20u);
  for (std::size_t i = 0; i < p.beds.size(); ++i) {
    EXPECT_EQ(p.beds[i].name, "c" + std::to_string(i));
    EXPECT_NEAR(p.beds[i].throw_m, 23.0, 1e-9) << i;
    EXPECT_NEAR(p.beds[i].clay_thickness_m, 2 + 0.1 * i, 1e-12) << i;
    EXPECT_GT(p.beds[i].smear_thickness_mean_m, 0.0) << i;
  }
  for (int i = 0; i < 10; ++i) {
    const std::string c = "hw only " + std::to_string(i);
    strat.hanging_wall.push_back(bed(c.c_str(), 1, Lithology::clay, 10, 0.8));
  }
  p = predict(strat, fault(20, 65.0), {});
  int named = 0, summary = 0;
  for (const auto& n : p.notes) {
    named += n.find("hanging-wall clay bed 'hw only") != std::string::npos;
    summary += n.find("5 more hanging-wall clay beds have no footwall clay layer") != std::string::npos;
  }
  EXPECT_EQ(named, 5);
  EXPECT_EQ(summary, 1);
}

TEST(Predict, AHangingWallClayWhoseFootwallNamesakeIsSandIsNamed) {
  // predict review: FW a sand, k clay, b sand; HW a sand, k sand, b clay, c sand. The HW
  // clay "b" adds to CSP, but its footwall namesake is sand, so it is no source bed: it was
  // not named anywhere. By name (columns of different length) and by position.
  Stratigraphy s;
  s.footwall = {bed("a", 10, Lithology::sand, 30, 0.1), bed("k", 5, Lithology::clay, 10, 0.8),
                bed("b", 20, Lithology::sand, 30, 0.1)};
  s.hanging_wall = {bed("a", 4, Lithology::sand, 30, 0.1), bed("k", 8, Lithology::sand, 30, 0.1),
                    bed("b", 6, Lithology::clay, 10, 0.8), bed("c", 20, Lithology::sand, 30, 0.1)};
  auto names_b = [](const Prediction& p) {
    return std::any_of(p.notes.begin(), p.notes.end(), [](const std::string& n) {
      return n.find("hanging-wall clay bed 'b' is not clay in the footwall: it adds to CSP") != std::string::npos;
    });
  };
  EXPECT_TRUE(names_b(predict(s, fault(3, 70.0), {})));
  s.hanging_wall.pop_back();  // same names in the same order: matched by position
  EXPECT_TRUE(names_b(predict(s, fault(3, 70.0), {})));
}

TEST(Predict, ProgrammerErrorsThrow) {
  Stratigraphy empty;
  EXPECT_THROW(predict(empty, fault(1, 70.0), {}), std::invalid_argument);
  EXPECT_THROW(predict(models_example(), fault(1, 70.0, 1), {}), std::invalid_argument);
}

TEST(Predict, InputsOutsideTheirDocumentedRangesThrowNamingTheField) {
  // A dip of 0 gave Lf = inf and 236 non-finite station values, Tc = −10 a smear of 0.68 m
  // and SSF −5, φ = 120° plausible-looking numbers, k = −1 a negative thickness (helper qa).
  auto message = [](const Stratigraphy& s, const Fault& f, const Calibration& c) {
    try {
      predict(s, f, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(models_example(), fault(50, 0.0), {}),
            "predict: fault: dip_deg = 0 must be in (0, 90]");
  EXPECT_NE(message(models_example(), fault(50, 120.0), {}), "");
  EXPECT_NE(message(models_example(), fault(-1, 70.0), {}), "");
  Stratigraphy s = models_example();
  s.hanging_wall[1].thickness_m = -10;
  EXPECT_EQ(message(s, fault(50, 70.0), {}),
            "predict: hanging_wall[1]: thickness_m = -10 must be finite and > 0");
  s = models_example();
  s.footwall[2].friction_angle_deg = 120;
  EXPECT_EQ(message(s, fault(50, 70.0), {}),
            "predict: footwall[2]: friction_angle_deg = 120 must be in [0, 90)");
  s = models_example();
  s.footwall[0].vshale = 1.5;
  EXPECT_NE(message(s, fault(50, 70.0), {}), "");
  Fault f = fault(50, 70.0);
  f.hydrocarbon_density_kg_m3 = f.water_density_kg_m3;
  EXPECT_NE(message(models_example(), f, {}), "");
  Calibration c;
  c.k = -1;
  EXPECT_EQ(message(models_example(), fault(50, 70.0), c),
            "predict: calibration: k = -1 must be finite and > 0");
  // the edges are taken: a vertical fault, a dip of 0.5°, φ = 0, Vsh 0 and 1
  EXPECT_EQ(message(models_example(), fault(50, 90.0), {}), "");
  EXPECT_EQ(message(models_example(), fault(50, 0.5), {}), "");
  s = models_example();
  s.footwall[1].friction_angle_deg = 0;
  s.hanging_wall[1].friction_angle_deg = 0;
  s.footwall[1].vshale = 1;
  s.footwall[0].vshale = 0;
  EXPECT_EQ(message(s, fault(50, 70.0), {}), "");
}

TEST(Predict, AfpdAndColumnHeightAtAStation) {
  Fault f = fault(50, 70.0, 111, 1200);
  f.max_burial_m = 2500;
  const auto p = predict(models_example(), f, {});
  // 1240 m: SGR 25 % (analytic_sgr_test), C = 0.5 -> AFPD = 10^(25/27 − 0.5) = 2.666404 bar,
  // h = 2.666404e5/((1030 − 700)·9.81) = 82.3641 m.
  EXPECT_NEAR(p.stations[40].afpd_bar, 2.666404, 1e-6);
  EXPECT_NEAR(p.stations[40].column_height_m, 2.666404e5 / (330 * 9.81), 1e-4);
}

TEST(Predict, StationCspEqualsEq1OnEachCutoffAtAnInclinedFault) {
  // predict() evaluates Eq. 1 rearranged in depth units (c·Tc²·sin δ / max(Δz, cap·sin δ));
  // it must equal clay_smear_potential() with d = Δz/sin δ from each cutoff's nearest edge.
  Fault f = fault(50, 70.0, 111, 1200);  // stations every 1 m from 1200 to 1310
  const auto p = predict(models_example(), f, {});
  const double sin_dip = std::sin(70.0 * M_PI / 180.0);
  auto edge_distance = [](double z, double top, double base) {
    return std::max(0.0, std::max(top - z, z - base));
  };
  for (int i : {0, 10, 25, 45, 72, 110}) {
    const double z = p.stations[i].depth_m;
    const double expected =
        clay_smear_potential(1.0, 10.0, edge_distance(z, 1220, 1230) / sin_dip) +  // footwall
        clay_smear_potential(1.0, 10.0, edge_distance(z, 1270, 1280) / sin_dip);   // hanging wall
    EXPECT_NEAR(p.stations[i].csp, expected, 1e-12 * expected) << "z = " << z;
  }
}

TEST(Predict, SsfAtTheCriticalValueIsContinuousWhateverTheDepth) {
  // SSF = throw/Tc = 4.8/1.2 = 4 (exactly 4.0 in double precision) at SSFc = 4: continuous
  // (SSF <= SSFc). The bed throw was z3 − z1 of two depths, 4.800000000000001 below 5 m of
  // sand, and read "breached" (helper qa, 123 such decimal inputs in a scan).
  for (double top : {0.0, 1234.5, 2999.9}) {
    Fault f = fault(4.8, 70.0, 20, top);
    f.ssf_critical = 4;
    const auto p = predict(same_both_sides({bed("sand", 5, Lithology::sand, 35, 0.0),
                                            bed("clay", 1.2, Lithology::clay, 12, 1.0),
                                            bed("sand2", 30, Lithology::sand, 35, 0.0)}),
                           f, {});
    ASSERT_EQ(p.beds.size(), 1u);
    EXPECT_EQ(p.beds[0].throw_m, 4.8) << top;
    EXPECT_EQ(p.beds[0].ssf, 4.0) << top;
    EXPECT_TRUE(p.beds[0].continuous) << top;
  }
}
