// Hand-worked numbers for Egholm et al. Eqs. 1-5, Lf and the SSF (docs/models.md).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "smear/analytic/clay_smear_potential.hpp"
#include "smear/analytic/fault_seal_pressure.hpp"
#include "smear/analytic/mohr_coulomb.hpp"
#include "smear/analytic/shale_smear_factor.hpp"
#include "smear/analytic/smear_thickness.hpp"
#include "smear/analytic/unstable_clay.hpp"

using namespace smear::analytic;

TEST(MohrCoulomb, Eq2ShearStrength) {
  EXPECT_NEAR(mohr_coulomb_shear_strength(100.0, 45.0, 10.0), 110.0, 1e-9);       // tan 45 = 1
  EXPECT_NEAR(mohr_coulomb_shear_strength(200.0, 30.0, 0.0), 115.4700538, 1e-6);  // 200/√3
  EXPECT_NEAR(mohr_coulomb_shear_strength(0.0, 35.0, 100.0), 100.0, 1e-12);       // cohesion only
}

TEST(MohrCoulomb, Eq3FailurePlaneAngle) {
  EXPECT_DOUBLE_EQ(failure_plane_angle_deg(35.0), 62.5);
  EXPECT_DOUBLE_EQ(failure_plane_angle_deg(5.0), 47.5);
  EXPECT_DOUBLE_EQ(failure_plane_angle_deg(12.0), 51.0);
  EXPECT_DOUBLE_EQ(failure_plane_angle_deg(0.0), 45.0);
}

TEST(UnstableClay, Eq4HandWorked) {
  // cot 51° = 0.809784, cot 62.5° = 0.520567: (0.289217)·10² = 28.9217 m² (docs/design/MODELS.md).
  EXPECT_NEAR(unstable_clay_volume_m2(51.0, 62.5, 10.0), 28.92170, 1e-4);
  // cot 45° = 1, cot 60° = 0.577350: 0.422650·2² = 1.690599 m².
  EXPECT_NEAR(unstable_clay_volume_m2(45.0, 60.0, 2.0), 1.690599, 1e-6);
  // Paper: cot 47.5° = 0.916331; (0.916331 − 0.520567)·0.1² = 3.957641e-3 m².
  EXPECT_NEAR(unstable_clay_volume_m2(47.5, 62.5, 0.10), 3.957641e-3, 1e-9);
}

TEST(UnstableClay, Eq4TwoSidedThicknessReducesToEq4) {
  // ½·0.422650·(1² + 3²) = 2.113249 m²; equal sides give Eq. 4.
  EXPECT_NEAR(unstable_clay_volume_m2(45.0, 60.0, 1.0, 3.0), 2.113249, 1e-6);
  EXPECT_NEAR(unstable_clay_volume_m2(51.0, 62.5, 10.0, 10.0),
              unstable_clay_volume_m2(51.0, 62.5, 10.0), 1e-12);
}

TEST(UnstableClay, NoInstabilityWhenClayNotWeaker) {
  EXPECT_EQ(unstable_clay_volume_m2(62.5, 62.5, 10.0), 0.0);  // φc = φs
  EXPECT_EQ(unstable_clay_volume_m2(70.0, 60.0, 10.0), 0.0);  // φc > φs: never negative
}

TEST(SmearThickness, FaultTraceLength) {
  EXPECT_NEAR(fault_trace_length_m(50.0, 10.0, 70.0), 63.85067, 1e-4);  // 60/sin 70°
  // Paper: (0.42 + 0.10)/sin 62.5° = 0.52/0.887011 = 0.586239 m.
  EXPECT_NEAR(fault_trace_length_m(0.42, 0.10, 62.5), 0.586239, 1e-6);
  EXPECT_NEAR(fault_trace_length_m(10.0, 0.0, 90.0), 10.0, 1e-12);
}

