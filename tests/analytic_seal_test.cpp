// Bretan et al. (2003) AFPD and column height, juxtaposition and the Vcl material defaults.
#include <gtest/gtest.h>

#include <cmath>

#include "smear/analytic/fault_seal_pressure.hpp"
#include "smear/analytic/lithology.hpp"
#include "smear/analytic/material_defaults.hpp"

using namespace smear::analytic;

TEST(FaultSealPressure, BurialConstant) {
  EXPECT_EQ(afpd_burial_constant(0.0), 0.5);
  EXPECT_EQ(afpd_burial_constant(2999.0), 0.5);
  EXPECT_EQ(afpd_burial_constant(3000.0), 0.25);
  EXPECT_EQ(afpd_burial_constant(3500.0), 0.25);
  EXPECT_EQ(afpd_burial_constant(3501.0), 0.0);
}

TEST(FaultSealPressure, BretanEnvelopeByHand) {
  EXPECT_NEAR(across_fault_pressure_difference_bar(27.0, 2500.0), std::sqrt(10.0),
              1e-12);                                                               // 10^0.5
  EXPECT_NEAR(across_fault_pressure_difference_bar(54.0, 4000.0), 100.0, 1e-10);    // 10^2
  EXPECT_NEAR(across_fault_pressure_difference_bar(40.5, 3200.0), 17.78279, 1e-5);  // 10^1.25
  EXPECT_NEAR(across_fault_pressure_difference_bar(25.0, 2500.0), 2.666404,
              1e-6);  // 10^(25/27−0.5)
}

TEST(FaultSealPressure, ColumnHeight) {
  // 1 bar = 1e5 Pa over (1030 − 700)·9.81 = 3237.3 Pa/m -> 30.8899 m.
  EXPECT_NEAR(column_height_m(1.0, 1030.0, 700.0), 30.88994, 1e-5);
  EXPECT_NEAR(column_height_m(2.0, 1030.0, 700.0), 61.77988, 1e-5);
  EXPECT_NEAR(column_height_m(1.0, 1000.0, 900.0), 1e5 / (100 * 9.81), 1e-9);
}

TEST(Juxtaposition, Classes) {
  EXPECT_EQ(juxtaposition_of(Lithology::sand, Lithology::sand), Juxtaposition::sand_sand);
  EXPECT_EQ(juxtaposition_of(Lithology::sand, Lithology::clay), Juxtaposition::sand_clay);
  EXPECT_EQ(juxtaposition_of(Lithology::clay, Lithology::sand), Juxtaposition::sand_clay);
  EXPECT_EQ(juxtaposition_of(Lithology::clay, Lithology::clay), Juxtaposition::clay_clay);
  EXPECT_STREQ(to_string(Juxtaposition::sand_clay), "sand-clay");
  EXPECT_STREQ(to_string(Lithology::clay), "clay");
}

TEST(MaterialDefaults, FrictionFromVshaleTrend) {
  EXPECT_DOUBLE_EQ(friction_angle_from_vshale_deg(0.0), 32.0);
  EXPECT_DOUBLE_EQ(friction_angle_from_vshale_deg(0.2), 32.0);
  EXPECT_NEAR(friction_angle_from_vshale_deg(0.35), 21.0, 1e-12);  // 32 − 22·0.15/0.30
  EXPECT_NEAR(friction_angle_from_vshale_deg(0.4), 17.3333333, 1e-6);
  EXPECT_DOUBLE_EQ(friction_angle_from_vshale_deg(0.5), 10.0);
  EXPECT_DOUBLE_EQ(friction_angle_from_vshale_deg(0.9), 10.0);
  // Monotone non-increasing with clay content.
  for (double v = 0.0; v < 1.0; v += 0.01) {
    EXPECT_GE(friction_angle_from_vshale_deg(v), friction_angle_from_vshale_deg(v + 0.01));
  }
}

TEST(MaterialDefaults, ClayCutoffAndDefaultVshale) {
  EXPECT_TRUE(is_clay_by_vshale(0.4));
  EXPECT_FALSE(is_clay_by_vshale(0.39));
  EXPECT_TRUE(is_clay_by_vshale(0.3, 0.25));
  EXPECT_EQ(default_vshale(true), 1.0);
  EXPECT_EQ(default_vshale(false), 0.0);
}