TEST(SmearThickness, Eq5Mean) {
  EXPECT_NEAR(mean_smear_thickness_m(1.0, 28.92170, 63.85067), 0.452958, 1e-6);
  EXPECT_NEAR(mean_smear_thickness_m(2.0, 28.92170, 63.85067), 0.905917, 1e-6);
  EXPECT_EQ(mean_smear_thickness_m(1.0, 0.0, 5.0), 0.0);
}

TEST(SmearThickness, PaperConfigurationIs6p75mm) {
  // φc = 5°, φs = 35°, Tc = 0.10 m, throw 0.42 m, dip = θs = 62.5°:
  //   θc = 45 + 5/2 = 47.5°, θs = 45 + 35/2 = 62.5°
  //   V  = (cot 47.5° − cot 62.5°)·Tc² = (0.916331 − 0.520567)·0.01 = 3.957641e-3 m²
  //   Lf = (0.42 + 0.10)/sin 62.5° = 0.52/0.887011 = 0.586239 m
  //   V/Lf = 3.957641e-3/0.586239 = 6.7509e-3 m ≈ 6.75 mm
  const double v =
      unstable_clay_volume_m2(failure_plane_angle_deg(5.0), failure_plane_angle_deg(35.0), 0.10);
  const double lf = fault_trace_length_m(0.42, 0.10, failure_plane_angle_deg(35.0));
  EXPECT_NEAR(mean_smear_thickness_m(1.0, v, lf), 6.7509e-3, 1e-7);
}

TEST(SmearThickness, ProfileKeepsEq5MeanAndIsSymmetricWithMidpointMinimum) {
  const double mean = 0.45, lf = 63.85, tc = 10.0;
  const auto p = SmearProfile::make(mean, lf, tc);
  // a = Tc/2 = 5; A = mean·Lf/(2·(1 + ln(Lf/a))).
  EXPECT_NEAR(p.amplitude_m2, mean * lf / (2.0 * (1.0 + std::log(lf / 5.0))), 1e-12);
  const int n = 200000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += p.thickness_m((i + 0.5) * lf / n);
  EXPECT_NEAR(sum / n, mean, 1e-4);
  EXPECT_NEAR(p.thickness_m(10.0), p.thickness_m(lf - 10.0), 1e-12);
  EXPECT_NEAR(p.thickness_m(lf / 2), p.amplitude_m2 * 4.0 / lf, 1e-12);
  EXPECT_LT(p.thickness_m(lf / 2), p.thickness_m(lf / 3));
  EXPECT_EQ(p.thickness_m(-1.0), 0.0);
  EXPECT_EQ(p.thickness_m(lf + 1.0), 0.0);
  EXPECT_EQ(SmearProfile::make(0.0, lf, tc).thickness_m(lf / 2), 0.0);
}

TEST(ShaleSmearFactor, LindsayAndContinuity) {
  EXPECT_DOUBLE_EQ(shale_smear_factor(50.0, 10.0), 5.0);
  EXPECT_DOUBLE_EQ(shale_smear_factor(0.42, 0.10), 4.2);
  EXPECT_DOUBLE_EQ(shale_smear_factor(0.0, 3.0), 0.0);
  EXPECT_FALSE(smear_is_continuous(5.0, 4.0));
  EXPECT_TRUE(smear_is_continuous(4.0, 4.0));  // SSF <= SSFc
  EXPECT_TRUE(smear_is_continuous(4.2, 7.0));
}

TEST(ClaySmearPotential, Eq1WithCap) {
  EXPECT_DOUBLE_EQ(clay_smear_potential(1.0, 10.0, 20.0), 5.0);  // 100/20
  EXPECT_DOUBLE_EQ(clay_smear_potential(1.0, 10.0, 0.0), 20.0);  // d capped at 5
  EXPECT_DOUBLE_EQ(clay_smear_potential(1.0, 10.0, 4.0), 20.0);  // below the cap
  EXPECT_DOUBLE_EQ(clay_smear_potential(2.0, 3.0, 9.0), 2.0);    // 2·9/9
  EXPECT_DOUBLE_EQ(csp_distance_cap_m(0.1), 0.05);
}

namespace {
/// The message of the std::invalid_argument `f` throws ("" when it throws none).
std::string invalid_argument_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ArgumentChecks, EveryEquationRefusesArgumentsOutsideItsRange) {
  // They used to return plausible numbers, NaN or inf (found by helper qa): Eq. 4 with
  // Tc = −10 gave the value of +10, Eq. 3 with φ = 95 gave 92.5, a dip of 0 an infinite Lf.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(invalid_argument_of([] { failure_plane_angle_deg(95); }),
            "failure_plane_angle_deg: friction_angle_deg = 95 must be in [0, 90)");
  EXPECT_NE(invalid_argument_of([&] { failure_plane_angle_deg(nan); }), "");
  EXPECT_NE(invalid_argument_of([] { failure_plane_angle_deg(-1); }), "");
  EXPECT_NE(invalid_argument_of([] { mohr_coulomb_shear_strength(1e5, 90, 0); }), "");
  EXPECT_NE(invalid_argument_of([] { mohr_coulomb_shear_strength(1e5, 30, -1); }), "");
  EXPECT_EQ(invalid_argument_of([] { unstable_clay_volume_m2(51, 62.5, -10); }),
            "unstable_clay_volume_m2: clay_thickness_m = -10 must be finite and >= 0");
  EXPECT_EQ(invalid_argument_of([] { unstable_clay_volume_m2(51, 62.5, 1, -2); }),
            "unstable_clay_volume_m2: hanging_wall_thickness_m = -2 must be finite and >= 0");
  EXPECT_NE(invalid_argument_of([] { unstable_clay_volume_m2(30, 62.5, 10); }), "");  // θ < 45
  EXPECT_NE(invalid_argument_of([] { unstable_clay_volume_m2(51, 95, 10); }), "");
  EXPECT_EQ(invalid_argument_of([] { fault_trace_length_m(50, 10, 0); }),
            "fault_trace_length_m: dip_deg = 0 must be in (0, 90]");
  EXPECT_NE(invalid_argument_of([] { fault_trace_length_m(-1, 10, 70); }), "");
  // zero throw and zero thickness are each valid; together the trace has no length
  EXPECT_EQ(invalid_argument_of([] { fault_trace_length_m(0, 0, 70); }),
            "fault_trace_length_m: throw_m + clay_thickness_m = 0 must be > 0 (a zero throw "
            "needs a clay bed of some thickness)");
  EXPECT_NE(invalid_argument_of([] { mean_smear_thickness_m(1, 0, 0); }), "");
  EXPECT_NE(invalid_argument_of([] { mean_smear_thickness_m(-1, 28.9, 63.9); }), "");
  EXPECT_NE(invalid_argument_of([] { mean_smear_thickness_m(1, -1, 63.9); }), "");
  EXPECT_EQ(invalid_argument_of([] { shale_smear_factor(50, 0); }),
            "shale_smear_factor: clay_thickness_m = 0 must be finite and > 0");
  EXPECT_NE(invalid_argument_of([] { shale_smear_factor(-5, 10); }), "");
  EXPECT_NE(invalid_argument_of([] { clay_smear_potential(1, 0, 0); }), "");
  EXPECT_NE(invalid_argument_of([&] { clay_smear_potential(1, 10, nan); }), "");
  EXPECT_EQ(invalid_argument_of([] { column_height_m(1, 700, 1030); }),
            "column_height_m: water_density_kg_m3 = 700 must be finite and above "
            "hydrocarbon_density_kg_m3");
  // the edges of the ranges are taken
  EXPECT_EQ(invalid_argument_of([] { failure_plane_angle_deg(0); }), "");
  EXPECT_EQ(invalid_argument_of([] { fault_trace_length_m(0, 10, 90); }), "");
  EXPECT_EQ(invalid_argument_of([] { unstable_clay_volume_m2(45, 90, 0); }), "");
  EXPECT_EQ(invalid_argument_of([] { clay_smear_potential(0, 10, 1e300); }), "");
  EXPECT_DOUBLE_EQ(column_height_m(1, 1030, 0), 1e5 / (1030 * 9.81));
}
